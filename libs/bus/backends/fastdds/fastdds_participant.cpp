// The Fast DDS backend: participant, typed writers and readers over the generated types.
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <tinyxml2.h>

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "fastdds_backend.hpp"
#include "fastdds_convert.hpp"

namespace wmr::bus {
namespace fastdds {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::Duration_t;

namespace {

/// Participant profile names of a Fast DDS XML file and the default one ("" if none).
std::pair<std::vector<std::string>, std::string> participant_profiles(const std::string& path) {
  const std::string text = internal::read_file(path, "DDS profile file");
  tinyxml2::XMLDocument doc;
  std::vector<std::string> names;
  std::string fallback;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) return {names, fallback};
  std::vector<const tinyxml2::XMLElement*> stack{doc.RootElement()};
  while (!stack.empty()) {
    const auto* e = stack.back();
    stack.pop_back();
    for (; e != nullptr; e = e->NextSiblingElement()) {
      if (std::string_view(e->Name()) == "participant") {
        if (const char* n = e->Attribute("profile_name")) {
          names.emplace_back(n);
          if (e->BoolAttribute("is_default_profile", false)) fallback = n;
        }
      } else {
        stack.push_back(e->FirstChildElement());
      }
    }
  }
  return {names, fallback};
}

/// The builtin plugins of the DDS Security specification, as Fast DDS names their properties.
void add_security_properties(const SecurityFiles& f, dds::DomainParticipantQos& qos) {
  auto& props = qos.properties().properties();
  const auto set = [&props](const std::string& name, const std::string& value) {
    props.emplace_back(name, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

class FastParticipant final : public Participant,
                              public internal::ProfileSource,
                              private dds::DomainParticipantListener {
 public:
  FastParticipant(const internal::ResolvedOptions& o, const ParticipantQosHook& hook)
      : options_(o) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    load_profiles_file(o.dds_profile_file, "DDS profile file");
    auto [names, fallback] = participant_profiles(o.dds_profile_file);
    std::string profile = o.participant_profile.empty() ? fallback : o.participant_profile;
    if (profile.empty()) {
      throw std::invalid_argument("DDS profile file '" + o.dds_profile_file +
                                  "': no participant profile named and none is "
                                  "is_default_profile; profiles: " +
                                  internal::join(names));
    }
    dds::DomainParticipantQos qos;
    if (std::find(names.begin(), names.end(), profile) == names.end() ||
        factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::invalid_argument("unknown participant profile '" + profile + "' in '" +
                                  o.dds_profile_file + "': known: " + internal::join(names));
    }
    options_.participant_profile = profile;
    if (o.security) add_security_properties(*o.security, qos);
    if (hook) hook(qos);
    internal::enforce_addresses(
        address_violations(qos, internal::AddressPolicy::for_this_machine(o.allowed_addresses)),
        options_);
    qos.name(o.name);

    load_profiles_file(o.qos_file, "QoS profile file");
    const std::string qos_text = internal::read_file(o.qos_file, "QoS profile file");
    writer_profiles_ = internal::fastdds_endpoint_profile_names(qos_text, "data_writer");
    reader_profiles_ = internal::fastdds_endpoint_profile_names(qos_text, "data_reader");

    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(o.domain_id), qos, this,
                                               dds::StatusMask::none());
    if (participant_ == nullptr) {
      throw std::runtime_error("Fast DDS: cannot create a participant on domain " +
                               std::to_string(o.domain_id) + " with profile '" + profile + "'" +
                               (o.security
                                    ? " and the DDS Security identity '" + o.security->certificate +
                                          "' (the security plugins refused it; their log is above)"
                                    : std::string()));
    }
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      destroy();
      throw std::runtime_error("Fast DDS: cannot create a publisher/subscriber");
    }
  }

  ~FastParticipant() override { destroy(); }

  [[nodiscard]] std::string_view backend() const noexcept override { return "fastdds"; }
  [[nodiscard]] std::uint32_t domain_id() const noexcept override { return options_.domain_id; }
  [[nodiscard]] std::vector<std::string> qos_profiles() const override { return writer_profiles_; }
  [[nodiscard]] std::vector<std::string> remote_participants() const override {
    const std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [guid, name] : participants_) out.push_back(name);
    std::sort(out.begin(), out.end());
    return out;
  }

  [[nodiscard]] std::vector<DiscoveredEndpoint> discovered_endpoints() const override {
    const std::lock_guard lock(mutex_);
    return remotes_.list(participants_);
  }

  std::unique_ptr<detail::WriterBackend> create_writer(const detail::EndpointSpec& spec) override;
  std::unique_ptr<detail::ReaderBackend> create_reader(const detail::EndpointSpec& spec) override;

  /// Finds or creates the topic (registering its type); one reference per endpoint.
  template <class T>
  dds::Topic* acquire_topic(const std::string& name, internal::EndpointState* state) {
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
    const std::string type(T::kTypeName);
    if (types_.count(type) == 0) {
      dds::TypeSupport ts(new typename Types<T>::PubSub());
      if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("Fast DDS: cannot register type " + type);
      }
      types_.emplace(type, ts);
    }
    dds::Topic* topic = participant_->create_topic(name, type, dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) {
      throw std::runtime_error("Fast DDS: cannot create topic '" + name + "' of type " + type);
    }
    auto& entry = topics_.emplace(name, TopicEntry{topic, 1, type, {}}).first->second;
    entry.endpoints.add(state);
    remotes_.check_new(*state, name, type);
    return topic;
  }

  void release_topic(dds::Topic* topic, internal::EndpointState* state) {
    const std::lock_guard lock(mutex_);
    for (auto it = topics_.begin(); it != topics_.end(); ++it) {
      if (it->second.topic != topic) continue;
      it->second.endpoints.remove(state);
      if (--it->second.refs == 0) {
        participant_->delete_topic(topic);
        topics_.erase(it);
        return;
      }
    }
  }

  [[nodiscard]] internal::QosProfile endpoint_profile(const std::string& name,
                                                      bool writer) const override {
    return writer ? to_profile(name, writer_qos(name)) : to_profile(name, reader_qos(name));
  }
  /// Whether `handle` (of a matched endpoint or a sample's writer) is of this participant.
  [[nodiscard]] bool is_local(const rtps::InstanceHandle_t& handle) const {
    rtps::GUID_t guid;
    rtps::iHandle2GUID(guid, handle);
    return guid.guidPrefix == participant_->guid().guidPrefix;
  }
  dds::DataWriterQos writer_qos(const std::string& profile) const {
    dds::DataWriterQos q;
    if (std::find(writer_profiles_.begin(), writer_profiles_.end(), profile) ==
            writer_profiles_.end() ||
        publisher_->get_datawriter_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) {
      internal::throw_unknown_profile(profile, options_.qos_file, writer_profiles_);
    }
    return q;
  }
  dds::DataReaderQos reader_qos(const std::string& profile) const {
    dds::DataReaderQos q;
    if (std::find(reader_profiles_.begin(), reader_profiles_.end(), profile) ==
            reader_profiles_.end() ||
        subscriber_->get_datareader_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) {
      internal::throw_unknown_profile(profile, options_.qos_file, reader_profiles_);
    }
    return q;
  }

  dds::Publisher* publisher() const noexcept { return publisher_; }
  dds::Subscriber* subscriber() const noexcept { return subscriber_; }

 private:
  struct TopicEntry {
    dds::Topic* topic;
    int refs;
    std::string type;
    internal::TopicEndpoints endpoints;
  };

  void on_participant_discovery(
      dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    std::ostringstream id;
    id << info.info.m_guid;
    const std::lock_guard lock(mutex_);
    if (info.status == S::DISCOVERED_PARTICIPANT || info.status == S::CHANGED_QOS_PARTICIPANT) {
      participants_[id.str()] = info.info.m_participantName.to_string();
    } else {
      participants_.erase(id.str());
      remotes_.remove_participant(id.str());
    }
  }

  // Discovery of remote endpoints: a topic name with another type is reported (DDS just never
  // matches them). Runs on a Fast DDS thread; event handlers must not create or delete endpoints.
  void on_publisher_discovery(dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
    const auto& q = info.info.m_qos;
    discovered(info.status == S::DISCOVERED_WRITER, info.status == S::CHANGED_QOS_WRITER,
               info.status == S::REMOVED_WRITER, info.info.guid(),
               info.info.topicName().to_string(), info.info.typeName().to_string(), "writer",
               q.m_reliability.kind, q.m_durability.kind);
  }
  void on_subscriber_discovery(dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
    const auto& q = info.info.m_qos;
    discovered(info.status == S::DISCOVERED_READER, info.status == S::CHANGED_QOS_READER,
               info.status == S::REMOVED_READER, info.info.guid(),
               info.info.topicName().to_string(), info.info.typeName().to_string(), "reader",
               q.m_reliability.kind, q.m_durability.kind);
  }
  void discovered(bool added, bool changed, bool removed,
                  const eprosima::fastrtps::rtps::GUID_t& guid, const std::string& topic,
                  const std::string& type, const char* kind,
                  dds::ReliabilityQosPolicyKind reliability,
                  dds::DurabilityQosPolicyKind durability) {
    namespace rtps = eprosima::fastrtps::rtps;
    std::ostringstream id;
    id << guid;
    std::ostringstream owner;  // the key of participants_
    owner << rtps::GUID_t(guid.guidPrefix, rtps::c_EntityId_RTPSParticipant);
    const std::lock_guard lock(mutex_);
    if (removed) remotes_.remove(id.str());
    if (!added && !changed) return;
    remotes_.add(id.str(), {topic, type, kind, owner.str(), reliability_name(reliability),
                            durability_name(durability)});
    if (!added) return;  // a change of QoS: the type clash, if any, was reported already
    if (auto it = topics_.find(topic); it != topics_.end()) {
      it->second.endpoints.check(topic, it->second.type, type, kind);
    }
  }
  static std::string reliability_name(dds::ReliabilityQosPolicyKind k) {
    return k == dds::RELIABLE_RELIABILITY_QOS ? "reliable" : "best_effort";
  }
  static std::string durability_name(dds::DurabilityQosPolicyKind k) {
    switch (k) {
      case dds::VOLATILE_DURABILITY_QOS:
        return "volatile";
      case dds::TRANSIENT_LOCAL_DURABILITY_QOS:
        return "transient_local";
      case dds::TRANSIENT_DURABILITY_QOS:
        return "transient";
      case dds::PERSISTENT_DURABILITY_QOS:
        return "persistent";
    }
    return "?";
  }

  void destroy() noexcept {
    if (participant_ == nullptr) return;
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  internal::ResolvedOptions options_;
  mutable std::mutex mutex_;
  /// Remote participants: GUID → name (Fast DDS does not report this one: its own endpoints,
  /// if discovery reports them, are left out of discovered_endpoints() by that).
  std::map<std::string, std::string> participants_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, TopicEntry> topics_;
  internal::RemoteEndpoints remotes_;
  std::map<std::string, dds::TypeSupport> types_;
  std::vector<std::string> writer_profiles_;
  std::vector<std::string> reader_profiles_;
};

/// A match or unmatch. `local`: of an endpoint of this participant, which an ignore_local
/// endpoint leaves out of its count and its events (the intra-process layer delivers to it).
void matched(internal::EndpointState& state, bool local, std::int32_t& local_matched,
             std::int32_t current, std::int32_t change, std::int32_t total) {
  if (local) local_matched += change;
  state.matched = current - local_matched;
  if (!local) {
    state.emit(internal::event(EventKind::kMatched, current - local_matched, change,
                               static_cast<std::uint32_t>(total)));
  }
}

template <class T>
class FastWriter final : public detail::WriterBackend, private dds::DataWriterListener {
 public:
  FastWriter(std::shared_ptr<FastParticipant> p, const detail::EndpointSpec& spec)
      : participant_(std::move(p)), ignore_local_(spec.ignore_local) {
    const dds::DataWriterQos qos = participant_->writer_qos(spec.qos_profile);
    topic_ = participant_->acquire_topic<T>(spec.topic, &state_);
    writer_ =
        participant_->publisher()->create_datawriter(topic_, qos, this, dds::StatusMask::all());
    if (writer_ == nullptr) {
      participant_->release_topic(topic_, &state_);
      throw std::runtime_error("Fast DDS: cannot create a writer on '" + spec.topic +
                               "' with QoS profile '" + spec.qos_profile + "'");
    }
  }
  ~FastWriter() override {
    writer_->set_listener(nullptr);
    participant_->publisher()->delete_datawriter(writer_);
    participant_->release_topic(topic_, &state_);
  }
  FastWriter(const FastWriter&) = delete;
  FastWriter& operator=(const FastWriter&) = delete;

  WriteResult write(const void* message) noexcept override {
    const std::lock_guard lock(mutex_);
    if (!to_fastdds(*static_cast<const T*>(message), sample_)) return WriteResult::kInvalid;
    const ReturnCode_t rc = writer_->write(&sample_, dds::HANDLE_NIL);
    if (rc == ReturnCode_t::RETCODE_OK) return WriteResult::kOk;
    if (rc == ReturnCode_t::RETCODE_TIMEOUT) return WriteResult::kTimeout;
    return WriteResult::kError;
  }
  bool wait_for_acks(std::chrono::nanoseconds timeout) noexcept override;
  [[nodiscard]] EndpointStatus status() const override { return state_.snapshot(); }
  void set_event_handler(EventHandler h) override { state_.set_handler(std::move(h)); }

 private:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    const std::lock_guard lock(match_mutex_);  // a local match comes from the creating thread
    matched(state_, ignore_local_ && participant_->is_local(s.last_subscription_handle),
            local_matched_, s.current_count, s.current_count_change, s.total_count);
  }
  void on_offered_deadline_missed(dds::DataWriter*,
                                  const dds::OfferedDeadlineMissedStatus& s) override {
    state_.deadline_missed = static_cast<std::uint32_t>(s.total_count);
    state_.emit(internal::event(EventKind::kDeadlineMissed, 0, s.total_count_change,
                                static_cast<std::uint32_t>(s.total_count)));
  }
  void on_offered_incompatible_qos(dds::DataWriter*,
                                   const dds::OfferedIncompatibleQosStatus& s) override {
    state_.incompatible_qos = s.total_count;
    state_.emit(internal::event(EventKind::kIncompatibleQos, 0,
                                static_cast<std::int32_t>(s.total_count_change), s.total_count));
  }
  void on_liveliness_lost(dds::DataWriter*, const dds::LivelinessLostStatus& s) override {
    state_.liveliness_lost = static_cast<std::uint32_t>(s.total_count);
    state_.emit(internal::event(EventKind::kLivelinessLost, 0, s.total_count_change,
                                static_cast<std::uint32_t>(s.total_count)));
  }

  std::shared_ptr<FastParticipant> participant_;
  bool ignore_local_ = false;
  std::mutex match_mutex_;
  std::int32_t local_matched_ = 0;  ///< ignore_local: matched readers of this participant
  dds::Topic* topic_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  std::mutex mutex_;
  typename Types<T>::Gen sample_;
  internal::EndpointState state_;
};

Duration_t to_duration(std::chrono::nanoseconds d) {
  if (d.count() <= 0) return Duration_t(0, 0);
  const auto s = std::min<std::int64_t>(d.count() / 1'000'000'000, 0x7fffffff);
  return Duration_t(static_cast<std::int32_t>(s),
                    static_cast<std::uint32_t>(d.count() % 1'000'000'000));
}

template <class T>
bool FastWriter<T>::wait_for_acks(std::chrono::nanoseconds timeout) noexcept {
  return writer_->wait_for_acknowledgments(to_duration(timeout)) == ReturnCode_t::RETCODE_OK;
}

template <class T>
class FastReader final : public detail::ReaderBackend, private dds::DataReaderListener {
 public:
  FastReader(std::shared_ptr<FastParticipant> p, const detail::EndpointSpec& spec)
      : participant_(std::move(p)), ignore_local_(spec.ignore_local) {
    const dds::DataReaderQos qos = participant_->reader_qos(spec.qos_profile);
    topic_ = participant_->acquire_topic<T>(spec.topic, &state_);
    reader_ = participant_->subscriber()->create_datareader(topic_, qos, this, mask(false));
    if (reader_ == nullptr) {
      participant_->release_topic(topic_, &state_);
      throw std::runtime_error("Fast DDS: cannot create a reader on '" + spec.topic +
                               "' with QoS profile '" + spec.qos_profile + "'");
    }
  }
  ~FastReader() override {
    reader_->set_listener(nullptr);
    data_.set({});
    participant_->subscriber()->delete_datareader(reader_);
    participant_->release_topic(topic_, &state_);
  }
  FastReader(const FastReader&) = delete;
  FastReader& operator=(const FastReader&) = delete;

  bool take(void* message, SampleInfo& info) noexcept override {
    const std::lock_guard lock(mutex_);
    dds::SampleInfo si;
    while (reader_->take_next_sample(&sample_, &si) == ReturnCode_t::RETCODE_OK) {
      if (!si.valid_data) continue;
      if (ignore_local_ && participant_->is_local(si.publication_handle)) continue;
      if (!from_fastdds(sample_, *static_cast<T*>(message))) {
        ++state_.invalid_samples;
        continue;
      }
      info.source_timestamp_ns = si.source_timestamp.to_ns();
      return true;
    }
    return false;
  }
  bool wait(std::chrono::nanoseconds timeout) noexcept override {
    return reader_->wait_for_unread_message(to_duration(timeout));
  }
  void set_data_handler(std::function<void()> h) override {
    // on_data_available only while there is a handler: it costs a call per sample otherwise.
    const bool run = static_cast<bool>(h);
    data_.set(std::move(h));
    const std::lock_guard lock(listener_mutex_);
    if (run != data_listener_) {
      reader_->set_listener(this, mask(run));
      data_listener_ = run;
    }
    if (run) data_.invoke();  // what arrived before the handler
  }
  void set_event_handler(EventHandler h) override { state_.set_handler(std::move(h)); }
  [[nodiscard]] EndpointStatus status() const override { return state_.snapshot(); }

 private:
  static dds::StatusMask mask(bool with_data) {
    dds::StatusMask m =
        dds::StatusMask::subscription_matched()
        << dds::StatusMask::requested_deadline_missed() << dds::StatusMask::liveliness_changed()
        << dds::StatusMask::requested_incompatible_qos() << dds::StatusMask::sample_lost();
    if (with_data) m << dds::StatusMask::data_available();
    return m;
  }

  void on_data_available(dds::DataReader*) override { data_.invoke(); }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    const std::lock_guard lock(match_mutex_);
    matched(state_, ignore_local_ && participant_->is_local(s.last_publication_handle),
            local_matched_, s.current_count, s.current_count_change, s.total_count);
  }
  void on_requested_deadline_missed(dds::DataReader*,
                                    const dds::RequestedDeadlineMissedStatus& s) override {
    state_.deadline_missed = static_cast<std::uint32_t>(s.total_count);
    state_.emit(internal::event(EventKind::kDeadlineMissed, 0, s.total_count_change,
                                static_cast<std::uint32_t>(s.total_count)));
  }
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
    state_.alive_writers = s.alive_count;
    state_.emit(internal::event(EventKind::kLivelinessChanged, s.alive_count, s.alive_count_change,
                                static_cast<std::uint32_t>(s.not_alive_count)));
  }
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& s) override {
    state_.incompatible_qos = s.total_count;
    state_.emit(internal::event(EventKind::kIncompatibleQos, 0,
                                static_cast<std::int32_t>(s.total_count_change), s.total_count));
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
    state_.samples_lost = static_cast<std::uint32_t>(s.total_count);
    state_.emit(internal::event(EventKind::kSampleLost, 0, s.total_count_change,
                                static_cast<std::uint32_t>(s.total_count)));
  }

  std::shared_ptr<FastParticipant> participant_;
  bool ignore_local_ = false;
  std::mutex match_mutex_;
  std::int32_t local_matched_ = 0;  ///< ignore_local: matched writers of this participant
  dds::Topic* topic_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  typename Types<T>::Gen sample_;
  internal::EndpointState state_;
  internal::DataHandlerSlot data_;
  std::mutex listener_mutex_;
  bool data_listener_ = false;
};

std::unique_ptr<detail::WriterBackend> FastParticipant::create_writer(
    const detail::EndpointSpec& spec) {
  internal::check_permitted(options_, spec.topic, /*publish=*/true);
  auto self = std::static_pointer_cast<FastParticipant>(shared_from_this());
  return dispatch(spec.kind, [&]<class T>() -> std::unique_ptr<detail::WriterBackend> {
    return std::make_unique<FastWriter<T>>(self, spec);
  });
}

std::unique_ptr<detail::ReaderBackend> FastParticipant::create_reader(
    const detail::EndpointSpec& spec) {
  internal::check_permitted(options_, spec.topic, /*publish=*/false);
  auto self = std::static_pointer_cast<FastParticipant>(shared_from_this());
  return dispatch(spec.kind, [&]<class T>() -> std::unique_ptr<detail::ReaderBackend> {
    return std::make_unique<FastReader<T>>(self, spec);
  });
}

}  // namespace

std::shared_ptr<Participant> make_participant(const internal::ResolvedOptions& options,
                                              const ParticipantQosHook& hook) {
  return std::make_shared<FastParticipant>(options, hook);
}

}  // namespace fastdds

namespace internal {
std::shared_ptr<Participant> make_fastdds_participant(const ResolvedOptions& options) {
  return fastdds::make_participant(options, {});
}
}  // namespace internal

}  // namespace wmr::bus
