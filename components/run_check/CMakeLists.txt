# run_check: checks recorded robot states against the robot model (joint limits, collision
# distances, frame and CoM positions). Library hqp_run_check (used by tests/integration) and the
# tool hqp-run-summary (summary of an hqp-record JSONL file; used by launch_scripts/talos_demo.sh).
add_library(hqp_run_check STATIC run_check.cpp)
target_include_directories(hqp_run_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hqp_run_check PUBLIC hqp_geometry)

add_executable(hqp-run-summary hqp_run_summary.cpp)
target_link_libraries(hqp-run-summary PRIVATE hqp_run_check hqp_cli nlohmann_json::nlohmann_json)
