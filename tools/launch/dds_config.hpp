#pragma once
/// @file The DDS configuration of one host of a multi-host deployment, generated from the
/// deployment file (never kept by hand, docs/DEPLOYMENT.md): unicast discovery to the hosts'
/// addresses (or a Fast DDS discovery server), no multicast, every participant bound to its
/// host's address only, UDP only (no shared memory: what crosses hosts must be what is measured).

#include <string>
#include <vector>

#include "launch/deployment.hpp"

namespace wmr::launch {

/// Participants per host address that unicast discovery probes (Fast DDS maxInitialPeersRange,
/// Cyclone MaxAutoParticipantIndex): at least the components of the busiest host, and 20.
unsigned participants_per_host(const Deployment& d);

/// The Fast DDS XML profiles file of `host` (its one participant profile is the default).
std::string fastdds_profile_xml(const Deployment& d, const HostSpec& host);

/// The Cyclone DDS XML configuration of `host`. @throws DeploymentError for a deployment with a
/// discovery server (Cyclone cannot be its client).
std::string cyclonedds_config_xml(const Deployment& d, const HostSpec& host);

/// The discovery server's own Fast DDS profile (fast-discovery-server -x FILE): a SERVER bound
/// to its host's address and port only (given -l alone, it binds 0.0.0.0).
std::string discovery_server_xml(const Deployment& d);

/// The profile name in discovery_server_xml().
inline constexpr const char* kDiscoveryServerProfile = "wmr_discovery_server";

/// The GUID prefix of the discovery server (fast-discovery-server -i 0), which clients name.
inline constexpr const char* kDiscoveryServerPrefix = "44.53.00.5f.45.50.52.4f.53.49.4d.41";

/// An nftables ruleset for `host` (`nft -f`): DDS's UDP ports of `domain` (7400 + 250·domain and
/// the 249 after it) and the discovery server's port accept only loopback and the hosts'
/// addresses; anything else sent to them is dropped and counted. What closes Cyclone DDS 0.10's
/// 0.0.0.0 receive sockets to the networks a deployment does not name (docs/BUS.md).
std::string firewall_nft(const Deployment& d, const HostSpec& host, unsigned domain);

/// The addresses of every host: what the address guard allows (WMR_DDS_ALLOW).
std::vector<std::string> host_addresses(const Deployment& d);

/// "name@host" of every component with a DDS participant: what the supervisor waits for.
std::vector<std::string> expected_participants(const Deployment& d);

}  // namespace wmr::launch
