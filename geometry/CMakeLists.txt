# geometry/: robot model (URDF), kinematics, collision distances and limit rows (no DDS).
#
# Dependencies:
#   Eigen, urdfdom (URDF parsing; brings tinyxml2, used for SRDF), FCL + libccd (narrow phase,
#   signed distance), nlohmann-json (obstacle files, hqp-model --json).
#   assimp: loads the binary STL (TALOS, Panda, UR5) and COLLADA .dae (iCub) collision meshes.
#   Writing our own STL reader would be easy, but a COLLADA reader (polylists, node transforms,
#   up-axis) is not, and assimp is packaged on Debian 12 and already used by the peers (hpp-fcl).
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(tinyxml2 REQUIRED)

file(GLOB HQP_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hqp_geometry ${HQP_GEOMETRY_SOURCES})
target_include_directories(hqp_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(hqp_geometry PUBLIC Eigen3::Eigen fcl
                      PRIVATE ${urdfdom_LIBRARIES} assimp::assimp tinyxml2::tinyxml2
                              nlohmann_json::nlohmann_json)
set_target_properties(hqp_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(hqp_geometry PUBLIC
  HQP_GEOMETRY_ROBOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/robots")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/hqp_model.cpp)
  add_executable(hqp-model tools/hqp_model.cpp)
  target_link_libraries(hqp-model PRIVATE hqp_geometry nlohmann_json::nlohmann_json)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/geometry_bench.cpp)
  add_executable(hqp-geometry-bench bench/geometry_bench.cpp)
  target_link_libraries(hqp-geometry-bench PRIVATE hqp_geometry)
endif()
