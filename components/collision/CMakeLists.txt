# collision: velocity-damper rows of the self-collision and obstacle distances, as one
# constraint block per robot state. Uses robot_state's state layout library.
add_library(hqp_collision_block STATIC damper_block.cpp collision_config.cpp)
target_link_libraries(hqp_collision_block PUBLIC hqp_robot_state_layout hqp_geometry nlohmann_json::nlohmann_json PRIVATE hqp_cli)
target_include_directories(hqp_collision_block PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(collision main.cpp collision_node.cpp)
target_include_directories(collision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tools)
target_link_libraries(collision PRIVATE hqp_collision_block hqp_dds_common nlohmann_json::nlohmann_json)
