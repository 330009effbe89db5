// hqp_dds_mirror: the far end of the round-trip test. For every known type it republishes each
// sample read on rt/<ns>/ping/<topic> to rt/<ns>/pong/<topic>, unchanged, until SIGTERM.
#include <memory>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "endpoints_by_type.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/shutdown.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;

class Mirror : public fdds::DataReaderListener {
 public:
  explicit Mirror(fdds::TopicDataType* type) : type_(type), data_(type->createData()) {}
  ~Mirror() override { type_->deleteData(data_); }
  fdds::DataWriter* writer = nullptr;

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(data_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) writer->write(data_);
    }
  }

 private:
  std::unique_ptr<fdds::TopicDataType> type_;
  void* data_;
};

}  // namespace

int main(int argc, char** argv) {
  hqp::log::set_program("hqp_dds_mirror");
  hqp::install_shutdown_handlers();
  hqp::dds::DdsOptions opts;
  hqp::dds::parse_dds_flags(argc, argv, opts);
  std::vector<std::unique_ptr<Mirror>> mirrors;  // outlive the participant's readers
  hqp::dds::Participant p(opts, "hqp_dds_mirror");  // StatusMask::none(): readers own listeners
  for (const hqp::dds::KnownType& k : hqp::dds::known_types()) {
    mirrors.push_back(std::make_unique<Mirror>(k.make_type()));
    mirrors.back()->writer = hqp::test::make_writer(p, k, hqp::test::pong_topic(p, k));
    hqp::test::make_reader(p, k, hqp::test::ping_topic(p, k), mirrors.back().get());
  }
  hqp::log::info("mirroring ", mirrors.size(), " types");
  while (!hqp::wait_for_shutdown(std::chrono::seconds(60))) {
  }
  return 0;
}
