#include "hqp_dds/stamp.hpp"

namespace hqp::dds {

builtin_interfaces::msg::Time to_stamp(std::chrono::system_clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  builtin_interfaces::msg::Time s;
  s.sec(static_cast<int32_t>(ns / 1000000000LL));
  s.nanosec(static_cast<uint32_t>(ns % 1000000000LL));
  return s;
}

builtin_interfaces::msg::Time now_stamp() { return to_stamp(std::chrono::system_clock::now()); }

double to_seconds(const builtin_interfaces::msg::Time& t) {
  return static_cast<double>(t.sec()) + 1e-9 * static_cast<double>(t.nanosec());
}

}  // namespace hqp::dds
