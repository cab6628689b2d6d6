#pragma once
/// @file The bus: a DDS participant behind a vendor-neutral interface, and the factory that picks
/// the backend (Fast DDS or Cyclone DDS) at run time. No vendor header is included here.
///
/// Threading: a Participant may be used from several threads; endpoint creation is serialised
/// inside. Event and data callbacks run on a middleware thread (see Reader::on_data).

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/bus/messages.hpp"

namespace wmr::bus {

/// Largest domain id whose ports (7400 + 250·id + offsets) fit in 16 bits.
inline constexpr std::uint32_t kMaxDomainId = 232;

/// How a participant is made. Defaults give a loopback-only participant on domain 0 with the
/// profile files of deploy/.
///
/// The address guard (docs/BUS.md): before any socket exists, every address the vendor profile
/// would bind to or send to is checked. Loopback is always allowed, `allowed_addresses` besides;
/// a wildcard, a multicast locator or multicast discovery is never allowed, and an address to
/// bind to must be one of this machine's.
struct ParticipantOptions {
  /// "fastdds" or "cyclonedds". Empty: $WMR_BACKEND, else "fastdds".
  std::string backend;
  /// DDS domain id, 0..kMaxDomainId.
  std::uint32_t domain_id = 0;
  /// Participant name shown in discovery (remote_participants() of the others).
  std::string name = "wmr";
  /// Vendor participant/transport profile file (Fast DDS XML profiles; Cyclone XML config).
  /// Empty: the loopback-only default, deploy/dds/<vendor>_loopback.xml.
  std::string dds_profile_file;
  /// Fast DDS: the participant profile in dds_profile_file. Empty: "lo_shm_udp" for the
  /// default file (SHM + UDP on 127.0.0.1; "lo_udp" is UDP only), else the file's default profile.
  /// Cyclone: must be empty (its XML has no profiles).
  std::string participant_profile;
  /// Endpoint QoS profiles file. Empty: deploy/qos/fastdds_profiles.xml resp. cyclonedds_qos.yaml.
  std::string qos_file;
  /// IPv4 addresses the profile may use besides loopback: a multi-host deployment's hosts
  /// (the launcher passes them in WMR_DDS_ALLOW). Empty: loopback only.
  std::vector<std::string> allowed_addresses;
  /// Endpoints of this participant deliver to each other within the process: a sample is copied
  /// from writer to reader as the plain struct, without serialization, the network or a
  /// middleware thread; DDS carries only what other participants read or write (docs/BUS.md,
  /// "Within a process"). The components composed into one process (wmr-compose) share one such
  /// participant.
  bool intra_process = false;
  /// DDS Security (docs/SECURITY.md): the folder `wmr security init` made. Empty: no security
  /// (the participant then neither sees nor is seen by secure ones).
  std::string secure_dir;
  /// The identity in `secure_dir` this participant authenticates as: its certificate, key and
  /// permissions are `secure_dir`/identities/<identity>/. Required when secure_dir is set.
  std::string identity;
};

/// The files of one DDS Security identity (absolute paths, each checked to exist).
struct SecurityFiles {
  std::string identity_ca;     ///< the CA that signs identities (ca.cert.pem)
  std::string certificate;     ///< identities/<id>/cert.pem
  std::string private_key;     ///< identities/<id>/key.pem
  std::string permissions_ca;  ///< the CA that signs governance and permissions (ca.cert.pem)
  std::string governance;      ///< governance.p7s (signed)
  std::string permissions;     ///< identities/<id>/permissions.p7s (signed)
  std::string identity;        ///< the identity's name
  /// The topic expressions (fnmatch) its permissions allow it to publish and to subscribe to,
  /// read from the verified permissions document.
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

/// The files of `identity` in `dir`.
/// @throws std::invalid_argument naming the first missing file (or a bad identity name) and how
///         to make it (tools/wmr security init DIR).
///         Then verify_security_files().
SecurityFiles security_files(const std::string& dir, const std::string& identity);

/// Checks what the vendors would refuse with a poor message or none: the certificate chains to
/// the identity CA and is within its validity, the key is the certificate's, governance and
/// permissions verify against the permissions CA (not changed after signing), and the
/// permissions hold a grant, valid now, for the certificate's subject.
/// Fills f.publish and f.subscribe from the verified permissions.
/// @throws std::invalid_argument naming the file and what is wrong with it.
void verify_security_files(SecurityFiles& f);

/// Under DDS Security, whether `f`'s permissions allow it to publish (or subscribe to) `topic`.
/// @throws std::invalid_argument naming the identity, the topic and the permissions file when
///         they do not (before the vendor refuses it with a poorer message or none).
void check_permitted(const SecurityFiles& f, const std::string& topic, bool publish);

/// The backends compiled into this build, e.g. {"fastdds", "cyclonedds"}.
std::vector<std::string> available_backends();

/// The backend to use: `requested` if non-empty, else $WMR_BACKEND if set, else "fastdds".
/// @throws std::invalid_argument for a name that is not available; the message lists those that
/// are.
std::string resolve_backend(std::string_view requested);

/// The deploy/ folder the default profile files are read from: $WMR_DEPLOY_DIR, else the
/// source tree's deploy/ (compiled in).
std::string deploy_dir();

/// Result of Writer::write.
enum class WriteResult : std::uint8_t {
  kOk = 0,
  kInvalid,  ///< a bounded sequence is longer than its IDL bound; nothing was sent
  kTimeout,  ///< a reliable writer's history stayed full for max_blocking_time
  kError,    ///< the middleware refused the sample
};
std::string_view to_string(WriteResult r) noexcept;

/// Status changes of an endpoint, delivered to its event handler.
enum class EventKind : std::uint8_t {
  kMatched,            ///< a remote endpoint matched or unmatched: current = matched count
  kDeadlineMissed,     ///< writer: offered deadline missed; reader: requested deadline missed
  kLivelinessChanged,  ///< reader: a writer became alive/not alive: current = alive writers
  kLivelinessLost,     ///< writer: it failed to assert its liveliness
  kIncompatibleQos,    ///< a remote endpoint was not matched because of its QoS
  kSampleLost,         ///< reader: a sample was lost (best effort gap)
  kTypeMismatch,       ///< a remote endpoint uses this topic name with another type: never matched
};
std::string_view to_string(EventKind k) noexcept;

struct Event {
  EventKind kind = EventKind::kMatched;
  std::int32_t current = 0;  ///< current count (matched or alive endpoints) where it applies
  std::int32_t change = 0;   ///< change of `current` (or of `total`) with this event
  std::uint32_t total = 0;   ///< cumulative count of this status
  std::string detail;        ///< kTypeMismatch: what was found ("remote writer of type X")
};

using EventHandler = std::function<void(const Event&)>;

/// Counters of an endpoint since it was created.
struct EndpointStatus {
  std::int32_t matched = 0;            ///< currently matched remote endpoints
  std::uint32_t deadline_missed = 0;   ///< total deadlines missed
  std::int32_t alive_writers = 0;      ///< reader: writers currently alive
  std::uint32_t liveliness_lost = 0;   ///< writer: total liveliness lost
  std::uint32_t incompatible_qos = 0;  ///< total remote endpoints refused for their QoS
  std::uint32_t samples_lost = 0;      ///< reader: total samples lost
  std::uint32_t invalid_samples = 0;   ///< reader: samples dropped as invalid (enum out of range)
  std::uint32_t type_mismatches = 0;   ///< remote endpoints seen on this topic with another type
};

/// Per-sample metadata.
struct SampleInfo {
  std::int64_t source_timestamp_ns = 0;  ///< writer's clock (CLOCK_REALTIME), ns
};

/// A writer or reader of another participant, as discovery announced it (discovered_endpoints()).
struct DiscoveredEndpoint {
  enum class Kind : std::uint8_t { kWriter, kReader };
  std::string topic;  ///< full DDS topic name, e.g. "mario/pose" (any topic, not only wmr's)
  std::string type;   ///< DDS type name, e.g. "wmr::msg::Pose"
  Kind kind = Kind::kWriter;
  std::string participant;  ///< its participant's name (ParticipantOptions::name of the other)
  std::string reliability;  ///< "reliable" or "best_effort", as in deploy/qos/
  std::string durability;   ///< "volatile", "transient_local", "transient" or "persistent"

  friend auto operator<=>(const DiscoveredEndpoint&, const DiscoveredEndpoint&) = default;
};
std::string_view to_string(DiscoveredEndpoint::Kind k) noexcept;

namespace detail {

/// What Writer<T>/Reader<T> ask a backend for.
struct EndpointSpec {
  MessageKind kind;
  std::string topic;        ///< full DDS topic name
  std::string qos_profile;  ///< profile name in the QoS file
  /// Neither match nor deliver to endpoints of this same participant (the intra-process layer
  /// delivers those itself): matched counts and samples are the other participants' only.
  bool ignore_local = false;
};

/// A backend's writer for one topic; `write` receives the plain struct of spec.kind.
class WriterBackend {
 public:
  virtual ~WriterBackend() = default;
  virtual WriteResult write(const void* message) noexcept = 0;
  /// True once every matched reliable reader acknowledged every sample written (false: time-out).
  virtual bool wait_for_acks(std::chrono::nanoseconds timeout) noexcept = 0;
  [[nodiscard]] virtual EndpointStatus status() const = 0;
  virtual void set_event_handler(EventHandler handler) = 0;
};

/// A backend's reader for one topic; `take` fills the plain struct of spec.kind.
class ReaderBackend {
 public:
  virtual ~ReaderBackend() = default;
  /// Takes the oldest valid sample; false if there is none.
  virtual bool take(void* message, SampleInfo& info) noexcept = 0;
  /// Blocks until a sample may be available or `timeout` passed; true for the former.
  virtual bool wait(std::chrono::nanoseconds timeout) noexcept = 0;
  /// Called from a middleware thread whenever data arrives; empty: none.
  virtual void set_data_handler(std::function<void()> handler) = 0;
  virtual void set_event_handler(EventHandler handler) = 0;
  [[nodiscard]] virtual EndpointStatus status() const = 0;
};

}  // namespace detail

/// A DDS domain participant. Create with make_participant(); endpoints (Writer, Reader) keep it
/// alive, so it may be released before them.
class Participant : public std::enable_shared_from_this<Participant> {
 public:
  virtual ~Participant() = default;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] virtual std::string_view backend() const noexcept = 0;
  [[nodiscard]] virtual std::uint32_t domain_id() const noexcept = 0;
  /// Names of the QoS profiles of the loaded QoS file.
  [[nodiscard]] virtual std::vector<std::string> qos_profiles() const = 0;
  /// Names (ParticipantOptions::name) of the other participants of the domain discovered so far
  /// and not gone, of either vendor, sorted; a name shared by several appears once per
  /// participant.
  [[nodiscard]] virtual std::vector<std::string> remote_participants() const = 0;
  /// The writers and readers of the other participants of the domain (of either vendor)
  /// discovered so far and not gone, on every topic, sorted by topic, type, kind, participant.
  /// This participant's own endpoints are not listed. An endpoint is listed once its
  /// participant is known (remote_participants()). Thread-safe; takes a lock that discovery
  /// holds briefly, copies, does not wait for the network.
  [[nodiscard]] virtual std::vector<DiscoveredEndpoint> discovered_endpoints() const = 0;
  /// Addresses of this machine, beyond loopback and the allowed ones, on which this participant
  /// receives all the same, as "address (interface)": Cyclone DDS 0.10 binds its receive sockets
  /// to 0.0.0.0 whatever its configuration (docs/BUS.md). Empty for Fast DDS, which binds only
  /// the whitelisted address.
  [[nodiscard]] virtual std::vector<std::string> exposed_addresses() const { return {}; }

  /// For Writer<T>/Reader<T>.
  /// @throws std::invalid_argument for an unknown QoS profile (the message lists the known ones)
  ///         or a topic that exists with another type; std::runtime_error if the middleware fails.
  virtual std::unique_ptr<detail::WriterBackend> create_writer(
      const detail::EndpointSpec& spec) = 0;
  virtual std::unique_ptr<detail::ReaderBackend> create_reader(
      const detail::EndpointSpec& spec) = 0;

 protected:
  Participant() = default;
};

/// Makes a participant with the backend options.backend (resolved by resolve_backend()).
/// @throws std::invalid_argument for an unknown backend, a domain id > kMaxDomainId, a missing or
///         malformed profile file, or a profile that breaks the address guard (the message says
///         which setting, which address and what is allowed);
///         std::runtime_error if the middleware fails.
std::shared_ptr<Participant> make_participant(const ParticipantOptions& options);

}  // namespace wmr::bus
