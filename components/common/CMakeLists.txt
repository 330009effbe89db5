# hqp_dds_common: participant from the one XML profile file, QoS presets, typed endpoints,
# waits, discovery monitor, type registry, logger and shutdown flag (docs/dds.md).
add_library(hqp_dds_common STATIC
  src/options.cpp
  src/topics.cpp
  src/log.cpp
  src/shutdown.cpp
  src/stamp.cpp
  src/participant.cpp
  src/qos.cpp
  src/wait.cpp
  src/graph.cpp
  src/json.cpp
  src/samples.cpp
  src/registry.cpp
  src/realtime.cpp)
target_include_directories(hqp_dds_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hqp_dds_common PUBLIC hqp_idl hqp_cli fastrtps fastcdr PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(hqp_dds_common PRIVATE
  HQP_DEFAULT_PROFILES_FILE="${HQP_DDS_PROFILES_FILE}")
