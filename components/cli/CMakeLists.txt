# hqp_cli: header-only helpers of the command-line tools and processes (no DDS: the offline tools
# and the controller core use it too): number parsing and range checks, bounded log-once keys.
add_library(hqp_cli INTERFACE)
target_include_directories(hqp_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
