# Tests of geometry/. The robots come from ../shared/robots when present (all four), otherwise
# from the copy in geometry/robots (TALOS, Panda).
include(GoogleTest)
set(HQP_ROBOTS_DIR ${CMAKE_SOURCE_DIR}/../shared/robots)
if(NOT EXISTS ${HQP_ROBOTS_DIR}/talos/talos_reduced.urdf)
  set(HQP_ROBOTS_DIR ${CMAKE_SOURCE_DIR}/geometry/robots)
endif()
file(GLOB HQP_GEOMETRY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${HQP_GEOMETRY_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(geometry_${name} ${src})
  target_link_libraries(geometry_${name} PRIVATE hqp_geometry GTest::gtest_main)
  target_compile_definitions(geometry_${name} PRIVATE
    HQP_ROBOTS_DIR="${HQP_ROBOTS_DIR}"
    HQP_GEOMETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(geometry_${name} TEST_PREFIX "geometry." DISCOVERY_TIMEOUT 60)
endforeach()
