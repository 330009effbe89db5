# Command-line tools (no solver/geometry dependency).
add_executable(hqp-topic
  hqp_topic.cpp
  topic_list.cpp
  topic_echo.cpp
  topic_hz.cpp
  topic_reader.cpp
  raw_type.cpp)
target_link_libraries(hqp-topic PRIVATE hqp_dds_common)

add_executable(hqp-test-pub hqp_test_pub.cpp)
target_link_libraries(hqp-test-pub PRIVATE hqp_dds_common)

# hqp-record: control topics to JSONL; hqp-target: one latched TaskTarget from the CLI.
add_executable(hqp-record hqp_record.cpp record_sink.cpp)
target_link_libraries(hqp-record PRIVATE hqp_dds_common)

add_executable(hqp-target hqp_target.cpp)
target_link_libraries(hqp-target PRIVATE hqp_dds_common)

# hqp-loop-bench: latency of a running graph from its stamps and diagnostics (bench_loop.sh).
add_executable(hqp-loop-bench hqp_loop_bench.cpp)
target_link_libraries(hqp-loop-bench PRIVATE hqp_dds_common)

# hqp-timer-probe: the wake-up lateness of an empty periodic loop, the machine's own floor under
# the graph's missed cycles (bench_loop.sh runs it first). No DDS traffic.
add_executable(hqp-timer-probe hqp_timer_probe.cpp)
target_link_libraries(hqp-timer-probe PRIVATE hqp_dds_common)
