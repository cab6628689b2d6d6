// The raw Fast DDS baseline: the generated type on the plain DDS API, same loopback participant
// profile and same XML QoS profile ("state") as the bus, same wait (wait_for_unread_message) and
// take (take_next_sample). No conversion: the pong echoes the sample it took.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>

#include "fastdds_backend.hpp"
#include "pingpong.hpp"
#include "wheel_commandPubSubTypes.h"

namespace wmr::bus::bench {
namespace {

namespace dds = eprosima::fastdds::dds;

class RawFastdds final : public Endpoint {
 public:
  RawFastdds(Role role, const EndpointSpec& spec) {
    const std::string dir = deploy_dir();
    fastdds::load_profiles_file(dir + "/dds/fastdds_loopback.xml", "DDS profile file");
    fastdds::load_profiles_file(dir + "/qos/fastdds_profiles.xml", "QoS profile file");
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos pq;
    const std::string profile = spec.transport == "udp" ? "lo_udp" : "lo_shm_udp";
    if (factory->get_participant_qos_from_profile(profile, pq) != ReturnCode_t::RETCODE_OK ||
        !fastdds::address_violations(pq).empty()) {
      throw std::runtime_error("raw fastdds: profile " + profile + " missing or not loopback");
    }
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(spec.domain), pq);
    if (participant_ == nullptr) throw std::runtime_error("raw fastdds: no participant");
    dds::TypeSupport type(new wmr::msg::WheelCommandPubSubType());
    type.register_type(participant_);
    auto* ping =
        participant_->create_topic("bench/ping", type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    auto* pong =
        participant_->create_topic("bench/pong", type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    auto* pub = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    auto* sub = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    writer_ = pub->create_datawriter_with_profile(role == Role::kPing ? ping : pong, "state");
    reader_ = sub->create_datareader_with_profile(role == Role::kPing ? pong : ping, "state");
    if (writer_ == nullptr || reader_ == nullptr) {
      throw std::runtime_error("raw fastdds: no writer/reader");
    }
    sample_.robot("mario");
    sample_.stamp_ns(1'700'000'000'000'000'000);
    sample_.omega_right(1.25);
    sample_.omega_left(-0.75);
  }
  ~RawFastdds() override {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  RawFastdds(const RawFastdds&) = delete;
  RawFastdds& operator=(const RawFastdds&) = delete;

  bool wait_matched(std::chrono::milliseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      dds::PublicationMatchedStatus w;
      dds::SubscriptionMatchedStatus r;
      writer_->get_publication_matched_status(w);
      reader_->get_subscription_matched_status(r);
      if (w.current_count > 0 && r.current_count > 0) return true;
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  bool send(std::uint32_t seq) override {
    sample_.seq(seq);
    return writer_->write(&sample_);
  }
  bool wait_for(std::uint32_t seq, std::chrono::nanoseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      while (reader_->take_next_sample(&in_, &info_) == ReturnCode_t::RETCODE_OK) {
        if (info_.valid_data && in_.seq() == seq) return true;
      }
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) return false;
      reader_->wait_for_unread_message(duration(left));
    }
  }
  bool serve(std::chrono::nanoseconds timeout, bool& stop) override {
    bool any = false;
    while (reader_->take_next_sample(&in_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (!info_.valid_data) continue;
      any = true;
      if (in_.seq() == kStopSeq) stop = true;
      writer_->write(&in_);
    }
    if (!any) reader_->wait_for_unread_message(duration(timeout));
    return any;
  }

 private:
  static eprosima::fastrtps::Duration_t duration(std::chrono::nanoseconds d) {
    const auto ns = d.count();
    return {static_cast<std::int32_t>(ns / 1'000'000'000),
            static_cast<std::uint32_t>(ns % 1'000'000'000)};
  }

  dds::DomainParticipant* participant_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  wmr::msg::WheelCommand sample_;
  wmr::msg::WheelCommand in_;
  dds::SampleInfo info_;
};

}  // namespace

std::unique_ptr<Endpoint> make_raw_fastdds_endpoint(Role role, const EndpointSpec& spec) {
  return std::make_unique<RawFastdds>(role, spec);
}

}  // namespace wmr::bus::bench
