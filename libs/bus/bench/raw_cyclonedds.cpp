// The raw Cyclone DDS baseline: the idlc C type on the plain C API, the same loopback
// configuration and the same QoS as the bus's "state" profile, same wait (a wait set on a read
// condition) and take (loaned dds_take). No conversion: the pong echoes the sample it took.
#include <dds/dds.h>

#include <stdexcept>
#include <thread>

#include "cyclonedds_backend.hpp"
#include "pingpong.hpp"
#include "wheel_command.h"

namespace wmr::bus::bench {
namespace {

class RawCyclonedds final : public Endpoint {
 public:
  RawCyclonedds(Role role, const EndpointSpec& spec) : domain_id_(spec.domain) {
    const std::string path = deploy_dir() + "/dds/cyclonedds_loopback.xml";
    const std::string xml = internal::read_file(path, "DDS profile file");
    if (!internal::cyclonedds_address_violations(xml, path).empty()) {
      throw std::runtime_error("raw cyclonedds: " + path + " is not loopback-only");
    }
    domain_ = dds_create_domain(spec.domain, xml.c_str());
    if (domain_ < 0) throw std::runtime_error("raw cyclonedds: no domain");
    participant_ = dds_create_participant(spec.domain, nullptr, nullptr);
    const dds_entity_t ping =
        dds_create_topic(participant_, &wmr_msg_WheelCommand_desc, "bench/ping", nullptr, nullptr);
    const dds_entity_t pong =
        dds_create_topic(participant_, &wmr_msg_WheelCommand_desc, "bench/pong", nullptr, nullptr);
    std::optional<internal::QosProfile> state;
    for (auto& p : internal::load_qos_yaml(deploy_dir() + "/qos/cyclonedds_qos.yaml")) {
      if (p.name == "state") state = p;
    }
    if (!state) throw std::runtime_error("raw cyclonedds: no 'state' profile");
    dds_qos_t* qos = cyclonedds::make_qos(*state);
    writer_ = dds_create_writer(participant_, role == Role::kPing ? ping : pong, qos, nullptr);
    reader_ = dds_create_reader(participant_, role == Role::kPing ? pong : ping, qos, nullptr);
    dds_delete_qos(qos);
    if (writer_ < 0 || reader_ < 0) throw std::runtime_error("raw cyclonedds: no writer/reader");
    waitset_ = dds_create_waitset(participant_);
    dds_waitset_attach(waitset_, dds_create_readcondition(reader_, DDS_ANY_STATE), 0);
    std::snprintf(sample_.robot, sizeof sample_.robot, "mario");
    sample_.stamp_ns = 1'700'000'000'000'000'000;
    sample_.omega_right = 1.25;
    sample_.omega_left = -0.75;
  }
  ~RawCyclonedds() override {
    dds_delete(participant_);
    dds_delete(domain_);
  }
  RawCyclonedds(const RawCyclonedds&) = delete;
  RawCyclonedds& operator=(const RawCyclonedds&) = delete;

  bool wait_matched(std::chrono::milliseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      dds_publication_matched_status_t w{};
      dds_subscription_matched_status_t r{};
      dds_get_publication_matched_status(writer_, &w);
      dds_get_subscription_matched_status(reader_, &r);
      if (w.current_count > 0 && r.current_count > 0) return true;
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  bool send(std::uint32_t seq) override {
    sample_.seq = seq;
    return dds_write(writer_, &sample_) == DDS_RETCODE_OK;
  }
  bool wait_for(std::uint32_t seq, std::chrono::nanoseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      void* samples[1] = {nullptr};
      dds_sample_info_t info[1];
      while (dds_take(reader_, samples, info, 1, 1) > 0) {
        const bool hit =
            info[0].valid_data && static_cast<const wmr_msg_WheelCommand*>(samples[0])->seq == seq;
        dds_return_loan(reader_, samples, 1);
        samples[0] = nullptr;
        if (hit) return true;
      }
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) return false;
      dds_waitset_wait(waitset_, nullptr, 0, static_cast<dds_duration_t>(left.count()));
    }
  }
  bool serve(std::chrono::nanoseconds timeout, bool& stop) override {
    bool any = false;
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    while (dds_take(reader_, samples, info, 1, 1) > 0) {
      if (info[0].valid_data) {
        any = true;
        const auto* s = static_cast<const wmr_msg_WheelCommand*>(samples[0]);
        if (s->seq == kStopSeq) stop = true;
        dds_write(writer_, s);
      }
      dds_return_loan(reader_, samples, 1);
      samples[0] = nullptr;
    }
    if (!any) dds_waitset_wait(waitset_, nullptr, 0, static_cast<dds_duration_t>(timeout.count()));
    return any;
  }

 private:
  std::uint32_t domain_id_;
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  dds_entity_t writer_ = 0;
  dds_entity_t reader_ = 0;
  dds_entity_t waitset_ = 0;
  wmr_msg_WheelCommand sample_{};
};

}  // namespace

std::unique_ptr<Endpoint> make_raw_cyclonedds_endpoint(Role role, const EndpointSpec& spec) {
  return std::make_unique<RawCyclonedds>(role, spec);
}

}  // namespace wmr::bus::bench
