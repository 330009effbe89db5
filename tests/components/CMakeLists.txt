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

set_tests_properties(dds_common dds_roundtrip dds_liveliness dds_hqp_topic PROPERTIES
  ENVIRONMENT "${HQP_DDS_TEST_ENV}" LABELS dds)
set_tests_properties(dds_roundtrip dds_liveliness dds_hqp_topic PROPERTIES TIMEOUT 120)
