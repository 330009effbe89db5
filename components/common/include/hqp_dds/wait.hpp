// Blocking waits on DDS statuses, with a timeout, woken by the middleware (WaitSet on the
// entity's StatusCondition): never a sleep loop.
#pragma once

#include <chrono>
#include <cstddef>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

namespace hqp::dds {

namespace fdds = eprosima::fastdds::dds;

// Until the writer is matched with at least `count` readers; false on timeout.
bool wait_for_matched(fdds::DataWriter* writer, std::size_t count, std::chrono::milliseconds timeout);

// Until the reader is matched with at least `count` writers; false on timeout.
bool wait_for_matched(fdds::DataReader* reader, std::size_t count, std::chrono::milliseconds timeout);

// Until the reader holds an unread sample; false on timeout.
bool wait_for_data(fdds::DataReader* reader, std::chrono::milliseconds timeout);

}  // namespace hqp::dds
