# The ICRA 2010 humanoid experiment (components/paper): a shortened offline scenario and its
# self-collision variant, checked against the paper's qualitative claims.
add_executable(test_paper test_paper.cpp)
target_link_libraries(test_paper PRIVATE hqp_paper GTest::gtest_main)
target_compile_definitions(test_paper PRIVATE HQP_PAPER_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_test(NAME paper_scenario COMMAND test_paper)
set_tests_properties(paper_scenario PROPERTIES LABELS "paper" TIMEOUT 900)

# hqp-paper --problems: the demo stack's closed-loop problems as an HLSP trajectory for hqp-solve
# and hqp-bench --file (components/config/demo_offline_scenario.json).
add_test(NAME paper_problems_file
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_problems_file.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/components/config/demo_offline_scenario.json)
set_tests_properties(paper_problems_file PROPERTIES LABELS "paper" TIMEOUT 300)
