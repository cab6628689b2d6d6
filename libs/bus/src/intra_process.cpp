// The intra-process layer (ParticipantOptions::intra_process; docs/BUS.md, "Within a process").
//
// Every endpoint is a pair: a DDS endpoint that ignores this participant's own endpoints
// (EndpointSpec::ignore_local), for the other participants, and a local one. A write copies the
// plain struct once (a shared, immutable copy) into the queue of every compatible local reader of
// the topic, in the writer's thread, and writes to DDS unless no other participant's reader is
// matched: a volatile sample is then for nobody else; a keep-all transient-local one (the lockstep
// topics, written every period) is kept and written, in order, before the next sample once one is
// matched (or before wait_for_acks), as a DDS writer sends its history to a late reader. Keep-last
// transient-local writers (state, command) always write: a late reader gets their newest at once.
// Local queues follow the endpoint's QoS profile: keep last N per
// instance (the robot key) or keep all, lifespan, transient-local history for local readers that
// come late; reliability and durability decide, as in DDS, which writer reaches which reader.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <limits>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "internal.hpp"
#include "wmr/bus/messages.hpp"
#include "wmr/bus/participant.hpp"

namespace wmr::bus::internal {

namespace {

using SteadyClock = std::chrono::steady_clock;

/// A keep-all writer's history for late local readers is capped at this many samples per
/// instance (as deploy/qos/fastdds_profiles.xml caps the `lockstep` writers' DDS history).
constexpr std::size_t kKeepAllHistory = 2000;

/// What the layer needs of a message type, type-erased by MessageKind.
struct Ops {
  std::shared_ptr<const void> (*copy)(const void* message);
  void (*assign)(void* to, const void* from);
  bool (*valid)(const void* message);
  std::string (*key)(const void* message);
};

template <class T>
std::string key_of(const T& m) {
  if constexpr (requires { m.source; }) {
    return std::string(m.robot.view()) + '\0' + std::string(m.source.view());
  } else if constexpr (requires { m.robot; }) {
    return std::string(m.robot.view());
  } else {
    return {};  // keyless (Clock)
  }
}

template <class T>
Ops ops_of() {
  return Ops{
      [](const void* m) -> std::shared_ptr<const void> {
        return std::make_shared<const T>(*static_cast<const T*>(m));
      },
      [](void* to, const void* from) { *static_cast<T*>(to) = *static_cast<const T*>(from); },
      [](const void* m) { return within_bounds(*static_cast<const T*>(m)); },
      [](const void* m) { return key_of(*static_cast<const T*>(m)); },
  };
}

Ops ops_for(MessageKind kind) {
  return dispatch(kind, []<class T>() { return ops_of<T>(); });
}

/// One sample held locally.
struct Held {
  std::shared_ptr<const void> message;  ///< the plain struct of the topic's kind
  std::int64_t source_timestamp_ns = 0;
  SteadyClock::time_point written;
  std::string key;
};

/// Samples in arrival order, keep last `depth` per instance (depth = max: keep all).
class InstanceQueue {
 public:
  explicit InstanceQueue(std::size_t depth) : depth_(depth) {}
  void push(Held h) {
    auto& index = index_[h.key];
    if (index.size() >= depth_) {
      items_.erase(index.front());
      index.pop_front();
    }
    items_.push_back(std::move(h));
    index.push_back(std::prev(items_.end()));
  }
  std::optional<Held> pop() {
    if (items_.empty()) return std::nullopt;
    Held h = std::move(items_.front());
    index_[h.key].pop_front();
    items_.pop_front();
    return h;
  }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  [[nodiscard]] const std::list<Held>& items() const { return items_; }

 private:
  std::size_t depth_;
  std::list<Held> items_;
  std::unordered_map<std::string, std::deque<std::list<Held>::iterator>> index_;
};

std::size_t reader_depth(const QosProfile& q) {
  return q.history == QosProfile::History::kKeepAll
             ? std::numeric_limits<std::size_t>::max()
             : static_cast<std::size_t>(std::max(1, q.depth));
}
std::size_t history_depth(const QosProfile& q) {
  return q.history == QosProfile::History::kKeepAll
             ? kKeepAllHistory
             : static_cast<std::size_t>(std::max(1, q.depth));
}

/// DDS's request/offer rule for the two policies that decide delivery here.
bool compatible(const QosProfile& writer, const QosProfile& reader) {
  const bool reliability = reader.reliability == QosProfile::Reliability::kBestEffort ||
                           writer.reliability == QosProfile::Reliability::kReliable;
  const bool durability = reader.durability == QosProfile::Durability::kVolatile ||
                          writer.durability == QosProfile::Durability::kTransientLocal;
  return reliability && durability;
}

/// A local reader's side that writers see.
class LocalQueue {
 public:
  LocalQueue(QosProfile qos, Ops ops)
      : qos_(std::move(qos)), ops_(ops), queue_(reader_depth(qos_)) {}

  void push(Held h) {
    {
      const std::lock_guard lock(mutex_);
      queue_.push(std::move(h));
    }
    ready_.notify_all();
    invoke_handler();
  }
  /// A DDS sample may be in (the DDS reader's data handler, on a middleware thread that may hold
  /// the vendor reader's lock: it must not wait for a handler running elsewhere, which may be
  /// waiting for that very lock in take()).
  void dds_data() {
    {
      const std::lock_guard lock(mutex_);
      dds_pending_ = true;
    }
    ready_.notify_all();
    invoke_handler();
  }
  /// The oldest local sample within its lifespan; clears the DDS flag when there is none (the
  /// caller then takes from DDS).
  bool take_local(void* message, SampleInfo& info) {
    const std::lock_guard lock(mutex_);
    while (auto h = queue_.pop()) {
      if (qos_.lifespan && SteadyClock::now() - h->written > *qos_.lifespan) continue;
      ops_.assign(message, h->message.get());
      info.source_timestamp_ns = h->source_timestamp_ns;
      return true;
    }
    dds_pending_ = false;
    return false;
  }
  bool wait(std::chrono::nanoseconds timeout) {
    std::unique_lock lock(mutex_);
    return ready_.wait_for(lock, timeout, [&] { return !queue_.empty() || dds_pending_; });
  }
  void set_handler(std::function<void()> h) {
    const std::lock_guard lock(handler_mutex_);
    handler_ = std::move(h);
  }
  /// Runs the data handler, or has the thread running it run it once more: never waits for it.
  void invoke_handler() {
    again_.store(true);
    for (;;) {
      {
        const std::unique_lock lock(handler_mutex_, std::try_to_lock);
        if (!lock.owns_lock()) return;  // its holder runs it again (again_)
        while (again_.exchange(false)) {
          if (handler_) handler_();
        }
      }
      if (!again_.load()) return;  // set after the loop, before the unlock: once more
    }
  }
  [[nodiscard]] const QosProfile& qos() const { return qos_; }

 private:
  QosProfile qos_;
  Ops ops_;
  std::mutex mutex_;
  std::condition_variable ready_;
  InstanceQueue queue_;
  bool dds_pending_ = false;
  std::recursive_mutex handler_mutex_;  ///< held while the handler runs (recursive: it may write)
  std::function<void()> handler_;
  std::atomic<bool> again_{false};  ///< data came: the handler has to run (once more)
};

/// A local writer's side that late readers see: its transient-local history.
class LocalHistory {
 public:
  explicit LocalHistory(QosProfile qos) : qos_(std::move(qos)), history_(history_depth(qos_)) {}
  void keep(const Held& h) {
    if (qos_.durability != QosProfile::Durability::kTransientLocal) return;
    const std::lock_guard lock(mutex_);
    history_.push(h);
  }
  [[nodiscard]] std::vector<Held> copy() const {
    const std::lock_guard lock(mutex_);
    return {history_.items().begin(), history_.items().end()};
  }
  [[nodiscard]] const QosProfile& qos() const { return qos_; }

 private:
  QosProfile qos_;
  mutable std::mutex mutex_;
  InstanceQueue history_;
};

/// The local endpoints of one topic.
struct TopicEntry {
  std::mutex mutex;
  std::vector<std::shared_ptr<LocalQueue>> readers;
  std::vector<std::shared_ptr<LocalHistory>> writers;
};

class IntraParticipant;

class IntraWriter final : public detail::WriterBackend {
 public:
  IntraWriter(std::shared_ptr<IntraParticipant> p, std::shared_ptr<TopicEntry> topic,
              std::unique_ptr<detail::WriterBackend> dds, QosProfile qos, Ops ops)
      : participant_(std::move(p)),
        topic_(std::move(topic)),
        dds_(std::move(dds)),
        history_(std::make_shared<LocalHistory>(std::move(qos))),
        ops_(ops) {
    const std::lock_guard lock(topic_->mutex);
    topic_->writers.push_back(history_);
  }
  ~IntraWriter() override {
    const std::lock_guard lock(topic_->mutex);
    std::erase(topic_->writers, history_);
  }
  IntraWriter(const IntraWriter&) = delete;
  IntraWriter& operator=(const IntraWriter&) = delete;

  WriteResult write(const void* message) noexcept override {
    if (!ops_.valid(message)) return WriteResult::kInvalid;
    const std::lock_guard write_lock(write_mutex_);
    try {
      Held h{ops_.copy(message),
             std::chrono::duration_cast<std::chrono::nanoseconds>(
                 std::chrono::system_clock::now().time_since_epoch())
                 .count(),
             SteadyClock::now(), ops_.key(message)};
      history_->keep(h);
      std::vector<std::shared_ptr<LocalQueue>> readers;
      {
        const std::lock_guard lock(topic_->mutex);
        readers.reserve(topic_->readers.size());
        for (const auto& r : topic_->readers) {
          if (compatible(history_->qos(), r->qos())) readers.push_back(r);
        }
      }
      for (const auto& r : readers) r->push(h);  // outside the topic's lock: handlers may write
    } catch (const std::bad_alloc&) {
      return WriteResult::kError;
    }
    const QosProfile& q = history_->qos();
    const bool held = q.durability == QosProfile::Durability::kTransientLocal &&
                      q.history == QosProfile::History::kKeepAll;
    if (dds_->status().matched == 0 &&
        (held || q.durability == QosProfile::Durability::kVolatile)) {
      held_ = held_ || held;
      return WriteResult::kOk;
    }
    if (held_) return write_held();  // the history, this sample last
    return dds_->write(message);
  }
  bool wait_for_acks(std::chrono::nanoseconds timeout) noexcept override {
    {
      const std::lock_guard write_lock(write_mutex_);
      if (held_ && dds_->status().matched > 0 && write_held() != WriteResult::kOk) return false;
    }
    return dds_->wait_for_acks(timeout);  // local readers have every sample once written
  }
  [[nodiscard]] EndpointStatus status() const override {
    EndpointStatus s = dds_->status();
    const std::lock_guard lock(topic_->mutex);
    for (const auto& r : topic_->readers)
      s.matched += compatible(history_->qos(), r->qos()) ? 1 : 0;
    return s;
  }
  void set_event_handler(EventHandler h) override { dds_->set_event_handler(std::move(h)); }

 private:
  std::shared_ptr<IntraParticipant> participant_;
  std::shared_ptr<TopicEntry> topic_;
  std::unique_ptr<detail::WriterBackend> dds_;
  std::shared_ptr<LocalHistory> history_;
  Ops ops_;
  std::mutex write_mutex_;
  bool held_ = false;  ///< keep-all transient-local samples kept, not yet written to DDS

  /// Writes the kept history to DDS (a reader of another participant matched). Under write_mutex_.
  WriteResult write_held() noexcept {
    held_ = false;
    try {
      for (const Held& h : history_->copy()) {
        if (const WriteResult r = dds_->write(h.message.get()); r != WriteResult::kOk) return r;
      }
    } catch (const std::bad_alloc&) {
      return WriteResult::kError;
    }
    return WriteResult::kOk;
  }
};

class IntraReader final : public detail::ReaderBackend {
 public:
  IntraReader(std::shared_ptr<IntraParticipant> p, std::shared_ptr<TopicEntry> topic,
              std::unique_ptr<detail::ReaderBackend> dds, QosProfile qos, Ops ops)
      : participant_(std::move(p)),
        topic_(std::move(topic)),
        dds_(std::move(dds)),
        queue_(std::make_shared<LocalQueue>(std::move(qos), ops)) {
    std::vector<Held> late;
    {
      const std::lock_guard lock(topic_->mutex);
      topic_->readers.push_back(queue_);
      // Transient local: what the local writers kept, as a DDS writer sends its history to a
      // reader that matched late.
      if (queue_->qos().durability == QosProfile::Durability::kTransientLocal) {
        for (const auto& w : topic_->writers) {
          if (!compatible(w->qos(), queue_->qos())) continue;
          for (auto& h : w->copy()) late.push_back(std::move(h));
        }
      }
    }
    for (auto& h : late) queue_->push(std::move(h));
    dds_->set_data_handler([q = queue_.get()] { q->dds_data(); });
  }
  ~IntraReader() override {
    dds_->set_data_handler({});
    queue_->set_handler({});
    const std::lock_guard lock(topic_->mutex);
    std::erase(topic_->readers, queue_);
  }
  IntraReader(const IntraReader&) = delete;
  IntraReader& operator=(const IntraReader&) = delete;

  bool take(void* message, SampleInfo& info) noexcept override {
    if (queue_->take_local(message, info)) return true;
    return dds_->take(message, info);
  }
  bool wait(std::chrono::nanoseconds timeout) noexcept override { return queue_->wait(timeout); }
  void set_data_handler(std::function<void()> h) override {
    const bool run = static_cast<bool>(h);
    queue_->set_handler(std::move(h));
    if (run) queue_->invoke_handler();  // what arrived before the handler
  }
  void set_event_handler(EventHandler h) override { dds_->set_event_handler(std::move(h)); }
  [[nodiscard]] EndpointStatus status() const override {
    EndpointStatus s = dds_->status();
    const std::lock_guard lock(topic_->mutex);
    for (const auto& w : topic_->writers) s.matched += compatible(w->qos(), queue_->qos()) ? 1 : 0;
    return s;
  }

 private:
  std::shared_ptr<IntraParticipant> participant_;
  std::shared_ptr<TopicEntry> topic_;
  std::unique_ptr<detail::ReaderBackend> dds_;
  std::shared_ptr<LocalQueue> queue_;
};

class IntraParticipant final : public Participant {
 public:
  explicit IntraParticipant(std::shared_ptr<Participant> dds) : dds_(std::move(dds)) {
    profiles_ = dynamic_cast<const ProfileSource*>(dds_.get());
    if (profiles_ == nullptr) {
      throw std::logic_error("intra-process layer: the backend does not describe its profiles");
    }
  }

  [[nodiscard]] std::string_view backend() const noexcept override { return dds_->backend(); }
  [[nodiscard]] std::uint32_t domain_id() const noexcept override { return dds_->domain_id(); }
  [[nodiscard]] std::vector<std::string> qos_profiles() const override {
    return dds_->qos_profiles();
  }
  [[nodiscard]] std::vector<std::string> remote_participants() const override {
    return dds_->remote_participants();
  }
  [[nodiscard]] std::vector<DiscoveredEndpoint> discovered_endpoints() const override {
    return dds_->discovered_endpoints();
  }
  [[nodiscard]] std::vector<std::string> exposed_addresses() const override {
    return dds_->exposed_addresses();
  }

  std::unique_ptr<detail::WriterBackend> create_writer(const detail::EndpointSpec& spec) override {
    QosProfile qos = profiles_->endpoint_profile(spec.qos_profile, /*writer=*/true);
    detail::EndpointSpec remote = spec;
    remote.ignore_local = true;
    auto dds = dds_->create_writer(remote);  // checks the topic's type and the permissions
    return std::make_unique<IntraWriter>(self(), topic(spec.topic), std::move(dds), std::move(qos),
                                         ops_for(spec.kind));
  }
  std::unique_ptr<detail::ReaderBackend> create_reader(const detail::EndpointSpec& spec) override {
    QosProfile qos = profiles_->endpoint_profile(spec.qos_profile, /*writer=*/false);
    detail::EndpointSpec remote = spec;
    remote.ignore_local = true;
    auto dds = dds_->create_reader(remote);
    return std::make_unique<IntraReader>(self(), topic(spec.topic), std::move(dds), std::move(qos),
                                         ops_for(spec.kind));
  }

 private:
  std::shared_ptr<IntraParticipant> self() {
    return std::static_pointer_cast<IntraParticipant>(shared_from_this());
  }
  std::shared_ptr<TopicEntry> topic(const std::string& name) {
    const std::lock_guard lock(mutex_);
    auto& t = topics_[name];
    if (!t) t = std::make_shared<TopicEntry>();
    return t;
  }

  std::shared_ptr<Participant> dds_;
  const ProfileSource* profiles_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<TopicEntry>> topics_;
};

}  // namespace

std::shared_ptr<Participant> make_intra_process_participant(std::shared_ptr<Participant> dds) {
  return std::make_shared<IntraParticipant>(std::move(dds));
}

}  // namespace wmr::bus::internal
