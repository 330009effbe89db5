# Multi-process integration tests of the TALOS graph (robot_state + collision + hqp_solver as real
# processes; domains 100-110, namespaces with the test's pid; labels dds;integration). They are
# RUN_SERIAL: each runs a 1 kHz graph, and two at once on a 2-core machine would test the
# scheduler. Shell tests: two hosts in network namespaces (veth pair, multicast and discovery
# server), inspection with tshark and a Cyclone DDS reader.
set(HQP_IT_TALOS_DIR ${CMAKE_SOURCE_DIR}/geometry/robots/talos)

add_executable(test_integration_graph test_graph.cpp graph_fixture.cpp ../components/component_support.cpp)
target_include_directories(test_integration_graph PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/components)
target_link_libraries(test_integration_graph PRIVATE hqp_dds_common hqp_dds_test_support hqp_run_check GTest::gtest_main)
target_compile_definitions(test_integration_graph PRIVATE
  HQP_SOLVER_EXE="$<TARGET_FILE:hqp_solver_node>"
  HQP_COLLISION_EXE="$<TARGET_FILE:collision>"
  HQP_ROBOT_STATE_EXE="$<TARGET_FILE:robot_state>"
  HQP_COMPONENTS_CONFIG_DIR="${CMAKE_SOURCE_DIR}/components/config"
  HQP_INTEGRATION_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  HQP_TALOS_DIR="${HQP_IT_TALOS_DIR}")
add_dependencies(test_integration_graph hqp_solver_node collision robot_state)

set(HQP_IT_ENV "HQP_DDS_PROFILES_FILE=${CMAKE_SOURCE_DIR}/components/config/dds_profiles.xml;HQP_DDS_PROFILE=hqp_local")
set(HQP_IT_GRAPH_TESTS
  ReachesHandTargetWithinLimitsAndClearance UnreachableTargetConvergesToLeastError
  LevelsMovedByConfigurationChangeTheHierarchy CollisionKilledHoldsAndRestartResumes
  RobotStateKilledSolverWaitsAndRestartResumes BadBlocksAreRejectedWithoutDisturbingOtherLevels)
foreach(t ${HQP_IT_GRAPH_TESTS})
  add_test(NAME integration.${t} COMMAND test_integration_graph --gtest_filter=TalosGraph.${t})
  set_tests_properties(integration.${t} PROPERTIES
    ENVIRONMENT "${HQP_IT_ENV}" LABELS "dds;integration" RUN_SERIAL TRUE TIMEOUT 240)
endforeach()

# Shell tests: the binaries they run, as arguments.
set(HQP_IT_BINS
  $<TARGET_FILE:robot_state> $<TARGET_FILE:collision> $<TARGET_FILE:hqp_solver_node>
  $<TARGET_FILE:hqp-record> $<TARGET_FILE:hqp-target> $<TARGET_FILE:hqp-topic> $<TARGET_FILE:hqp-test-pub>)

add_test(NAME integration.two_hosts_multicast
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_two_hosts.sh multicast 106 ${HQP_IT_BINS})
add_test(NAME integration.two_hosts_discovery_server
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_two_hosts.sh server 107 ${HQP_IT_BINS})
add_test(NAME integration.two_hosts_discovery_server_env
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_two_hosts.sh server_env 110 ${HQP_IT_BINS})
add_test(NAME integration.inspect_tshark
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_inspect_tshark.sh 108 ${HQP_IT_BINS})
set_tests_properties(integration.two_hosts_multicast integration.two_hosts_discovery_server
                     integration.two_hosts_discovery_server_env integration.inspect_tshark PROPERTIES
  ENVIRONMENT "${HQP_IT_ENV}" LABELS "dds;integration" RUN_SERIAL TRUE TIMEOUT 180
  SKIP_RETURN_CODE 77)

# launch_scripts/bench_loop.sh for 3 s (the report's figures and counts, the machine probe, the
# processes stopped): the binaries of this build.
add_test(NAME integration.bench_loop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_loop.sh 111 ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(integration.bench_loop PROPERTIES
  ENVIRONMENT "${HQP_IT_ENV}" LABELS "dds;integration" RUN_SERIAL TRUE TIMEOUT 120)

# Cyclone DDS reader of a Fast DDS topic: built only when Debian's cyclonedds-dev is installed.
find_package(CycloneDDS QUIET CONFIG)
find_program(HQP_IDLC idlc)
include(CheckLanguage)
check_language(C)
if(CycloneDDS_FOUND AND HQP_IDLC AND CMAKE_C_COMPILER)
  enable_language(C)
  set(HQP_CYC_IDL ${CMAKE_CURRENT_SOURCE_DIR}/cyclone/JointState_ros2.idl)
  set(HQP_CYC_GEN ${CMAKE_CURRENT_BINARY_DIR}/cyclone_gen)
  add_custom_command(
    OUTPUT ${HQP_CYC_GEN}/JointState_ros2.c ${HQP_CYC_GEN}/JointState_ros2.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${HQP_CYC_GEN}
    COMMAND ${HQP_IDLC} -o ${HQP_CYC_GEN} ${HQP_CYC_IDL}
    DEPENDS ${HQP_CYC_IDL}
    COMMENT "idlc JointState_ros2.idl")
  add_executable(hqp_cyclone_reader cyclone/cyclone_reader.c ${HQP_CYC_GEN}/JointState_ros2.c)
  target_include_directories(hqp_cyclone_reader PRIVATE ${HQP_CYC_GEN})
  target_link_libraries(hqp_cyclone_reader PRIVATE CycloneDDS::ddsc)
  add_test(NAME integration.inspect_cyclone
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_inspect_cyclone.sh 109 $<TARGET_FILE:hqp_cyclone_reader>
                   ${HQP_IT_BINS})
  set_tests_properties(integration.inspect_cyclone PROPERTIES
    ENVIRONMENT "${HQP_IT_ENV}" LABELS "dds;integration" RUN_SERIAL TRUE TIMEOUT 120)
else()
  message(STATUS "tests/integration: cyclonedds not found, integration.inspect_cyclone not built")
endif()
