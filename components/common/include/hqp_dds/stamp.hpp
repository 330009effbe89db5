// Time stamps of the messages (builtin_interfaces/Time, system clock).
#pragma once

#include <chrono>

#include "builtin_interfaces/msg/Time.h"

namespace hqp::dds {

builtin_interfaces::msg::Time to_stamp(std::chrono::system_clock::time_point t);
builtin_interfaces::msg::Time now_stamp();
double to_seconds(const builtin_interfaces::msg::Time& t);

}  // namespace hqp::dds
