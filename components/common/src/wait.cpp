#include "hqp_dds/wait.hpp"

#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

namespace hqp::dds {
namespace {

eprosima::fastrtps::Duration_t left_until(std::chrono::steady_clock::time_point deadline) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      deadline - std::chrono::steady_clock::now())
                      .count();
  if (ns <= 0) return eprosima::fastrtps::Duration_t(0, 0);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000LL),
                                        static_cast<uint32_t>(ns % 1000000000LL));
}

// Waits on `entity`'s status condition for `mask` until matched() holds or the deadline passes.
template <class Entity, class Matched>
bool wait_status(Entity* entity, const fdds::StatusMask& mask, std::chrono::milliseconds timeout,
                 Matched matched) {
  if (entity == nullptr) return false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  fdds::StatusCondition& cond = entity->get_statuscondition();
  const fdds::StatusMask previous = cond.get_enabled_statuses();
  fdds::StatusMask wanted = previous;
  wanted << mask;
  cond.set_enabled_statuses(wanted);
  fdds::WaitSet ws;
  ws.attach_condition(cond);
  bool ok = matched();
  while (!ok && std::chrono::steady_clock::now() < deadline) {
    fdds::ConditionSeq active;
    ws.wait(active, left_until(deadline));
    ok = matched();  // reading the status also resets the trigger
  }
  ws.detach_condition(cond);
  cond.set_enabled_statuses(previous);
  return ok;
}

}  // namespace

bool wait_for_matched(fdds::DataWriter* writer, std::size_t count, std::chrono::milliseconds timeout) {
  return wait_status(writer, fdds::StatusMask::publication_matched(), timeout, [&] {
    fdds::PublicationMatchedStatus s;
    writer->get_publication_matched_status(s);
    return static_cast<std::size_t>(s.current_count) >= count;
  });
}

bool wait_for_matched(fdds::DataReader* reader, std::size_t count, std::chrono::milliseconds timeout) {
  return wait_status(reader, fdds::StatusMask::subscription_matched(), timeout, [&] {
    fdds::SubscriptionMatchedStatus s;
    reader->get_subscription_matched_status(s);
    return static_cast<std::size_t>(s.current_count) >= count;
  });
}

bool wait_for_data(fdds::DataReader* reader, std::chrono::milliseconds timeout) {
  if (reader == nullptr) return false;
  const auto ms = timeout.count();
  return reader->wait_for_unread_message(
      eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms / 1000),
                                     static_cast<uint32_t>((ms % 1000) * 1000000)));
}

}  // namespace hqp::dds
