#pragma once
/// @file Serving several robots from one reader: a fleet's topics `<fleet>/<suffix>` carry one
/// instance per robot (the `robot` key), so a component reads each topic once and sorts the
/// samples by robot (docs/FLEET.md). A component started for one robot is a fleet of one: the
/// same code serves both.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/bus/endpoints.hpp"
#include "wmr/bus/messages.hpp"
#include "wmr/config/fleet_file.hpp"

namespace wmr::component {

/// Whether the encoder report of robot `i` (its index in the fleet, 0 for a robot alone) reached
/// the server in the period of `c` (Clock::unmeasured).
inline bool robot_measured(const bus::Clock& c, std::size_t i) {
  if (c.measured) return true;
  if (c.unmeasured.empty()) return false;
  for (const auto u : c.unmeasured) {
    if (u == i) return false;
  }
  return true;
}

/// Robot name → its index in the list a component serves.
class RobotIndex {
 public:
  explicit RobotIndex(const std::vector<std::string>& robots) {
    for (std::size_t i = 0; i < robots.size(); ++i) index_.emplace(robots[i], i);
  }
  [[nodiscard]] std::optional<std::size_t> find(std::string_view robot) const {
    const auto it = index_.find(robot);
    if (it == index_.end()) return std::nullopt;
    return it->second;
  }
  [[nodiscard]] std::size_t size() const { return index_.size(); }

 private:
  std::map<std::string, std::size_t, std::less<>> index_;
};

/// The samples of one reader, queued per robot in arrival order. A sample whose key is a robot
/// not served is dropped and counted (foreign()): another fleet's robot on a shared topic, or a
/// crafted key.
template <class T>
class KeyedInbox {
 public:
  KeyedInbox(bus::Reader<T>& reader, const RobotIndex& robots)
      : reader_(reader), robots_(robots), queues_(robots.size()) {}

  /// Moves what the reader holds into the robots' queues. True when something came.
  bool drain() {
    bool any = false;
    Item item;
    while (reader_.take(item.sample, &item.info)) {
      any = true;
      if (const auto i = robots_.find(item.sample.robot.view())) {
        queues_[*i].push_back(item);
      } else {
        if (foreign_++ == 0) first_foreign_ = std::string(item.sample.robot.view());
      }
    }
    return any;
  }

  /// The oldest sample of robot `i`; when its queue is empty, drains the reader first unless
  /// set_auto_drain(false) (the caller drains once for all robots).
  bool take(std::size_t i, T& out, bus::SampleInfo* info = nullptr) {
    if (queues_[i].empty() && auto_drain_) drain();
    if (queues_[i].empty()) return false;
    out = queues_[i].front().sample;
    if (info != nullptr) *info = queues_[i].front().info;
    queues_[i].pop_front();
    return true;
  }

  void set_auto_drain(bool on) { auto_drain_ = on; }

  /// Waits on the reader (a sample of any robot ends it).
  bool wait(std::chrono::nanoseconds timeout) { return reader_.wait(timeout); }
  [[nodiscard]] std::int32_t matched() const { return reader_.matched(); }
  [[nodiscard]] const std::string& topic() const { return reader_.topic(); }
  [[nodiscard]] std::size_t robots() const { return queues_.size(); }
  /// Samples dropped: their key is no robot served (the first such name: first_foreign()).
  [[nodiscard]] std::uint64_t foreign() const { return foreign_; }
  [[nodiscard]] const std::string& first_foreign() const { return first_foreign_; }

 private:
  struct Item {
    T sample;
    bus::SampleInfo info;
  };
  bus::Reader<T>& reader_;
  const RobotIndex& robots_;
  std::vector<std::deque<Item>> queues_;
  std::uint64_t foreign_ = 0;
  std::string first_foreign_;
  bool auto_drain_ = true;
};

/// One robot's view of a KeyedInbox, with the reader's calls (take, wait, matched, topic): the
/// code that serves one robot reads through it unchanged.
template <class T>
class RobotSource {
 public:
  RobotSource(KeyedInbox<T>& inbox, std::size_t robot) : inbox_(&inbox), robot_(robot) {}
  bool take(T& out, bus::SampleInfo* info = nullptr) { return inbox_->take(robot_, out, info); }
  bool wait(std::chrono::nanoseconds timeout) { return inbox_->wait(timeout); }
  [[nodiscard]] std::int32_t matched() const { return inbox_->matched(); }
  [[nodiscard]] const std::string& topic() const { return inbox_->topic(); }

 private:
  KeyedInbox<T>* inbox_;
  std::size_t robot_;
};

}  // namespace wmr::component
