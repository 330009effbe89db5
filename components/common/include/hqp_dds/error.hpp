// The exception of hqp_dds_common (kept apart so that light files need not include DDS headers).
#pragma once

#include <stdexcept>

namespace hqp::dds {

struct DdsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace hqp::dds
