// The Cyclone DDS backend (C API): participant, typed writers and readers over the C types.
#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>

#include "cyclonedds_backend.hpp"
#include "cyclonedds_convert.hpp"

namespace wmr::bus {
namespace cyclonedds {

namespace {

std::string rc_text(dds_return_t rc) {
  return dds_strretcode(rc);
}

/// Cyclone keeps one configuration per domain and process: the first participant creates the
/// domain with its XML; later ones must ask for the same XML.
class DomainRegistry {
 public:
  static DomainRegistry& instance() {
    static DomainRegistry r;
    return r;
  }
  void acquire(std::uint32_t id, const std::string& xml, const std::string& path) {
    const std::lock_guard lock(mutex_);
    if (auto it = domains_.find(id); it != domains_.end()) {
      if (it->second.xml != xml) {
        throw std::invalid_argument("Cyclone DDS domain " + std::to_string(id) +
                                    " already runs in this process with '" + it->second.path +
                                    "': cannot add a participant configured by '" + path + "'");
      }
      ++it->second.refs;
      return;
    }
    const dds_entity_t d = dds_create_domain(id, xml.c_str());
    if (d < 0) {
      throw std::invalid_argument("Cyclone DDS refused the configuration '" + path +
                                  "' for domain " + std::to_string(id) + ": " + rc_text(d) +
                                  " (see its log above)");
    }
    domains_.emplace(id, Entry{d, 1, xml, path});
  }
  void release(std::uint32_t id) noexcept {
    const std::lock_guard lock(mutex_);
    auto it = domains_.find(id);
    if (it == domains_.end()) return;
    if (--it->second.refs == 0) {
      dds_delete(it->second.domain);
      domains_.erase(it);
    }
  }

 private:
  struct Entry {
    dds_entity_t domain;
    int refs;
    std::string xml;
    std::string path;
  };
  std::mutex mutex_;
  std::map<std::uint32_t, Entry> domains_;
};

std::optional<dds_duration_t> ns(const std::optional<std::chrono::nanoseconds>& d) {
  if (!d) return std::nullopt;
  return static_cast<dds_duration_t>(d->count());
}

/// Where Debian keeps Cyclone's security plugins: a private folder beside libddsc (found from
/// libddsc's own location); elsewhere the plugins' plain names, for the loader's search path.
std::string plugin_path(const char* name) {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) != 0 &&
      info.dli_fname != nullptr) {
    const auto dir = std::filesystem::path(info.dli_fname).parent_path();
    for (const auto& candidate : {dir / "libddsc0debian", dir}) {
      const auto file = candidate / ("lib" + std::string(name) + ".so");
      std::error_code ec;
      if (std::filesystem::exists(file, ec)) return file.string();
    }
  }
  return name;
}

/// The builtin plugins of the DDS Security specification, as Cyclone names their properties.
void add_security_properties(const SecurityFiles& f, dds_qos_t* qos) {
  const auto set = [qos](const std::string& name, const std::string& value) {
    dds_qset_prop(qos, name.c_str(), value.c_str());
  };
  struct Plugin {
    const char* prefix;  ///< of its properties
    const char* library;
    const char* entry;  ///< init_<entry>, finalize_<entry>
  };
  for (const auto& p : {Plugin{"dds.sec.auth", "dds_security_auth", "authentication"},
                        Plugin{"dds.sec.access", "dds_security_ac", "access_control"},
                        Plugin{"dds.sec.crypto", "dds_security_crypto", "crypto"}}) {
    const std::string prefix(p.prefix);
    set(prefix + ".library.path", plugin_path(p.library));
    set(prefix + ".library.init", std::string("init_") + p.entry);
    set(prefix + ".library.finalize", std::string("finalize_") + p.entry);
  }
  set("dds.sec.auth.identity_ca", "file:" + f.identity_ca);
  set("dds.sec.auth.identity_certificate", "file:" + f.certificate);
  set("dds.sec.auth.private_key", "file:" + f.private_key);
  set("dds.sec.access.permissions_ca", "file:" + f.permissions_ca);
  set("dds.sec.access.governance", "file:" + f.governance);
  set("dds.sec.access.permissions", "file:" + f.permissions);
}

}  // namespace

dds_qos_t* make_qos(const internal::QosProfile& p) {
  using P = internal::QosProfile;
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q,
                       p.reliability == P::Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                  : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(
      q, p.history == P::History::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST, p.depth);
  dds_qset_durability(q, p.durability == P::Durability::kTransientLocal
                             ? DDS_DURABILITY_TRANSIENT_LOCAL
                             : DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(q, ns(p.deadline).value_or(DDS_INFINITY));
  dds_qset_lifespan(q, ns(p.lifespan).value_or(DDS_INFINITY));
  dds_liveliness_kind_t kind = DDS_LIVELINESS_AUTOMATIC;
  if (p.liveliness == P::Liveliness::kManualByParticipant) {
    kind = DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
  } else if (p.liveliness == P::Liveliness::kManualByTopic) {
    kind = DDS_LIVELINESS_MANUAL_BY_TOPIC;
  }
  dds_qset_liveliness(q, kind, ns(p.lease).value_or(DDS_INFINITY));
  return q;
}

namespace {

class CycloneParticipant final : public Participant, public internal::ProfileSource {
 public:
  explicit CycloneParticipant(const internal::ResolvedOptions& o) : options_(o) {
    const std::string xml = internal::read_file(o.dds_profile_file, "DDS profile file");
    internal::enforce_addresses(internal::cyclonedds_address_violations(
                                    xml, o.dds_profile_file,
                                    internal::AddressPolicy::for_this_machine(o.allowed_addresses)),
                                o);
    for (auto& p : internal::load_qos_yaml(o.qos_file)) {
      names_.push_back(p.name);
      profiles_.emplace(p.name, std::move(p));
    }
    DomainRegistry::instance().acquire(o.domain_id, xml, o.dds_profile_file);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_entity_name(qos, o.name.c_str());
    if (o.security) add_security_properties(*o.security, qos);
    participant_ = dds_create_participant(o.domain_id, qos, nullptr);
    dds_delete_qos(qos);
    if (participant_ < 0) {
      DomainRegistry::instance().release(o.domain_id);
      throw std::runtime_error("Cyclone DDS: cannot create a participant on domain " +
                               std::to_string(o.domain_id) + ": " + rc_text(participant_) +
                               (o.security
                                    ? " (DDS Security identity '" + o.security->certificate +
                                          "': the security plugins refused it; their log is above)"
                                    : std::string()));
    }
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, &CycloneParticipant::on_builtin);
    publications_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, l);
    subscriptions_ =
        dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, l);
    dds_delete_listener(l);
    participants_ =
        dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
    if (dds_get_guid(participant_, &guid_) != DDS_RETCODE_OK) guid_ = {};
  }
  ~CycloneParticipant() override {
    dds_delete(publications_);  // first: its listener uses topics_
    dds_delete(subscriptions_);
    dds_delete(participants_);
    dds_delete(participant_);
    DomainRegistry::instance().release(options_.domain_id);
  }

  [[nodiscard]] std::string_view backend() const noexcept override { return "cyclonedds"; }
  [[nodiscard]] std::uint32_t domain_id() const noexcept override { return options_.domain_id; }
  [[nodiscard]] std::vector<std::string> qos_profiles() const override { return names_; }
  [[nodiscard]] std::vector<std::string> exposed_addresses() const override {
    std::vector<std::string> out;
    for (const auto& l : internal::local_addresses()) {
      if (internal::is_loopback(l.address)) continue;
      const auto& allowed = options_.allowed_addresses;
      if (std::find(allowed.begin(), allowed.end(), l.address) != allowed.end()) continue;
      out.push_back(l.address + " (" + l.interface + ")");
    }
    return out;
  }
  [[nodiscard]] std::vector<std::string> remote_participants() const override {
    std::vector<std::string> out;
    for (auto& [guid, name] : participant_names()) out.push_back(std::move(name));
    std::sort(out.begin(), out.end());
    return out;
  }
  [[nodiscard]] std::vector<DiscoveredEndpoint> discovered_endpoints() const override {
    const auto names = participant_names();
    const std::lock_guard lock(mutex_);
    return remotes_.list(names);
  }

  std::unique_ptr<detail::WriterBackend> create_writer(const detail::EndpointSpec& spec) override;
  std::unique_ptr<detail::ReaderBackend> create_reader(const detail::EndpointSpec& spec) override;

  [[nodiscard]] internal::QosProfile endpoint_profile(const std::string& name,
                                                      bool /*writer*/) const override {
    return profile(name);
  }
  const internal::QosProfile& profile(const std::string& name) const {
    auto it = profiles_.find(name);
    if (it == profiles_.end()) internal::throw_unknown_profile(name, options_.qos_file, names_);
    return it->second;
  }

  template <class T>
  dds_entity_t acquire_topic(const std::string& name, internal::EndpointState* state) {
    const std::lock_guard lock(mutex_);
    if (auto it = topics_.find(name); it != topics_.end()) {
      if (it->second.type != T::kTypeName) {
        throw std::invalid_argument("topic '" + name + "' is already used with type " +
                                    it->second.type + " in this participant: cannot use it as " +
                                    std::string(T::kTypeName));
      }
      ++it->second.refs;
      it->second.endpoints.add(state);
      remotes_.check_new(*state, name, it->second.type);
      return it->second.topic;
    }
    const dds_entity_t t =
        dds_create_topic(participant_, Types<T>::descriptor(), name.c_str(), nullptr, nullptr);
    if (t < 0) {
      throw std::runtime_error("Cyclone DDS: cannot create topic '" + name + "' of type " +
                               std::string(T::kTypeName) + ": " + rc_text(t));
    }
    auto& entry =
        topics_.emplace(name, TopicEntry{t, 1, std::string(T::kTypeName), {}}).first->second;
    entry.endpoints.add(state);
    remotes_.check_new(*state, name, std::string(T::kTypeName));
    return t;
  }
  void release_topic(dds_entity_t topic, internal::EndpointState* state) noexcept {
    const std::lock_guard lock(mutex_);
    for (auto it = topics_.begin(); it != topics_.end(); ++it) {
      if (it->second.topic != topic) continue;
      it->second.endpoints.remove(state);
      if (--it->second.refs == 0) {
        dds_delete(topic);
        topics_.erase(it);
        return;
      }
    }
  }
  [[nodiscard]] dds_entity_t handle() const noexcept { return participant_; }
  [[nodiscard]] const std::string& qos_file() const noexcept { return options_.qos_file; }

 private:
  struct TopicEntry {
    dds_entity_t topic;
    int refs;
    std::string type;
    internal::TopicEndpoints endpoints;
  };

  /// The other participants of the domain, alive: GUID (guid_text) → name. The DCPSParticipant
  /// builtin topic keeps one instance per participant: read them all.
  [[nodiscard]] std::map<std::string, std::string> participant_names() const {
    std::map<std::string, std::string> names;
    constexpr int kMax = 64;
    void* samples[kMax] = {};
    dds_sample_info_t infos[kMax];
    const dds_return_t n = dds_read(participants_, samples, infos, kMax, kMax);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
      if (std::equal(std::begin(p->key.v), std::end(p->key.v), std::begin(guid_.v))) continue;
      char* name = nullptr;
      auto& entry = names[guid_text(p->key)];
      if (p->qos != nullptr && dds_qget_entity_name(p->qos, &name) && name != nullptr) {
        entry = name;
        dds_free(name);
      }
    }
    if (n > 0) dds_return_loan(participants_, samples, n);
    return names;
  }

  // Discovery of endpoints (the DCPSPublication/DCPSSubscription builtin topics): a topic name
  // with another type is reported (DDS just never matches them).
  static void on_builtin(dds_entity_t reader, void* arg) {
    auto* self = static_cast<CycloneParticipant*>(arg);
    const std::string_view kind = reader == self->publications_ ? "writer" : "reader";
    void* samples[8] = {};
    dds_sample_info_t infos[8];
    dds_return_t n = 0;
    while ((n = dds_take(reader, samples, infos, 8, 8)) > 0) {
      for (dds_return_t i = 0; i < n; ++i) {
        const std::string id = std::to_string(infos[i].instance_handle);
        const std::lock_guard lock(self->mutex_);
        if (infos[i].instance_state != DDS_IST_ALIVE) {
          self->remotes_.remove(id);
          continue;
        }
        if (!infos[i].valid_data) continue;
        const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        if (e->topic_name == nullptr || e->type_name == nullptr) continue;
        // The builtin-topic readers of the other participants of this process (this backend's
        // own discovery readers): Cyclone's, local, never on the wire.
        if (std::string_view(e->type_name).starts_with("org::eclipse::cyclonedds::builtin::")) {
          continue;
        }
        self->remotes_.add(
            id, {e->topic_name, e->type_name, std::string(kind), guid_text(e->participant_key),
                 reliability_name(e->qos), durability_name(e->qos)});
        if (auto it = self->topics_.find(e->topic_name); it != self->topics_.end()) {
          it->second.endpoints.check(it->first, it->second.type, e->type_name, kind);
        }
      }
      dds_return_loan(reader, samples, n);
      std::fill(std::begin(samples), std::end(samples), nullptr);
    }
  }
  static std::string guid_text(const dds_guid_t& g) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    for (const unsigned char b : g.v) {
      out += kHex[b >> 4];
      out += kHex[b & 15];
    }
    return out;
  }
  static std::string reliability_name(const dds_qos_t* q) {
    dds_reliability_kind_t k = DDS_RELIABILITY_BEST_EFFORT;
    dds_duration_t blocking = 0;
    if (q == nullptr || !dds_qget_reliability(q, &k, &blocking)) return "";
    return k == DDS_RELIABILITY_RELIABLE ? "reliable" : "best_effort";
  }
  static std::string durability_name(const dds_qos_t* q) {
    dds_durability_kind_t k = DDS_DURABILITY_VOLATILE;
    if (q == nullptr || !dds_qget_durability(q, &k)) return "";
    switch (k) {
      case DDS_DURABILITY_VOLATILE:
        return "volatile";
      case DDS_DURABILITY_TRANSIENT_LOCAL:
        return "transient_local";
      case DDS_DURABILITY_TRANSIENT:
        return "transient";
      case DDS_DURABILITY_PERSISTENT:
        return "persistent";
    }
    return "?";
  }

  internal::ResolvedOptions options_;
  std::map<std::string, internal::QosProfile> profiles_;
  std::vector<std::string> names_;
  mutable std::mutex mutex_;
  dds_entity_t participant_ = 0;
  dds_entity_t publications_ = 0;
  dds_entity_t subscriptions_ = 0;
  dds_entity_t participants_ = 0;  ///< DCPSParticipant reader
  dds_guid_t guid_{};              ///< this participant's, left out of remote_participants()
  std::map<std::string, TopicEntry> topics_;
  internal::RemoteEndpoints remotes_;
};

std::int32_t i32(std::uint32_t v) {
  return static_cast<std::int32_t>(v);
}

template <class T>
class CycloneWriter final : public detail::WriterBackend {
 public:
  CycloneWriter(std::shared_ptr<CycloneParticipant> p, const detail::EndpointSpec& spec)
      : participant_(std::move(p)) {
    const internal::QosProfile& profile = participant_->profile(spec.qos_profile);
    if (profile.flow) {
      throw std::invalid_argument(
          "QoS profile '" + spec.qos_profile + "' in '" + participant_->qos_file() +
          "' asks for a flow controller (" + std::to_string(profile.flow->bytes_per_period) +
          " B per " + std::to_string(profile.flow->period_ms) +
          " ms), which the cyclonedds backend does not have (Cyclone DDS 0.10): use the "
          "fastdds backend, or a profile without flow_controller and shape the link (tc tbf)");
    }
    topic_ = participant_->acquire_topic<T>(spec.topic, &state_);
    dds_qos_t* qos = make_qos(profile);
    if (spec.ignore_local) dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_publication_matched(l, &CycloneWriter::on_matched);
    dds_lset_offered_deadline_missed(l, &CycloneWriter::on_deadline);
    dds_lset_offered_incompatible_qos(l, &CycloneWriter::on_incompatible);
    dds_lset_liveliness_lost(l, &CycloneWriter::on_liveliness_lost);
    writer_ = dds_create_writer(participant_->handle(), topic_, qos, l);
    dds_delete_listener(l);
    dds_delete_qos(qos);
    if (writer_ < 0) {
      participant_->release_topic(topic_, &state_);
      throw std::runtime_error("Cyclone DDS: cannot create a writer on '" + spec.topic +
                               "' with QoS profile '" + spec.qos_profile +
                               "': " + rc_text(writer_));
    }
  }
  ~CycloneWriter() override {
    dds_delete(writer_);  // waits for listener calls in progress
    participant_->release_topic(topic_, &state_);
  }
  CycloneWriter(const CycloneWriter&) = delete;
  CycloneWriter& operator=(const CycloneWriter&) = delete;

  WriteResult write(const void* message) noexcept override {
    const std::lock_guard lock(mutex_);
    if (!to_cyclonedds(*static_cast<const T*>(message), sample_, scratch_)) {
      return WriteResult::kInvalid;
    }
    const dds_return_t rc = dds_write(writer_, &sample_);
    if (rc == DDS_RETCODE_OK) return WriteResult::kOk;
    if (rc == DDS_RETCODE_TIMEOUT) return WriteResult::kTimeout;
    return WriteResult::kError;
  }
  bool wait_for_acks(std::chrono::nanoseconds timeout) noexcept override {
    return dds_wait_for_acks(writer_, static_cast<dds_duration_t>(timeout.count())) ==
           DDS_RETCODE_OK;
  }
  [[nodiscard]] EndpointStatus status() const override { return state_.snapshot(); }
  void set_event_handler(EventHandler h) override { state_.set_handler(std::move(h)); }

 private:
  static CycloneWriter& self(void* arg) { return *static_cast<CycloneWriter*>(arg); }
  static void on_matched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
    auto& w = self(arg);
    w.state_.matched = i32(s.current_count);
    w.state_.emit(internal::event(EventKind::kMatched, i32(s.current_count), s.current_count_change,
                                  s.total_count));
  }
  static void on_deadline(dds_entity_t, const dds_offered_deadline_missed_status_t s, void* arg) {
    auto& w = self(arg);
    w.state_.deadline_missed = s.total_count;
    w.state_.emit(
        internal::event(EventKind::kDeadlineMissed, 0, s.total_count_change, s.total_count));
  }
  static void on_incompatible(dds_entity_t, const dds_offered_incompatible_qos_status_t s,
                              void* arg) {
    auto& w = self(arg);
    w.state_.incompatible_qos = s.total_count;
    w.state_.emit(
        internal::event(EventKind::kIncompatibleQos, 0, s.total_count_change, s.total_count));
  }
  static void on_liveliness_lost(dds_entity_t, const dds_liveliness_lost_status_t s, void* arg) {
    auto& w = self(arg);
    w.state_.liveliness_lost = s.total_count;
    w.state_.emit(
        internal::event(EventKind::kLivelinessLost, 0, s.total_count_change, s.total_count));
  }

  std::shared_ptr<CycloneParticipant> participant_;
  dds_entity_t topic_ = 0;
  dds_entity_t writer_ = 0;
  std::mutex mutex_;
  typename Types<T>::Gen sample_{};
  Scratch<T> scratch_;
  internal::EndpointState state_;
};

template <class T>
class CycloneReader final : public detail::ReaderBackend {
 public:
  CycloneReader(std::shared_ptr<CycloneParticipant> p, const detail::EndpointSpec& spec)
      : participant_(std::move(p)) {
    const internal::QosProfile& profile = participant_->profile(spec.qos_profile);
    topic_ = participant_->acquire_topic<T>(spec.topic, &state_);
    dds_qos_t* qos = make_qos(profile);
    if (spec.ignore_local) dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
    dds_listener_t* l = make_listener(false);
    reader_ = dds_create_reader(participant_->handle(), topic_, qos, l);
    dds_delete_listener(l);
    dds_delete_qos(qos);
    if (reader_ < 0) {
      participant_->release_topic(topic_, &state_);
      throw std::runtime_error("Cyclone DDS: cannot create a reader on '" + spec.topic +
                               "' with QoS profile '" + spec.qos_profile +
                               "': " + rc_text(reader_));
    }
    waitset_ = dds_create_waitset(participant_->handle());
    condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
    if (waitset_ < 0 || condition_ < 0 || dds_waitset_attach(waitset_, condition_, 0) < 0) {
      dds_delete(reader_);
      participant_->release_topic(topic_, &state_);
      throw std::runtime_error("Cyclone DDS: cannot create the wait set of '" + spec.topic + "'");
    }
  }
  ~CycloneReader() override {
    data_.set({});
    dds_delete(waitset_);
    dds_delete(reader_);  // and its read condition; waits for listener calls in progress
    participant_->release_topic(topic_, &state_);
  }
  CycloneReader(const CycloneReader&) = delete;
  CycloneReader& operator=(const CycloneReader&) = delete;

  bool take(void* message, SampleInfo& info) noexcept override {
    const std::lock_guard lock(mutex_);
    for (;;) {
      void* samples[1] = {nullptr};
      dds_sample_info_t infos[1];
      const dds_return_t n = dds_take(reader_, samples, infos, 1, 1);
      if (n <= 0) return false;
      bool ok = false;
      if (infos[0].valid_data) {
        ok = from_cyclonedds(*static_cast<const typename Types<T>::Gen*>(samples[0]),
                             *static_cast<T*>(message));
        if (!ok) ++state_.invalid_samples;
      }
      info.source_timestamp_ns = infos[0].source_timestamp;
      dds_return_loan(reader_, samples, n);
      if (ok) return true;
    }
  }
  bool wait(std::chrono::nanoseconds timeout) noexcept override {
    const dds_duration_t t =
        timeout.count() <= 0 ? 0 : static_cast<dds_duration_t>(timeout.count());
    return dds_waitset_wait(waitset_, nullptr, 0, t) > 0;
  }
  void set_data_handler(std::function<void()> h) override {
    // The data-available listener only while there is a handler: it costs a call per sample.
    // (dds_set_listener waits for listener calls in progress: never call this from a handler.)
    const bool run = static_cast<bool>(h);
    data_.set(std::move(h));
    const std::lock_guard lock(listener_mutex_);
    if (run != data_listener_) {
      dds_listener_t* l = make_listener(run);
      dds_set_listener(reader_, l);
      dds_delete_listener(l);
      data_listener_ = run;
    }
    if (run) data_.invoke();
  }
  void set_event_handler(EventHandler h) override { state_.set_handler(std::move(h)); }
  [[nodiscard]] EndpointStatus status() const override { return state_.snapshot(); }

 private:
  dds_listener_t* make_listener(bool with_data) {
    dds_listener_t* l = dds_create_listener(this);
    if (with_data) dds_lset_data_available(l, &CycloneReader::on_data);
    dds_lset_subscription_matched(l, &CycloneReader::on_matched);
    dds_lset_requested_deadline_missed(l, &CycloneReader::on_deadline);
    dds_lset_requested_incompatible_qos(l, &CycloneReader::on_incompatible);
    dds_lset_liveliness_changed(l, &CycloneReader::on_liveliness);
    dds_lset_sample_lost(l, &CycloneReader::on_sample_lost);
    return l;
  }

  static CycloneReader& self(void* arg) { return *static_cast<CycloneReader*>(arg); }
  static void on_data(dds_entity_t, void* arg) { self(arg).data_.invoke(); }
  static void on_matched(dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
    auto& r = self(arg);
    r.state_.matched = i32(s.current_count);
    r.state_.emit(internal::event(EventKind::kMatched, i32(s.current_count), s.current_count_change,
                                  s.total_count));
  }
  static void on_deadline(dds_entity_t, const dds_requested_deadline_missed_status_t s, void* arg) {
    auto& r = self(arg);
    r.state_.deadline_missed = s.total_count;
    r.state_.emit(
        internal::event(EventKind::kDeadlineMissed, 0, s.total_count_change, s.total_count));
  }
  static void on_incompatible(dds_entity_t, const dds_requested_incompatible_qos_status_t s,
                              void* arg) {
    auto& r = self(arg);
    r.state_.incompatible_qos = s.total_count;
    r.state_.emit(
        internal::event(EventKind::kIncompatibleQos, 0, s.total_count_change, s.total_count));
  }
  static void on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t s, void* arg) {
    auto& r = self(arg);
    r.state_.alive_writers = i32(s.alive_count);
    r.state_.emit(internal::event(EventKind::kLivelinessChanged, i32(s.alive_count),
                                  s.alive_count_change, s.not_alive_count));
  }
  static void on_sample_lost(dds_entity_t, const dds_sample_lost_status_t s, void* arg) {
    auto& r = self(arg);
    r.state_.samples_lost = s.total_count;
    r.state_.emit(internal::event(EventKind::kSampleLost, 0, s.total_count_change, s.total_count));
  }

  std::shared_ptr<CycloneParticipant> participant_;
  dds_entity_t topic_ = 0;
  dds_entity_t reader_ = 0;
  dds_entity_t waitset_ = 0;
  dds_entity_t condition_ = 0;
  std::mutex mutex_;
  internal::EndpointState state_;
  internal::DataHandlerSlot data_;
  std::mutex listener_mutex_;
  bool data_listener_ = false;
};

std::unique_ptr<detail::WriterBackend> CycloneParticipant::create_writer(
    const detail::EndpointSpec& spec) {
  internal::check_permitted(options_, spec.topic, /*publish=*/true);
  auto self = std::static_pointer_cast<CycloneParticipant>(shared_from_this());
  return dispatch(spec.kind, [&]<class T>() -> std::unique_ptr<detail::WriterBackend> {
    return std::make_unique<CycloneWriter<T>>(self, spec);
  });
}

std::unique_ptr<detail::ReaderBackend> CycloneParticipant::create_reader(
    const detail::EndpointSpec& spec) {
  internal::check_permitted(options_, spec.topic, /*publish=*/false);
  auto self = std::static_pointer_cast<CycloneParticipant>(shared_from_this());
  return dispatch(spec.kind, [&]<class T>() -> std::unique_ptr<detail::ReaderBackend> {
    return std::make_unique<CycloneReader<T>>(self, spec);
  });
}

}  // namespace
}  // namespace cyclonedds

namespace internal {
std::shared_ptr<Participant> make_cyclonedds_participant(const ResolvedOptions& options) {
  return std::make_shared<cyclonedds::CycloneParticipant>(options);
}
}  // namespace internal

}  // namespace wmr::bus
