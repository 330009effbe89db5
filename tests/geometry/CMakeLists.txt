# Tests of geometry/. The robots come from ../shared/robots when present (all four), otherwise
# from the copy in geometry/robots (TALOS, Panda). iCub is only in ../shared/robots: its test
# looks there (HQP_SHARED_ROBOTS_DIR) and fails, naming the path, when it is missing.
include(GoogleTest)
set(HQP_SHARED_ROBOTS_DIR ${CMAKE_SOURCE_DIR}/../shared/robots)
set(HQP_ROBOTS_DIR ${HQP_SHARED_ROBOTS_DIR})
if(NOT EXISTS ${HQP_ROBOTS_DIR}/talos/talos_reduced.urdf)
  set(HQP_ROBOTS_DIR ${CMAKE_SOURCE_DIR}/geometry/robots)
endif()
file(GLOB HQP_GEOMETRY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${HQP_GEOMETRY_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(geometry_${name} ${src})
  target_link_libraries(geometry_${name} PRIVATE hqp_geometry GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(geometry_${name} PRIVATE
    HQP_ROBOTS_DIR="${HQP_ROBOTS_DIR}"
    HQP_SHARED_ROBOTS_DIR="${HQP_SHARED_ROBOTS_DIR}"
    HQP_GEOMETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(name STREQUAL "test_no_allocation")
    target_sources(geometry_${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/operator_new_counter.cpp)
    target_include_directories(geometry_${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  endif()
  gtest_discover_tests(geometry_${name} TEST_PREFIX "geometry." DISCOVERY_TIMEOUT 60)
endforeach()

# test_hqp_model runs the built command-line tool.
if(TARGET hqp-model AND TARGET geometry_test_hqp_model)
  add_dependencies(geometry_test_hqp_model hqp-model)
  target_compile_definitions(geometry_test_hqp_model PRIVATE HQP_MODEL_EXE="$<TARGET_FILE:hqp-model>")
endif()
