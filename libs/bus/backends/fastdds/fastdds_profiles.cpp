// Fast DDS profile files, the address guard on the participant QoS, and the vendor-neutral view
// of endpoint profiles.
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/SocketTransportDescriptor.h>
#include <fastdds/rtps/transport/TCPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <mutex>
#include <set>
#include <stdexcept>

#include "fastdds_backend.hpp"

namespace wmr::bus::fastdds {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

void load_profiles_file(const std::string& path, std::string_view what) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  const std::lock_guard lock(mutex);
  if (loaded.count(path) != 0) return;
  const std::string text = internal::read_file(path, what);
  internal::check_xml_well_formed(text, path, what);
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::invalid_argument(std::string(what) + " '" + path +
                                "': refused by Fast DDS (see its log above for the element)");
  }
  loaded.insert(path);
}

namespace {

std::string address_of(const Locator_t& l) {
  switch (l.kind) {
    case LOCATOR_KIND_UDPv4:
    case LOCATOR_KIND_TCPv4:
      return IPLocator::toIPv4string(l);
    case LOCATOR_KIND_UDPv6:
    case LOCATOR_KIND_TCPv6:
      return IPLocator::toIPv6string(l);
    default:
      return "";
  }
}

bool is_shm(const Locator_t& l) {
  return l.kind == LOCATOR_KIND_SHM;
}

enum class Use : std::uint8_t { kBind, kPeer };

template <class List>
void check_locators(const List& list, const std::string& what, Use use,
                    const internal::AddressPolicy& policy, std::vector<std::string>& v) {
  for (const Locator_t& l : list) {
    if (is_shm(l)) continue;
    const std::string a = address_of(l);
    if (a.empty()) {
      v.push_back(what + " has a locator of unknown kind");
      continue;
    }
    const std::string why = use == Use::kBind ? policy.check_bind(a) : policy.check_peer(a);
    if (!why.empty()) v.push_back(what + ": " + why);
  }
}

template <class List>
void check_no_multicast(const List& list, const std::string& what, std::vector<std::string>& v) {
  if (!list.empty()) v.push_back(what + " is not empty (multicast)");
}

void check_transport(const std::shared_ptr<rtps::TransportDescriptorInterface>& t,
                     const internal::AddressPolicy& policy, std::vector<std::string>& v) {
  if (!t) return;
  if (const auto* chain = dynamic_cast<const rtps::ChainingTransportDescriptor*>(t.get())) {
    check_transport(chain->low_level_descriptor, policy, v);
    return;
  }
  if (dynamic_cast<const rtps::SharedMemTransportDescriptor*>(t.get()) != nullptr) return;
  if (const auto* socket = dynamic_cast<const rtps::SocketTransportDescriptor*>(t.get())) {
    const std::string kind =
        dynamic_cast<const rtps::UDPv4TransportDescriptor*>(t.get()) != nullptr   ? "UDPv4"
        : dynamic_cast<const rtps::UDPv6TransportDescriptor*>(t.get()) != nullptr ? "UDPv6"
                                                                                  : "TCP";
    if (socket->interfaceWhiteList.empty()) {
      v.push_back(kind + " transport without interfaceWhiteList (it would use every interface)");
    }
    for (const auto& a : socket->interfaceWhiteList) {
      if (const auto why = policy.check_bind(a); !why.empty()) {
        v.push_back(kind + " transport interfaceWhiteList: " + why);
      }
    }
    return;
  }
  v.emplace_back(
      "a user transport of unknown kind (the guard cannot tell which addresses it uses)");
}

}  // namespace

std::vector<std::string> address_violations(const dds::DomainParticipantQos& qos,
                                            const internal::AddressPolicy& policy) {
  std::vector<std::string> v;
  if (qos.transport().use_builtin_transports) {
    v.emplace_back(
        "useBuiltinTransports is true (the builtin UDPv4 transport uses every "
        "interface and multicast)");
  }
  for (const auto& t : qos.transport().user_transports) check_transport(t, policy, v);
  const auto& b = qos.wire_protocol().builtin;
  if (b.metatrafficUnicastLocatorList.empty()) {
    v.emplace_back(
        "no builtin/metatrafficUnicastLocatorList (Fast DDS would then announce "
        "multicast discovery locators on every interface)");
  }
  check_locators(b.metatrafficUnicastLocatorList, "builtin/metatrafficUnicastLocatorList",
                 Use::kBind, policy, v);
  check_no_multicast(b.metatrafficMulticastLocatorList, "builtin/metatrafficMulticastLocatorList",
                     v);
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  const auto protocol = b.discovery_config.discoveryProtocol;
  const bool client =
      protocol == DiscoveryProtocol_t::CLIENT || protocol == DiscoveryProtocol_t::SUPER_CLIENT;
  if (client) {
    if (b.discovery_config.m_DiscoveryServers.empty()) {
      v.emplace_back("a discovery CLIENT without builtin/discovery_config/discoveryServersList");
    }
  } else if (b.initialPeersList.empty()) {
    v.emplace_back("no builtin/initialPeersList (discovery would use multicast)");
  }
  check_locators(b.initialPeersList, "builtin/initialPeersList", Use::kPeer, policy, v);
  for (const auto& server : b.discovery_config.m_DiscoveryServers) {
    check_locators(server.metatrafficUnicastLocatorList, "a discovery server", Use::kPeer, policy,
                   v);
    check_no_multicast(server.metatrafficMulticastLocatorList,
                       "a discovery server's multicast list", v);
  }
  check_locators(qos.wire_protocol().default_unicast_locator_list, "defaultUnicastLocatorList",
                 Use::kBind, policy, v);
  check_no_multicast(qos.wire_protocol().default_multicast_locator_list,
                     "defaultMulticastLocatorList", v);
  return v;
}

namespace {

std::optional<std::chrono::nanoseconds> duration(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return std::nullopt;
  return std::chrono::nanoseconds(static_cast<std::int64_t>(d.seconds) * 1'000'000'000 +
                                  static_cast<std::int64_t>(d.nanosec));
}

template <class Qos>
internal::QosProfile common_profile(const std::string& name, const Qos& q) {
  using P = internal::QosProfile;
  P p;
  p.name = name;
  p.reliability = q.reliability().kind == dds::RELIABLE_RELIABILITY_QOS
                      ? P::Reliability::kReliable
                      : P::Reliability::kBestEffort;
  p.history =
      q.history().kind == dds::KEEP_ALL_HISTORY_QOS ? P::History::kKeepAll : P::History::kKeepLast;
  p.depth = q.history().depth;
  p.durability = q.durability().kind == dds::TRANSIENT_LOCAL_DURABILITY_QOS
                     ? P::Durability::kTransientLocal
                     : P::Durability::kVolatile;
  p.deadline = duration(q.deadline().period);
  p.lifespan = duration(q.lifespan().duration);
  switch (q.liveliness().kind) {
    case dds::AUTOMATIC_LIVELINESS_QOS:
      p.liveliness = P::Liveliness::kAutomatic;
      break;
    case dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
      p.liveliness = P::Liveliness::kManualByParticipant;
      break;
    case dds::MANUAL_BY_TOPIC_LIVELINESS_QOS:
      p.liveliness = P::Liveliness::kManualByTopic;
      break;
  }
  p.lease = duration(q.liveliness().lease_duration);
  return p;
}

}  // namespace

internal::QosProfile to_profile(const std::string& name, const dds::DataWriterQos& w) {
  internal::QosProfile p = common_profile(name, w);
  const auto& tc = w.throughput_controller();
  if (tc.bytesPerPeriod != 0 && tc.bytesPerPeriod != UINT32_MAX && tc.periodMillisecs != 0) {
    p.flow = internal::QosProfile::Flow{tc.bytesPerPeriod, tc.periodMillisecs};
  }
  return p;
}

internal::QosProfile to_profile(const std::string& name, const dds::DataReaderQos& r) {
  return common_profile(name, r);
}

}  // namespace wmr::bus::fastdds
