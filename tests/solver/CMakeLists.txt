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
  target_compile_definitions(${test_name} PRIVATE
    HQP_TEST_DATA_DIR="${HQP_TEST_DATA_DIR}"
    HQP_SOLVE_EXE="$<TARGET_FILE_DIR:hqp_solver>/../bin/hqp-solve")
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
