# hqp_solver tests.
#   hqp_controller_core: the DDS-free core (stack files, task rows vs finite differences, level
#                        layout, block timing rules, TALOS closed loop, cycle cost: no heap
#                        allocation once sized, assemble/solve times printed)
#   hqp_solver_process:  the hqp_solver process against a fake state publisher (the test itself)
add_executable(test_hqp_controller
  test_stack_config.cpp
  test_task_rows.cpp
  test_block_tracker.cpp
  test_closed_loop.cpp
  test_cycle_cost.cpp
  ${CMAKE_SOURCE_DIR}/solver/bench/alloc_counter.cpp)
target_link_libraries(test_hqp_controller PRIVATE hqp_controller GTest::gtest_main)
target_include_directories(test_hqp_controller PRIVATE ${CMAKE_SOURCE_DIR}/solver/bench)
target_compile_definitions(test_hqp_controller PRIVATE
  HQP_TALOS_STACK_FILE="${CMAKE_SOURCE_DIR}/components/config/talos_stack.json")
add_test(NAME hqp_controller_core COMMAND test_hqp_controller)
set_tests_properties(hqp_controller_core PROPERTIES LABELS "components" TIMEOUT 300)

if(TARGET hqp_solver_node)
  add_executable(test_hqp_solver_process test_solver_process.cpp ../component_support.cpp)
  target_link_libraries(test_hqp_solver_process PRIVATE hqp_dds_common hqp_geometry hqp_solver hqp_dds_test_support GTest::gtest_main)
  target_include_directories(test_hqp_solver_process PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(test_hqp_solver_process PRIVATE
    HQP_SOLVER_EXE="$<TARGET_FILE:hqp_solver_node>"
    HQP_SOLVER_TEST_STACK="${CMAKE_CURRENT_SOURCE_DIR}/process_stack.json"
    HQP_TALOS_URDF="${CMAKE_SOURCE_DIR}/geometry/robots/talos/talos_reduced.urdf")
  add_dependencies(test_hqp_solver_process hqp_solver_node)
  add_test(NAME hqp_solver_process COMMAND test_hqp_solver_process)
  set_tests_properties(hqp_solver_process PROPERTIES
    ENVIRONMENT "${HQP_DDS_TEST_ENV}" LABELS "dds;components" TIMEOUT 180)
endif()
