// Fast DDS backend specifics: conversions without DDS, the QoS files agree, the loopback guard on
// participant QoS, and the radio flow controller measured in bytes on the wire.
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <filesystem>
#include <iostream>

#include "fastdds_backend.hpp"
#include "fastdds_convert.hpp"
#include "shm_cleanup.hpp"
#include "test_support.hpp"
#include "wmr/bus/cdr.hpp"

namespace wmr::bus::test {
namespace {

namespace dds = eprosima::fastdds::dds;

template <class T>
void convert_round_trip() {
  SCOPED_TRACE(std::string(T::kTypeName));
  const T in = make_sample<T>(7);
  typename fastdds::Types<T>::Gen gen;
  ASSERT_TRUE(fastdds::to_fastdds(in, gen));
  T out{};
  ASSERT_TRUE(fastdds::from_fastdds(gen, out));
  EXPECT_EQ(differences(in, out), std::vector<std::string>{});
}

TEST(FastddsConvert, EveryTypeRoundTripsWithoutDds) {
  std::apply([](auto... m) { (convert_round_trip<decltype(m)>(), ...); }, AllMessages{});
}

template <class T>
void check_type_name() {
  typename fastdds::Types<T>::PubSub type;
  EXPECT_EQ(std::string(type.getName()), std::string(T::kTypeName));
}

TEST(FastddsConvert, TypeNamesMatchTheIdl) {
  std::apply([](auto... m) { (check_type_name<decltype(m)>(), ...); }, AllMessages{});
}

// wmr's own CDR encoder (MCAP export, the Foxglove bridge) writes the bytes Fast DDS sends.
template <class T>
void check_own_cdr(const T& in) {
  SCOPED_TRACE(std::string(T::kTypeName) + " " + describe(in));
  typename fastdds::Types<T>::Gen gen;
  ASSERT_TRUE(fastdds::to_fastdds(in, gen));
  typename fastdds::Types<T>::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&gen)());
  ASSERT_TRUE(type.serialize(&gen, &payload));
  const std::vector<std::uint8_t> vendor(payload.data, payload.data + payload.length);
  EXPECT_EQ(to_cdr(in), vendor);
}

TEST(FastddsConvert, OwnCdrEncoderWritesTheVendorsBytes) {
  std::apply(
      [](auto... m) {
        (check_own_cdr(make_sample<decltype(m)>(7)), ...);
        (check_own_cdr(decltype(m){}), ...);  // empty strings and sequences
      },
      AllMessages{});
}

TEST(FastddsConvert, ShorterStringOverALongerOneInAReusedSample) {
  // Writers reuse one generated sample: a shorter string must not keep the old tail.
  TaskStatus a = make_sample<TaskStatus>(1);
  a.message = "distance";
  TaskStatus b = a;
  b.message = "time";
  wmr::msg::TaskStatus gen;
  ASSERT_TRUE(fastdds::to_fastdds(a, gen));
  ASSERT_TRUE(fastdds::to_fastdds(b, gen));
  TaskStatus out;
  ASSERT_TRUE(fastdds::from_fastdds(gen, out));
  EXPECT_EQ(out.message, "time");
}

TEST(FastddsConvert, OutOfRangeEnumIsRefused) {
  wmr::msg::TaskStatus gen;
  gen.state(static_cast<wmr::msg::TaskState>(17));
  TaskStatus out;
  EXPECT_FALSE(fastdds::from_fastdds(gen, out));
}

TEST(FastddsConvert, OversizedSequenceIsRefused) {
  Task t = make_sample<Task>(1);
  t.trajectory.params.resize(kTrajectoryParamsMax + 1);
  wmr::msg::Task gen;
  EXPECT_FALSE(fastdds::to_fastdds(t, gen));
}

TEST(FastddsProfiles, QosFilesOfBothVendorsAgree) {
  const std::string dir = deploy_dir();
  fastdds::load_profiles_file(dir + "/dds/fastdds_loopback.xml", "DDS profile file");
  fastdds::load_profiles_file(dir + "/qos/fastdds_profiles.xml", "QoS profile file");
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos pqos;
  ASSERT_EQ(factory->get_participant_qos_from_profile("lo_udp", pqos), ReturnCode_t::RETCODE_OK);
  ASSERT_TRUE(fastdds::address_violations(pqos).empty());
  dds::DomainParticipant* p = factory->create_participant(kFastGuard, pqos);
  ASSERT_NE(p, nullptr);
  dds::Publisher* pub = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  dds::Subscriber* sub = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  const auto yaml = internal::load_qos_yaml(dir + "/qos/cyclonedds_qos.yaml");
  std::vector<std::string> names;
  for (const auto& expected : yaml) {
    SCOPED_TRACE(expected.name);
    names.push_back(expected.name);
    dds::DataWriterQos wq;
    ASSERT_EQ(pub->get_datawriter_qos_from_profile(expected.name, wq), ReturnCode_t::RETCODE_OK);
    EXPECT_EQ(internal::describe(fastdds::to_profile(expected.name, wq)),
              internal::describe(expected));
    dds::DataReaderQos rq;
    ASSERT_EQ(sub->get_datareader_qos_from_profile(expected.name, rq), ReturnCode_t::RETCODE_OK);
    internal::QosProfile reader_expected = expected;
    reader_expected.flow.reset();  // writers only
    EXPECT_EQ(internal::describe(fastdds::to_profile(expected.name, rq)),
              internal::describe(reader_expected));
  }
  const std::string xml = internal::read_file(dir + "/qos/fastdds_profiles.xml", "qos");
  EXPECT_EQ(internal::fastdds_endpoint_profile_names(xml, "data_writer"), names);
  EXPECT_EQ(internal::fastdds_endpoint_profile_names(xml, "data_reader"), names);
  p->delete_contained_entities();
  factory->delete_participant(p);
}

TEST(FastddsGuard, LoopbackProfilesPassOthersAreExplained) {
  fastdds::load_profiles_file(deploy_dir() + "/dds/fastdds_loopback.xml", "DDS profile file");
  auto* factory = dds::DomainParticipantFactory::get_instance();
  for (const char* name : {"lo_shm_udp", "lo_udp"}) {
    dds::DomainParticipantQos q;
    ASSERT_EQ(factory->get_participant_qos_from_profile(name, q), ReturnCode_t::RETCODE_OK);
    EXPECT_EQ(fastdds::address_violations(q), std::vector<std::string>{}) << name;
  }
  dds::DomainParticipantQos q;
  ASSERT_EQ(factory->get_participant_qos_from_profile("lo_udp", q), ReturnCode_t::RETCODE_OK);
  // A UDP transport on every interface.
  auto open = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  q.transport().user_transports.push_back(open);
  auto v = fastdds::address_violations(q);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("without interfaceWhiteList"), std::string::npos) << v[0];
  open->interfaceWhiteList.emplace_back("192.168.1.10");
  v = fastdds::address_violations(q);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("192.168.1.10"), std::string::npos) << v[0];
  // Builtin transports, and the default (multicast) discovery.
  dds::DomainParticipantQos d;
  v = fastdds::address_violations(d);
  EXPECT_GE(v.size(), 2u);
  EXPECT_NE(internal::join(v).find("useBuiltinTransports"), std::string::npos);
}

// ---- the radio flow controller, measured on the wire ----

/// Bytes of the RTPS messages that carry user DATA (not discovery), as sent by one participant.
struct WireCount {
  std::atomic<std::uint64_t> bytes{0};
  std::atomic<std::uint64_t> messages{0};
};

/// True if the RTPS message has a DATA or DATA_FRAG submessage from a user (non-builtin) writer.
bool carries_user_data(const std::uint8_t* buf, std::uint32_t size) {
  if (size < 20 || std::memcmp(buf, "RTPS", 4) != 0) return false;
  std::uint32_t off = 20;
  while (off + 4 <= size) {
    const std::uint8_t id = buf[off];
    const bool little = (buf[off + 1] & 1) != 0;
    const auto len = static_cast<std::uint32_t>(little ? buf[off + 2] | (buf[off + 3] << 8)
                                                       : (buf[off + 2] << 8) | buf[off + 3]);
    if ((id == 0x15 || id == 0x16) && off + 4 + 12 <= size) {
      const std::uint8_t writer_kind = buf[off + 4 + 11];  // last octet of writerId
      if ((writer_kind & 0xC0) == 0) return true;          // 0xC0: builtin entity
    }
    if (len == 0) break;
    off += 4 + len;
  }
  return false;
}

struct CountingDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
  CountingDescriptor(std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low,
                     WireCount* c)
      : ChainingTransportDescriptor(std::move(low)), count(c) {}
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;
  WireCount* count;
};

class CountingTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  explicit CountingTransport(const CountingDescriptor& d) : ChainingTransport(d), descriptor_(d) {}
  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override {
    return &descriptor_;
  }
  bool send(eprosima::fastrtps::rtps::SenderResource* low,
            const eprosima::fastrtps::rtps::octet* buf, std::uint32_t size,
            eprosima::fastrtps::rtps::LocatorsIterator* begin,
            eprosima::fastrtps::rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    if (carries_user_data(buf, size)) {
      descriptor_.count->bytes += size;
      ++descriptor_.count->messages;
    }
    return low->send(buf, size, begin, end, timeout);
  }
  void receive(eprosima::fastdds::rtps::TransportReceiverInterface* next,
               const eprosima::fastrtps::rtps::octet* buf, std::uint32_t size,
               const eprosima::fastrtps::rtps::Locator_t& local,
               const eprosima::fastrtps::rtps::Locator_t& remote) override {
    next->OnDataReceived(buf, size, local, remote);
  }

 private:
  CountingDescriptor descriptor_;
};

eprosima::fastdds::rtps::TransportInterface* CountingDescriptor::create_transport() const {
  return new CountingTransport(*this);  // NOLINT: Fast DDS takes ownership
}

/// Intra-process delivery would bypass the transport (and the flow controller): these tests
/// put writer and reader in one process, as if they were two.
class NoIntraprocess {
 public:
  NoIntraprocess() { set(eprosima::fastrtps::INTRAPROCESS_OFF); }
  ~NoIntraprocess() { set(eprosima::fastrtps::INTRAPROCESS_FULL); }
  NoIntraprocess(const NoIntraprocess&) = delete;
  NoIntraprocess& operator=(const NoIntraprocess&) = delete;

 private:
  static void set(eprosima::fastrtps::IntraprocessDeliveryType t) {
    eprosima::fastrtps::LibrarySettingsAttributes s;
    s.intraprocess_delivery = t;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(s);
  }
};

struct FlowResult {
  double seconds = 0.0;
  std::uint64_t wire_bytes = 0;
  std::uint64_t wire_messages = 0;
  int written = 0;
  int received = 0;
};

/// Offers 200 wheel commands/s for `duration` on `profile` from a participant whose UDP
/// transport counts the user-data bytes it sends.
FlowResult offer(std::uint32_t domain, std::string_view profile, std::chrono::seconds duration) {
  const NoIntraprocess no_intraprocess;
  WireCount count;
  ParticipantOptions po = options(domain, "fastdds");
  po.participant_profile = "lo_udp";
  po.name = "flow_writer";
  auto writer_participant = fastdds::make_participant(
      internal::resolve_options(po, "fastdds"), [&](dds::DomainParticipantQos& q) {
        auto& t = q.transport().user_transports;
        ASSERT_EQ(t.size(), 1u);
        t[0] = std::make_shared<CountingDescriptor>(t[0], &count);
      });
  po.name = "flow_reader";
  auto reader_participant = make_participant(po);
  Reader<WheelCommand> reader(*reader_participant, "mario/wheel_cmd", profile);
  std::atomic<int> received{0};
  reader.on_data([&](const WheelCommand&, const SampleInfo&) { ++received; });
  Writer<WheelCommand> writer(*writer_participant, "mario/wheel_cmd", profile);
  EXPECT_TRUE(writer.wait_for_match(1, std::chrono::seconds(5)));
  EXPECT_TRUE(reader.wait_for_match(1, std::chrono::seconds(5)));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // a fresh budget period
  count.bytes = 0;
  count.messages = 0;
  received = 0;
  FlowResult r;
  WheelCommand c = make_sample<WheelCommand>(0);
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < duration) {
    c.seq = static_cast<std::uint32_t>(r.written++);
    writer.write(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.wire_bytes = count.bytes;  // what was sent while offering
  r.wire_messages = count.messages;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  r.received = received;
  reader.on_data({});
  return r;
}

TEST(FastddsFlow, RadioFlowWriterStaysWithinTheRadioBudget) {
  const FlowResult r = offer(kFastFlowMeasured, qos::kRadioFlow, std::chrono::seconds(4));
  const double rate = static_cast<double>(r.wire_bytes) / r.seconds;
  std::cout << "[flow] radio_flow: " << r.wire_bytes << " B in " << r.wire_messages
            << " messages over " << r.seconds << " s = " << rate << " B/s; " << r.received << " of "
            << r.written << " commands delivered\n";
  EXPECT_GT(r.received, 0);
  EXPECT_GT(r.wire_messages, 0u);
  // 4800 bit/s with 8N1 = 480 B/s; allow one period's burst (240 B) at the window's edges.
  EXPECT_LE(static_cast<double>(r.wire_bytes), 480.0 * r.seconds + 240.0);
}

TEST(FastddsFlow, RadioWithoutFlowControllerExceedsTheBudget) {
  // The measurement's control: the same offer on `radio` goes far beyond 480 B/s.
  const FlowResult r = offer(kFastFlowUnlimited, qos::kRadio, std::chrono::seconds(2));
  const double rate = static_cast<double>(r.wire_bytes) / r.seconds;
  std::cout << "[flow] radio: " << r.wire_bytes << " B over " << r.seconds << " s = " << rate
            << " B/s; " << r.received << " of " << r.written << " delivered\n";
  EXPECT_GT(rate, 5 * 480.0);
  EXPECT_GT(r.received, r.written / 2);
}

// ---- /dev/shm hygiene ----

TEST(FastddsShm, ZombiesOfAKilledProcessAreFoundAndRemoved) {
  // A child creates a participant and is killed: its segments stay in /dev/shm, nobody holds
  // their locks, and ShmCleanup (what test_main.cpp runs after every test) removes them.
  const ShmCleanup cleanup;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto p = make_participant(options(kFastShmZombie, "fastdds"));
    Writer<Clock> w(*p, "zombie/clock", qos::kState);
    w.write(make_sample<Clock>(1));
    ::kill(::getpid(), SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  const auto removed = cleanup.clean();
  EXPECT_FALSE(removed.empty()) << "a killed Fast DDS process left nothing in /dev/shm?";
  for (const auto& f : removed) EXPECT_FALSE(std::filesystem::exists(f)) << f;
}

}  // namespace
}  // namespace wmr::bus::test
