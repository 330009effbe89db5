# Solver tests: every test_*.cpp here is one GoogleTest executable, linked with
# the shared test support (random generators, independent references, KKT
# certificates) of support/.
file(GLOB HQP_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(hqp_test_support STATIC ${HQP_TEST_SUPPORT_SOURCES})
target_include_directories(hqp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(hqp_test_support PUBLIC hqp_hlsp_io GTest::gtest)
target_compile_definitions(hqp_test_support PRIVATE HQP_TEST_DATA_DIR="${HQP_TEST_DATA_DIR}")

include(GoogleTest)
file(GLOB HQP_SOLVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(test_source ${HQP_SOLVER_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE hqp_test_support GTest::gtest_main)
  # Unit tests of the solver's internal kernels include them from solver/src.
  target_include_directories(${test_name} PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
  target_compile_definitions(${test_name} PRIVATE
    HQP_TEST_DATA_DIR="${HQP_TEST_DATA_DIR}"
    HQP_SOLVE_EXE="$<TARGET_FILE_DIR:hqp_solver>/../bin/hqp-solve")
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()

# hqp-certify: the solver checked on any problem file against the cascade and
# the KKT certificate (tools/hqp_certify.cpp; --help).
add_executable(hqp-certify tools/hqp_certify.cpp)
target_link_libraries(hqp-certify PRIVATE hqp_test_support)
foreach(example traj_humanoid collision degenerate)
  add_test(NAME hqp_certify_${example} COMMAND hqp-certify ${HQP_TEST_DATA_DIR}/hlsp_examples/${example}.jsonl)
  set_tests_properties(hqp_certify_${example} PROPERTIES
    PASS_REGULAR_EXPRESSION "problems: ref not optimal 0; differ from ref: cold 0, warm 0; KKT failures: ref 0, cold 0, warm 0; HCOD not optimal 0")
endforeach()
add_test(NAME hqp_certify_bad_input COMMAND hqp-certify ${HQP_TEST_DATA_DIR}/bad_inputs/lb_greater_than_ub.json)
set_tests_properties(hqp_certify_bad_input PROPERTIES
  PASS_REGULAR_EXPRESSION "problem at line 1: level 1 \\(\"target\"\\), row 1, field \"lb\": lb = 3 is greater than ub = 1")

# hqp-bench runs its 36x6 case end to end (verification against the cascade, timing, targets)
# and prints the machine reference beside it: a smoke test of the benchmark command, not a
# timing (every figure it prints is left unchecked).
add_test(NAME hqp_bench_paper_36x6
         COMMAND hqp-bench --filter =paper-36x6 --methods hcod-cold,svd --repeat 20 --max-seconds 0.05)
set_tests_properties(hqp_bench_paper_36x6 PROPERTIES
  PASS_REGULAR_EXPRESSION "all agree.*SVD/HCOD speed-up on the 36x6 stack.*Machine reference, the 36x6 stack's stacked J \\(36 x 36\\).*Interleaved \\(HCOD solve, QR, LU, SVD recursion in turn, [0-9]+ rounds.*SVD / HCOD [0-9.]+x")

# An empty range of problems checked nothing and still reported "0 problems ..." with exit 0.
add_test(NAME hqp_certify_empty_range
         COMMAND hqp-certify --from 400 ${HQP_TEST_DATA_DIR}/hlsp_examples/collision.jsonl)
set_tests_properties(hqp_certify_empty_range PROPERTIES
  PASS_REGULAR_EXPRESSION "no problem in --from 400 \\.\\. the end \\(the file has 10\\)")
