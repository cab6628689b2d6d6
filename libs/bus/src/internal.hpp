#pragma once
/// @file Internals shared by the backends (not installed, not for components): resolved options,
/// profile files, the address guard's rules, status counters.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/bus/participant.hpp"

namespace wmr::bus::internal {

/// ParticipantOptions with every default filled in.
struct ResolvedOptions {
  std::string backend;
  std::uint32_t domain_id = 0;
  std::string name;
  std::string dds_profile_file;     ///< path, exists
  bool default_dds_profile = true;  ///< dds_profile_file is the loopback default
  std::string participant_profile;
  std::string qos_file;                        ///< path, exists
  std::vector<std::string> allowed_addresses;  ///< beyond loopback (ParticipantOptions)
  std::optional<SecurityFiles> security;       ///< set: DDS Security with these files
};

/// Under DDS Security, refuses an endpoint the identity's permissions do not allow, naming them
/// (bus::check_permitted). $WMR_SECURITY_VENDOR_ONLY=1 skips this check, so that tests can show
/// that the vendor refuses it too.
void check_permitted(const ResolvedOptions& o, const std::string& topic, bool publish);

/// Fills the defaults of `options` for `backend` (already resolved).
/// @throws std::invalid_argument for a bad domain id or a missing file.
ResolvedOptions resolve_options(const ParticipantOptions& options, const std::string& backend);

/// The whole file. @throws std::invalid_argument("<what> '<path>': cannot read: <reason>").
std::string read_file(const std::string& path, std::string_view what);

/// Parses `text` as XML. @throws std::invalid_argument("<what> '<path>': malformed XML at line N:
/// <reason>").
void check_xml_well_formed(const std::string& text, const std::string& path, std::string_view what);

/// The profile_name attributes of the <data_writer> (or <data_reader>) elements of a Fast DDS XML
/// profiles text.
std::vector<std::string> fastdds_endpoint_profile_names(const std::string& text,
                                                        std::string_view element);

/// True for an IPv4 address in 127.0.0.0/8, "::1", "localhost" or the interface name "lo".
bool is_loopback(std::string_view address_or_interface) noexcept;

/// An IPv4 address of a network interface of this machine (in this network namespace).
struct LocalAddress {
  std::string interface;
  std::string address;
};
/// The IPv4 addresses of this machine's interfaces (getifaddrs).
std::vector<LocalAddress> local_addresses();

/// The address guard's rules (docs/BUS.md, "The address guard"). Loopback is always allowed,
/// the addresses of `allowed` besides (a multi-host deployment's hosts). A wildcard (0.0.0.0,
/// ::) or a multicast address is never allowed. An address a participant binds to (an
/// interface, a unicast locator) must also be one of this machine's (`local`). Each check returns
/// "" when the address may be used, else why not.
class AddressPolicy {
 public:
  /// Loopback only.
  AddressPolicy() = default;
  AddressPolicy(std::vector<std::string> allowed, std::vector<LocalAddress> local);
  /// For this machine: local_addresses().
  static AddressPolicy for_this_machine(const std::vector<std::string>& allowed);

  /// An address sent to (a peer, a discovery server).
  [[nodiscard]] std::string check_peer(std::string_view address) const;
  /// An address bound to (an interface whitelist entry, a unicast locator, Cyclone's interface).
  [[nodiscard]] std::string check_bind(std::string_view address) const;
  /// An interface given by name (Cyclone's NetworkInterface name="...").
  [[nodiscard]] std::string check_interface(std::string_view name) const;
  /// "loopback only" or "loopback, 10.77.0.1, 10.77.0.2".
  [[nodiscard]] std::string allowed_text() const;

 private:
  std::vector<std::string> allowed_;
  std::vector<LocalAddress> local_;
};

/// What a Cyclone DDS XML configuration breaks of `policy` (empty if nothing): no
/// NetworkInterface (Cyclone would pick one), an interface or peer not allowed, multicast
/// allowed. @throws std::invalid_argument if the XML is malformed.
std::vector<std::string> cyclonedds_address_violations(const std::string& xml_text,
                                                       const std::string& path,
                                                       const AddressPolicy& policy = {});

/// Throws the guard's error for `violations` (naming the file, the profile and what is allowed);
/// no-op if empty.
void enforce_addresses(const std::vector<std::string>& violations, const ResolvedOptions& options);

/// "a, b, c".
std::string join(const std::vector<std::string>& items, std::string_view sep = ", ");

/// @throws std::invalid_argument("unknown QoS profile '<name>' in '<file>': known: a, b").
[[noreturn]] void throw_unknown_profile(const std::string& name, const std::string& file,
                                        const std::vector<std::string>& known);

/// A vendor-neutral QoS profile: what the Cyclone YAML says and what the Fast DDS XML is compared
/// against. Durations: nullopt = infinite.
struct QosProfile {
  enum class Reliability : std::uint8_t { kBestEffort, kReliable };
  enum class History : std::uint8_t { kKeepLast, kKeepAll };
  enum class Durability : std::uint8_t { kVolatile, kTransientLocal };
  enum class Liveliness : std::uint8_t { kAutomatic, kManualByParticipant, kManualByTopic };
  struct Flow {
    std::uint32_t bytes_per_period = 0;
    std::uint32_t period_ms = 0;
    friend bool operator==(const Flow&, const Flow&) = default;
  };

  std::string name;
  Reliability reliability = Reliability::kBestEffort;
  History history = History::kKeepLast;
  std::int32_t depth = 1;
  Durability durability = Durability::kVolatile;
  std::optional<std::chrono::nanoseconds> deadline;
  std::optional<std::chrono::nanoseconds> lifespan;
  Liveliness liveliness = Liveliness::kAutomatic;
  std::optional<std::chrono::nanoseconds> lease;
  std::optional<Flow> flow;  ///< writer flow controller (Fast DDS only)

  friend bool operator==(const QosProfile&, const QosProfile&) = default;
};

/// What a backend's participant says a profile of its QoS file means (the intra-process layer
/// follows it for local delivery).
class ProfileSource {
 public:
  virtual ~ProfileSource() = default;
  /// @throws std::invalid_argument for an unknown profile (listing the known ones).
  [[nodiscard]] virtual QosProfile endpoint_profile(const std::string& name, bool writer) const = 0;
};

/// The intra-process layer over `dds` (which must be a ProfileSource): ParticipantOptions::
/// intra_process (intra_process.cpp).
std::shared_ptr<Participant> make_intra_process_participant(std::shared_ptr<Participant> dds);

/// One line per policy, for messages and tests.
std::string describe(const QosProfile& p);

/// Loads the profiles of a QoS YAML file (format: deploy/qos/cyclonedds_qos.yaml).
/// @throws std::invalid_argument naming the file, line and key for anything malformed or unknown.
std::vector<QosProfile> load_qos_yaml(const std::string& path);

/// An Event from the vendors' mixed signed/unsigned counters.
inline Event event(EventKind kind, long long current, long long change, long long total) {
  Event e;
  e.kind = kind;
  e.current = static_cast<std::int32_t>(current);
  e.change = static_cast<std::int32_t>(change);
  e.total = static_cast<std::uint32_t>(total);
  return e;
}

/// Counters and handlers shared by both backends' endpoints. Callbacks come from middleware
/// threads; the handler is called under a mutex so that it can be replaced safely.
class EndpointState {
 public:
  void set_handler(EventHandler h) {
    const std::lock_guard lock(mutex_);
    handler_ = std::move(h);
  }
  void emit(const Event& e) {
    const std::lock_guard lock(mutex_);
    if (handler_) handler_(e);
  }
  [[nodiscard]] EndpointStatus snapshot() const {
    EndpointStatus s;
    s.matched = matched.load();
    s.deadline_missed = deadline_missed.load();
    s.alive_writers = alive_writers.load();
    s.liveliness_lost = liveliness_lost.load();
    s.incompatible_qos = incompatible_qos.load();
    s.samples_lost = samples_lost.load();
    s.invalid_samples = invalid_samples.load();
    s.type_mismatches = type_mismatches.load();
    return s;
  }

  std::atomic<std::int32_t> matched{0};
  std::atomic<std::uint32_t> deadline_missed{0};
  std::atomic<std::int32_t> alive_writers{0};
  std::atomic<std::uint32_t> liveliness_lost{0};
  std::atomic<std::uint32_t> incompatible_qos{0};
  std::atomic<std::uint32_t> samples_lost{0};
  std::atomic<std::uint32_t> invalid_samples{0};
  std::atomic<std::uint32_t> type_mismatches{0};

 private:
  std::mutex mutex_;
  EventHandler handler_;
};

/// Tells a local endpoint that a remote one uses its topic name with another type (DDS then
/// silently never matches them): counts it and emits kTypeMismatch.
inline void report_type_mismatch(EndpointState& s, const std::string& topic,
                                 const std::string& local_type, const std::string& remote_type,
                                 std::string_view remote_kind) {
  const auto n = ++s.type_mismatches;
  Event e = event(EventKind::kTypeMismatch, 0, 1, n);
  e.detail = "topic '" + topic + "': a remote " + std::string(remote_kind) + " of type " +
             remote_type + ", this endpoint has " + local_type + ": they never match";
  s.emit(e);
}

/// The local endpoints of one topic. Callers serialise.
class TopicEndpoints {
 public:
  void add(EndpointState* s) { states_.push_back(s); }
  void remove(EndpointState* s) { std::erase(states_, s); }
  /// Reports a remote endpoint of `remote_type` to every local endpoint if it is not `local_type`.
  void check(const std::string& topic, const std::string& local_type,
             const std::string& remote_type, std::string_view remote_kind) {
    if (remote_type == local_type) return;
    for (EndpointState* s : states_) {
      report_type_mismatch(*s, topic, local_type, remote_type, remote_kind);
    }
  }

 private:
  std::vector<EndpointState*> states_;
};

/// Remote endpoints discovered so far (id → topic, type, kind), so that a local endpoint created
/// after the discovery is still told of a type clash. Callers serialise.
class RemoteEndpoints {
 public:
  struct Info {
    std::string topic;
    std::string type;
    std::string kind;         ///< "writer" or "reader"
    std::string participant;  ///< the backend's id of its participant (its GUID as text)
    std::string reliability;  ///< as DiscoveredEndpoint::reliability
    std::string durability;   ///< as DiscoveredEndpoint::durability
  };
  void add(const std::string& id, Info info) { remotes_[id] = std::move(info); }
  void remove(const std::string& id) { remotes_.erase(id); }
  /// Forgets the endpoints of a participant that is gone.
  void remove_participant(const std::string& participant) {
    std::erase_if(remotes_, [&](const auto& r) { return r.second.participant == participant; });
  }
  /// Every remote endpoint, with its participant's name from `names` (participant id → name;
  /// an endpoint whose participant is not there is left out: not yet discovered, or gone),
  /// sorted (discovered_endpoints()).
  [[nodiscard]] std::vector<DiscoveredEndpoint> list(
      const std::map<std::string, std::string>& names) const {
    std::vector<DiscoveredEndpoint> out;
    for (const auto& [id, r] : remotes_) {
      const auto name = names.find(r.participant);
      if (name == names.end()) continue;
      out.push_back({r.topic, r.type,
                     r.kind == "writer" ? DiscoveredEndpoint::Kind::kWriter
                                        : DiscoveredEndpoint::Kind::kReader,
                     name->second, r.reliability, r.durability});
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  /// Reports every known remote endpoint of `topic` with another type than `local_type` to `s`.
  void check_new(EndpointState& s, const std::string& topic, const std::string& local_type) const {
    for (const auto& [id, r] : remotes_) {
      if (r.topic == topic && r.type != local_type) {
        report_type_mismatch(s, topic, local_type, r.type, r.kind);
      }
    }
  }

 private:
  std::map<std::string, Info> remotes_;
};

/// Holds the data handler of a reader; invoke() runs it (on a middleware thread).
class DataHandlerSlot {
 public:
  void set(std::function<void()> h) {
    const std::lock_guard lock(mutex_);
    handler_ = std::move(h);
  }
  bool invoke() {
    const std::lock_guard lock(mutex_);
    if (!handler_) return false;
    handler_();
    return true;
  }
  bool empty() {
    const std::lock_guard lock(mutex_);
    return !handler_;
  }

 private:
  std::recursive_mutex mutex_;
  std::function<void()> handler_;
};

}  // namespace wmr::bus::internal
