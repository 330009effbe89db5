# robot_state: publishes the robot state; simulation mode integrates the commanded velocity.
# hqp_robot_state_layout (the RobotState <-> (q, v) mapping) is also used by collision.
add_library(hqp_robot_state_layout STATIC state_layout.cpp)
target_include_directories(hqp_robot_state_layout PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hqp_robot_state_layout PUBLIC hqp_geometry hqp_idl)

add_executable(robot_state
  main.cpp
  robot_state_config.cpp
  command_check.cpp
  command_input.cpp
  command_policy.cpp
  control_loop.cpp
  sim_robot.cpp
  timed_loop.cpp)
# cli_args.hpp: the option parser of components/tools.
target_include_directories(robot_state PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tools)
target_link_libraries(robot_state PRIVATE hqp_robot_state_layout hqp_dds_common nlohmann_json::nlohmann_json)
