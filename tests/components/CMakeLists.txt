# Tests of the DDS foundation: unit tests of hqp_dds_common, and multi-process tests with real
# processes over the loopback profile (components/config/dds_profiles.xml, profile hqp_local).
# Each process test uses its own domain id and a namespace with its pid; none sleeps to
# synchronise (waits for matched/samples with timeouts), and each cleans SHM at teardown.
if(NOT TARGET hqp_dds_common)  # HQP_BUILD_DDS=OFF
  return()
endif()

set(HQP_DDS_TEST_ENV "HQP_DDS_PROFILES_FILE=${HQP_DDS_PROFILES_FILE};HQP_DDS_PROFILE=hqp_local")

add_library(hqp_dds_test_support STATIC child_process.cpp)
target_include_directories(hqp_dds_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(test_dds_common test_dds_common.cpp)
target_link_libraries(test_dds_common PRIVATE hqp_dds_common GTest::gtest_main)
add_test(NAME dds_common COMMAND test_dds_common)

add_executable(hqp_dds_mirror mirror_main.cpp)
target_link_libraries(hqp_dds_mirror PRIVATE hqp_dds_common hqp_dds_test_support)

add_executable(test_dds_roundtrip test_roundtrip.cpp)
target_link_libraries(test_dds_roundtrip PRIVATE hqp_dds_common hqp_dds_test_support GTest::gtest_main)
target_compile_definitions(test_dds_roundtrip PRIVATE HQP_DDS_MIRROR_EXE="$<TARGET_FILE:hqp_dds_mirror>")
add_dependencies(test_dds_roundtrip hqp_dds_mirror)
add_test(NAME dds_roundtrip COMMAND test_dds_roundtrip)

add_executable(test_dds_liveliness test_liveliness.cpp)
target_link_libraries(test_dds_liveliness PRIVATE hqp_dds_common hqp_dds_test_support GTest::gtest_main)
target_compile_definitions(test_dds_liveliness PRIVATE HQP_TEST_PUB_EXE="$<TARGET_FILE:hqp-test-pub>")
add_dependencies(test_dds_liveliness hqp-test-pub)
add_test(NAME dds_liveliness COMMAND test_dds_liveliness)

add_test(NAME dds_hqp_topic
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_hqp_topic.sh
                 $<TARGET_FILE:hqp-topic> $<TARGET_FILE:hqp-test-pub>)

# Runs every tool with a malformed number; each must stop at its arguments (exit 2).
add_test(NAME tools_bad_number_flags
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_number_flags.sh ${CMAKE_BINARY_DIR}/bin)

# hqp-loop-bench's grouping of missed cycles into events (a header of components/tools, no DDS).
add_executable(test_miss_events test_miss_events.cpp)
target_include_directories(test_miss_events PRIVATE ${CMAKE_SOURCE_DIR}/components/tools)
target_link_libraries(test_miss_events PRIVATE GTest::gtest_main)
add_test(NAME tools_miss_events COMMAND test_miss_events)
set_tests_properties(tools_miss_events PROPERTIES LABELS components)

# hqp-timer-probe runs and reports its periods (what it measures is the machine's, not checked).
add_test(NAME tools_timer_probe COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_timer_probe.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(tools_timer_probe PROPERTIES LABELS components TIMEOUT 30)

# hqp-run-summary names the file and line of a recording it cannot use.
add_test(NAME tools_run_summary_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_run_summary_input.sh ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_SOURCE_DIR}/geometry/robots/talos/talos_reduced.urdf)
# hqp-run-summary's targets by publication stamp (a target received after later states).
add_test(NAME tools_run_summary_segments
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_run_summary_segments.sh ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_SOURCE_DIR}/geometry/robots/talos ${CMAKE_SOURCE_DIR}/tests/data/run_summary/two_talos_states.jsonl)

set_tests_properties(dds_common dds_roundtrip dds_liveliness dds_hqp_topic PROPERTIES
  ENVIRONMENT "${HQP_DDS_TEST_ENV}" LABELS dds)
set_tests_properties(dds_roundtrip dds_liveliness dds_hqp_topic PROPERTIES TIMEOUT 120)

# The control processes robot_state and collision, and the tools hqp-record / hqp-target
# (components/robot_state, components/collision, components/tools): real processes, domains
# 84-90, a namespace with the test's pid, stderr of each process in a log file of the test.
if(TARGET robot_state AND TARGET collision)
  add_library(hqp_component_test_support STATIC component_support.cpp)
  target_include_directories(hqp_component_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(hqp_component_test_support PUBLIC hqp_dds_common hqp_dds_test_support)

  add_executable(test_robot_state test_robot_state.cpp)
  target_link_libraries(test_robot_state PRIVATE hqp_component_test_support hqp_robot_state_layout GTest::gtest_main)
  target_compile_definitions(test_robot_state PRIVATE HQP_ROBOT_STATE_EXE="$<TARGET_FILE:robot_state>")
  add_dependencies(test_robot_state robot_state)
  add_test(NAME component_robot_state COMMAND test_robot_state)

  # robot_state's rule for the applied velocity (timeout, age of the answered state), no DDS.
  add_executable(test_command_policy test_command_policy.cpp ${CMAKE_SOURCE_DIR}/components/robot_state/command_policy.cpp)
  target_include_directories(test_command_policy PRIVATE ${CMAKE_SOURCE_DIR}/components/robot_state)
  target_link_libraries(test_command_policy PRIVATE GTest::gtest_main)
  add_test(NAME component_robot_state_command_policy COMMAND test_command_policy)
  set_tests_properties(component_robot_state_command_policy PROPERTIES LABELS "components")

  add_executable(test_collision_component test_collision.cpp)
  target_link_libraries(test_collision_component PRIVATE hqp_component_test_support hqp_robot_state_layout
                        hqp_collision_block GTest::gtest_main)
  target_compile_definitions(test_collision_component PRIVATE
    HQP_COLLISION_EXE="$<TARGET_FILE:collision>"
    HQP_COMPONENTS_CONFIG_DIR="${CMAKE_SOURCE_DIR}/components/config")
  add_dependencies(test_collision_component collision)
  add_test(NAME component_collision COMMAND test_collision_component)

  # collision's block builder and config without DDS traffic (plane / witness rows, row names,
  # no allocation after warm-up).
  add_executable(test_damper_block test_damper_block.cpp ${CMAKE_SOURCE_DIR}/tests/support/operator_new_counter.cpp)
  target_link_libraries(test_damper_block PRIVATE hqp_collision_block GTest::gtest_main)
  target_include_directories(test_damper_block PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  add_test(NAME component_collision_block COMMAND test_damper_block)
  set_tests_properties(component_collision_block PROPERTIES LABELS "components" TIMEOUT 180)

  add_test(NAME component_record_target
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_record_target.sh
                   $<TARGET_FILE:robot_state> $<TARGET_FILE:hqp-record> $<TARGET_FILE:hqp-target>
                   ${CMAKE_SOURCE_DIR}/components/config/robot_state_panda.json)

  set_tests_properties(component_robot_state component_collision component_record_target PROPERTIES
    ENVIRONMENT "${HQP_DDS_TEST_ENV}" LABELS "dds;components" TIMEOUT 180)
endif()

# hqp_solver (components/hqp_solver): core tests without DDS, and the process test (domains 91-93).
if(TARGET hqp_controller)
  add_subdirectory(hqp_solver)
endif()
