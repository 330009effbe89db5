# The ICRA 2010 humanoid experiment (components/paper): a shortened offline scenario and its
# self-collision variant, checked against the paper's qualitative claims.
add_executable(test_paper test_paper.cpp)
target_link_libraries(test_paper PRIVATE hqp_paper GTest::gtest_main)
target_compile_definitions(test_paper PRIVATE HQP_PAPER_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_test(NAME paper_scenario COMMAND test_paper)
set_tests_properties(paper_scenario PROPERTIES LABELS "paper" TIMEOUT 900)
