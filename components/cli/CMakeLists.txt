# hqp_cli: header-only helpers of the command-line tools (no DDS: the offline tools use it too).
add_library(hqp_cli INTERFACE)
target_include_directories(hqp_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
