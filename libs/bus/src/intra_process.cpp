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
#include <thread>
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
  std::optional<SteadyClock::time_point> expires;  ///< by the writer's lifespan; none: never
  std::string key;
  std::uint64_t seq = 0;  ///< the writer's count of its samples, from 1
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

/// DDS's request/offer rule: reliability, durability, deadline and liveliness (a reader asks for
/// at most what the writer offers; infinite is the largest period).
bool compatible(const QosProfile& writer, const QosProfile& reader) {
  constexpr auto kInfinite = std::chrono::nanoseconds::max();
  const bool reliability = reader.reliability == QosProfile::Reliability::kBestEffort ||
                           writer.reliability == QosProfile::Reliability::kReliable;
  const bool durability = reader.durability == QosProfile::Durability::kVolatile ||
                          writer.durability == QosProfile::Durability::kTransientLocal;
  const bool deadline = reader.deadline.value_or(kInfinite) >= writer.deadline.value_or(kInfinite);
  const bool liveliness =
      static_cast<int>(reader.liveliness) <= static_cast<int>(writer.liveliness) &&
      reader.lease.value_or(kInfinite) >= writer.lease.value_or(kInfinite);
  return reliability && durability && deadline && liveliness;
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
      if (h->expires && SteadyClock::now() > *h->expires) continue;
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
  /// Replaces the data handler; waits for a run of the old one to end.
  void set_handler(std::function<void()> h) {
    const std::lock_guard lock(handler_mutex_);
    handler_ = std::move(h);
  }
  /// Runs the data handler, or, when it runs already (on any thread, this one too: a handler
  /// that writes), has that run go once more. Never waits for it: one run at a time.
  void invoke_handler() {
    int state = run_.load();
    for (;;) {
      if (state == kIdle) {
        if (run_.compare_exchange_weak(state, kRunning)) break;
      } else if (state == kAgain || run_.compare_exchange_weak(state, kAgain)) {
        return;
      }
    }
    for (;;) {
      {
        const std::lock_guard lock(handler_mutex_);
        if (handler_) handler_();
      }
      int running = kRunning;
      if (run_.compare_exchange_strong(running, kIdle)) return;
      run_.store(kRunning);  // it was kAgain: data came meanwhile
    }
  }
  [[nodiscard]] const QosProfile& qos() const { return qos_; }

 private:
  static constexpr int kIdle = 0, kRunning = 1, kAgain = 2;
  QosProfile qos_;
  Ops ops_;
  std::mutex mutex_;
  std::condition_variable ready_;
  InstanceQueue queue_;
  bool dds_pending_ = false;
  std::mutex handler_mutex_;  ///< held while the handler runs
  std::function<void()> handler_;
  std::atomic<int> run_{kIdle};
};

/// A local writer: its transient-local history (for late local readers, and what it did not
/// send to DDS yet), its DDS writer, and the user's event handler. Shared with the participant's
/// flusher thread, which sends the held samples once another participant's reader matched.
struct WriterCore {
  WriterCore(std::unique_ptr<detail::WriterBackend> d, QosProfile q, Ops o)
      : dds(std::move(d)), qos(std::move(q)), ops(o), history(history_depth(qos)) {}

  std::unique_ptr<detail::WriterBackend> dds;
  const QosProfile qos;
  const Ops ops;
  /// Transient local: held back from DDS while no other participant reads it; what the history
  /// still holds (keep all: every sample; keep last: the newest of each instance) goes to DDS once
  /// one does, as DDS gives a late reader the writer's history.
  [[nodiscard]] bool holds() const {
    return qos.durability == QosProfile::Durability::kTransientLocal;
  }

  std::mutex history_mutex;  ///< history, next_seq (taken under the topic's lock)
  InstanceQueue history;
  std::uint64_t next_seq = 1;

  std::mutex dds_mutex;    ///< the order of DDS writes, sent
  std::uint64_t sent = 0;  ///< samples with seq ≤ sent went to DDS (or were not for it)
  bool held = false;       ///< samples after `sent` are kept for DDS

  std::mutex event_mutex;
  EventHandler user_events;

  /// Writes to DDS, in order, the kept samples after `sent` (a reader of another participant
  /// matched). Under dds_mutex. A failure leaves the rest held for the next try.
  WriteResult send_held() noexcept {
    std::vector<Held> kept;
    try {
      const std::lock_guard lock(history_mutex);
      for (const Held& h : history.items()) {
        if (h.seq > sent) kept.push_back(h);
      }
    } catch (const std::bad_alloc&) {
      return WriteResult::kError;
    }
    for (const Held& h : kept) {
      if (const WriteResult r = dds->write(h.message.get()); r != WriteResult::kOk) return r;
      sent = h.seq;
    }
    held = false;
    return WriteResult::kOk;
  }
};

/// The participant's thread that sends held samples when a writer's remote reader matched (a
/// DDS event arrives on a middleware thread, where writing could deadlock the vendor).
class Flusher {
 public:
  Flusher() : thread_([this] { loop(); }) {}
  ~Flusher() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  Flusher(const Flusher&) = delete;
  Flusher& operator=(const Flusher&) = delete;
  void request(std::weak_ptr<WriterCore> w) {
    {
      const std::lock_guard lock(mutex_);
      due_.push_back(std::move(w));
    }
    wake_.notify_all();
  }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || !due_.empty(); });
      if (stop_) return;
      std::vector<std::weak_ptr<WriterCore>> due;
      due.swap(due_);
      lock.unlock();
      for (auto& w : due) {
        if (auto core = w.lock()) {
          const std::lock_guard dds_lock(core->dds_mutex);
          if (core->held && core->dds->status().matched > 0) (void)core->send_held();
        }
      }
      lock.lock();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<std::weak_ptr<WriterCore>> due_;
  bool stop_ = false;
  std::thread thread_;  ///< last: started once the rest exists
};

/// The local endpoints of one topic.
struct TopicEntry {
  std::mutex mutex;
  std::vector<std::shared_ptr<LocalQueue>> readers;
  std::vector<std::shared_ptr<WriterCore>> writers;
};

class IntraParticipant;

class IntraWriter final : public detail::WriterBackend {
 public:
  IntraWriter(std::shared_ptr<IntraParticipant> p, std::shared_ptr<TopicEntry> topic,
              std::shared_ptr<Flusher> flusher, std::unique_ptr<detail::WriterBackend> dds,
              QosProfile qos, Ops ops)
      : participant_(std::move(p)),
        topic_(std::move(topic)),
        core_(std::make_shared<WriterCore>(std::move(dds), std::move(qos), ops)) {
    // A reader of another participant matched: the held samples go to it from the flusher.
    core_->dds->set_event_handler(
        [w = std::weak_ptr<WriterCore>(core_), flusher = std::move(flusher)](const Event& e) {
          auto core = w.lock();
          if (!core) return;
          if (e.kind == EventKind::kMatched && e.current > 0 && core->holds()) flusher->request(w);
          const std::lock_guard lock(core->event_mutex);
          if (core->user_events) core->user_events(e);
        });
    const std::lock_guard lock(topic_->mutex);
    topic_->writers.push_back(core_);
  }
  ~IntraWriter() override {
    core_->dds->set_event_handler({});
    const std::lock_guard lock(topic_->mutex);
    std::erase(topic_->writers, core_);
  }
  IntraWriter(const IntraWriter&) = delete;
  IntraWriter& operator=(const IntraWriter&) = delete;

  WriteResult write(const void* message) noexcept override {
    if (!core_->ops.valid(message)) return WriteResult::kInvalid;
    std::uint64_t seq = 0;
    try {
      const auto now = SteadyClock::now();
      Held h{core_->ops.copy(message),
             std::chrono::duration_cast<std::chrono::nanoseconds>(
                 std::chrono::system_clock::now().time_since_epoch())
                 .count(),
             core_->qos.lifespan ? std::optional(now + *core_->qos.lifespan) : std::nullopt,
             core_->ops.key(message), 0};
      std::vector<std::shared_ptr<LocalQueue>> readers;
      {
        // Under the topic's lock: a reader that comes now gets this sample either from the
        // history or from the push below, never both, never out of order.
        const std::lock_guard lock(topic_->mutex);
        {
          const std::lock_guard history_lock(core_->history_mutex);
          h.seq = seq = core_->next_seq++;
          if (core_->qos.durability == QosProfile::Durability::kTransientLocal) {
            core_->history.push(h);
          }
        }
        readers.reserve(topic_->readers.size());
        for (const auto& r : topic_->readers) {
          if (compatible(core_->qos, r->qos())) readers.push_back(r);
        }
      }
      for (const auto& r : readers) r->push(h);  // outside every lock: handlers may write
    } catch (const std::bad_alloc&) {
      return WriteResult::kError;
    }
    const std::lock_guard dds_lock(core_->dds_mutex);
    if (core_->dds->status().matched == 0 &&
        (core_->holds() || core_->qos.durability == QosProfile::Durability::kVolatile)) {
      // Nobody else reads it now: a volatile sample is for nobody; a keep-all one is kept.
      if (core_->holds()) {
        core_->held = true;
      } else {
        core_->sent = seq;
      }
      return WriteResult::kOk;
    }
    if (core_->held) return core_->send_held();       // the kept ones, this sample last
    if (seq <= core_->sent) return WriteResult::kOk;  // sent already, by another write's send_held
    const WriteResult r = core_->dds->write(message);
    if (r == WriteResult::kOk) core_->sent = seq;
    return r;
  }
  bool wait_for_acks(std::chrono::nanoseconds timeout) noexcept override {
    {
      const std::lock_guard dds_lock(core_->dds_mutex);
      if (core_->held && core_->dds->status().matched > 0 &&
          core_->send_held() != WriteResult::kOk) {
        return false;
      }
    }
    return core_->dds->wait_for_acks(timeout);  // local readers have every sample once written
  }
  [[nodiscard]] EndpointStatus status() const override {
    EndpointStatus s = core_->dds->status();
    const std::lock_guard lock(topic_->mutex);
    for (const auto& r : topic_->readers) s.matched += compatible(core_->qos, r->qos()) ? 1 : 0;
    return s;
  }
  void set_event_handler(EventHandler h) override {
    const std::lock_guard lock(core_->event_mutex);
    core_->user_events = std::move(h);
  }

 private:
  std::shared_ptr<IntraParticipant> participant_;
  std::shared_ptr<TopicEntry> topic_;
  std::shared_ptr<WriterCore> core_;
};

class IntraReader final : public detail::ReaderBackend {
 public:
  IntraReader(std::shared_ptr<IntraParticipant> p, std::shared_ptr<TopicEntry> topic,
              std::unique_ptr<detail::ReaderBackend> dds, QosProfile qos, Ops ops)
      : participant_(std::move(p)),
        topic_(std::move(topic)),
        dds_(std::move(dds)),
        queue_(std::make_shared<LocalQueue>(std::move(qos), ops)) {
    {
      // Registered and given the local writers' history in one step under the topic's lock (no
      // handler is set yet: nothing runs under it). Transient local: what they kept, as a DDS
      // writer sends its history to a reader that matched late.
      const std::lock_guard lock(topic_->mutex);
      if (queue_->qos().durability == QosProfile::Durability::kTransientLocal) {
        for (const auto& w : topic_->writers) {
          if (!compatible(w->qos, queue_->qos())) continue;
          const std::lock_guard history_lock(w->history_mutex);
          for (const Held& h : w->history.items()) queue_->push(h);
        }
      }
      topic_->readers.push_back(queue_);
    }
    try {
      dds_->set_data_handler([q = queue_.get()] { q->dds_data(); });
    } catch (...) {
      unregister();
      throw;
    }
  }
  ~IntraReader() override {
    dds_->set_data_handler({});
    queue_->set_handler({});
    unregister();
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
    for (const auto& w : topic_->writers) s.matched += compatible(w->qos, queue_->qos()) ? 1 : 0;
    return s;
  }

 private:
  void unregister() {
    const std::lock_guard lock(topic_->mutex);
    std::erase(topic_->readers, queue_);
  }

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
    return std::make_unique<IntraWriter>(self(), topic(spec.topic), flusher_, std::move(dds),
                                         std::move(qos), ops_for(spec.kind));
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
  std::shared_ptr<Flusher> flusher_ = std::make_shared<Flusher>();
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<TopicEntry>> topics_;
};

}  // namespace

std::shared_ptr<Participant> make_intra_process_participant(std::shared_ptr<Participant> dds) {
  return std::make_shared<IntraParticipant>(std::move(dds));
}

}  // namespace wmr::bus::internal
