#pragma once
/// @file Typed writer and reader of one topic. Vendor-neutral: they forward to the backend.

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "wmr/bus/participant.hpp"

namespace wmr::bus {

namespace detail {
template <class Backend>
bool wait_for_matched(const Backend& b, std::int32_t count, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (b.status().matched < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}
}  // namespace detail

/// Publishes T on one topic with one QoS profile.
template <Message T>
class Writer {
 public:
  /// @throws see Participant::create_writer.
  Writer(Participant& participant, std::string topic, std::string_view qos_profile)
      : topic_(std::move(topic)),
        impl_(participant.create_writer({T::kKind, topic_, std::string(qos_profile)})) {}

  /// Sends `message`. Thread-safe, does not throw. Allocation: none for types without sequences.
  WriteResult write(const T& message) noexcept { return impl_->write(&message); }

  /// Blocks until every matched reliable reader acknowledged every sample written so far (true),
  /// or `timeout` passed (false). Best-effort readers do not acknowledge: they do not count.
  bool wait_for_acks(std::chrono::nanoseconds timeout) noexcept {
    return impl_->wait_for_acks(timeout);
  }

  [[nodiscard]] EndpointStatus status() const { return impl_->status(); }
  [[nodiscard]] std::int32_t matched() const { return impl_->status().matched; }
  /// Polls until at least `count` readers matched; false on time-out.
  bool wait_for_match(std::int32_t count, std::chrono::milliseconds timeout) const {
    return detail::wait_for_matched(*impl_, count, timeout);
  }
  /// `handler` runs on a middleware thread for every status change (EventKind).
  void on_event(EventHandler handler) { impl_->set_event_handler(std::move(handler)); }
  [[nodiscard]] const std::string& topic() const noexcept { return topic_; }

 private:
  std::string topic_;
  std::unique_ptr<detail::WriterBackend> impl_;
};

/// Receives T from one topic with one QoS profile: poll with take()/wait(), or be called back
/// with on_data() — one or the other.
template <Message T>
class Reader {
 public:
  using DataHandler = std::function<void(const T&, const SampleInfo&)>;

  /// @throws see Participant::create_reader.
  Reader(Participant& participant, std::string topic, std::string_view qos_profile)
      : topic_(std::move(topic)),
        impl_(participant.create_reader({T::kKind, topic_, std::string(qos_profile)})) {}
  ~Reader() {
    if (impl_) impl_->set_data_handler({});
  }
  Reader(Reader&&) noexcept = default;
  Reader& operator=(Reader&&) noexcept = default;

  /// Takes the oldest sample into `out`; false if none. Does not throw.
  bool take(T& out, SampleInfo* info = nullptr) noexcept {
    SampleInfo dummy;
    return impl_->take(&out, info != nullptr ? *info : dummy);
  }
  std::optional<T> take() {
    T out{};
    if (!take(out)) return std::nullopt;
    return out;
  }
  /// Blocks until a sample may be available (true) or `timeout` passed (false).
  bool wait(std::chrono::nanoseconds timeout) noexcept { return impl_->wait(timeout); }

  /// Calls `handler` on a middleware thread for every sample, including those already received.
  /// Keep it short; an empty handler stops the calls.
  void on_data(DataHandler handler) {
    if (!handler) {
      impl_->set_data_handler({});
      return;
    }
    detail::ReaderBackend* impl = impl_.get();
    impl_->set_data_handler([impl, h = std::move(handler)] {
      T message{};
      SampleInfo info;
      while (impl->take(&message, info)) h(message, info);
    });
  }

  [[nodiscard]] EndpointStatus status() const { return impl_->status(); }
  [[nodiscard]] std::int32_t matched() const { return impl_->status().matched; }
  /// Polls until at least `count` writers matched; false on time-out.
  bool wait_for_match(std::int32_t count, std::chrono::milliseconds timeout) const {
    return detail::wait_for_matched(*impl_, count, timeout);
  }
  /// `handler` runs on a middleware thread for every status change (EventKind).
  void on_event(EventHandler handler) { impl_->set_event_handler(std::move(handler)); }
  [[nodiscard]] const std::string& topic() const noexcept { return topic_; }

 private:
  std::string topic_;
  std::unique_ptr<detail::ReaderBackend> impl_;
};

}  // namespace wmr::bus
