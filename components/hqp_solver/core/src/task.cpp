#include "hqp_controller/task.hpp"

#include <stdexcept>

namespace hqp::controller {

void Task::setTarget(const TargetUpdate&) {
  throw std::invalid_argument("task '" + name() + "' (" + toString(config_.type) + ") takes no target");
}

}  // namespace hqp::controller
