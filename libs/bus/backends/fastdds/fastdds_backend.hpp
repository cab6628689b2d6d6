#pragma once
/// @file Internals of the Fast DDS backend shared by its sources and its tests. Includes Fast DDS
/// headers: never include it outside libs/bus/backends/fastdds and libs/bus/test.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "internal.hpp"

namespace wmr::bus::fastdds {

/// Called with the participant QoS loaded from the profile, before the address guard sees it
/// (tests use it to wrap the transport; the guard still checks the result).
using ParticipantQosHook = std::function<void(eprosima::fastdds::dds::DomainParticipantQos&)>;

/// make_participant() for this backend, with a hook.
std::shared_ptr<Participant> make_participant(const internal::ResolvedOptions& options,
                                              const ParticipantQosHook& hook);

/// Loads a Fast DDS XML profiles file once per process (Fast DDS keeps profiles globally).
/// @throws std::invalid_argument if it is missing, malformed or refused by Fast DDS.
void load_profiles_file(const std::string& path, std::string_view what);

/// What a participant QoS breaks of the address guard's `policy` (empty if nothing): builtin
/// transports, transports without an interface whitelist, multicast locators, addresses not
/// allowed, no explicit metatraffic unicast locators or initial peers (Fast DDS would then
/// multicast).
std::vector<std::string> address_violations(const eprosima::fastdds::dds::DomainParticipantQos& qos,
                                            const internal::AddressPolicy& policy = {});

/// The vendor-neutral view of a writer/reader profile pair, for comparison with the Cyclone file.
internal::QosProfile to_profile(const std::string& name,
                                const eprosima::fastdds::dds::DataWriterQos& w);
internal::QosProfile to_profile(const std::string& name,
                                const eprosima::fastdds::dds::DataReaderQos& r);

}  // namespace wmr::bus::fastdds
