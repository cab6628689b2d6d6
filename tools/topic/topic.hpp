#pragma once
/// @file The pure parts of wmr-topic (no DDS): naming a topic on the command line, grouping the
/// discovered endpoints by topic, choosing the reader profile that matches the writers, and the
/// interval statistics of `hz`.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/bus/participant.hpp"
#include "wmr/bus/topics.hpp"

namespace wmr::topic {

/// A topic of the topic table named "ROBOT/TOPIC" on the command line.
struct TopicArg {
  std::string robot;
  const bus::TopicInfo* info = nullptr;
  [[nodiscard]] std::string name() const { return robot + "/" + std::string(info->suffix); }
};

/// "mario/pose" → {mario, the pose row}.
/// @throws std::invalid_argument naming `text` and what is expected: ROBOT/TOPIC, a valid robot
///         name, a TOPIC of the topic table (all listed).
TopicArg parse_topic_arg(std::string_view text);

/// The topics of the table, "wheel_cmd, encoders, …".
std::string topic_suffixes();

/// One topic as `list` shows it.
struct TopicSummary {
  std::string name;
  std::vector<std::string> types;  ///< usually one; several = a type clash (never matched)
  /// The wmr topic table has this name (ROBOT/suffix) with this type.
  bool known = false;
  std::vector<bus::DiscoveredEndpoint> writers;
  std::vector<bus::DiscoveredEndpoint> readers;
};

/// The endpoints grouped by topic, sorted by name; only the topics of `robot` ("ROBOT/…") unless
/// it is empty.
std::vector<TopicSummary> summarize(const std::vector<bus::DiscoveredEndpoint>& endpoints,
                                    std::string_view robot);

/// The reader profile of `echo` for a topic whose writers are `writers` (DiscoveredEndpoint of
/// kind writer), as `ros2 topic echo` adapts its QoS: qos::kMonitorLatched (reliable, transient
/// local, keep last 1: the newest value at once, as a late joiner gets it) when every writer is
/// reliable and transient local (or more durable); else qos::kMonitor (best effort, volatile:
/// matches any writer, from the next sample on). No writer seen: by the topic table's profile
/// (`state` and `command` are transient local).
std::string_view echo_profile(const std::vector<bus::DiscoveredEndpoint>& writers,
                              const bus::TopicInfo& info);

/// The intervals between samples, over a window of the last `window` intervals and over the
/// whole run (`ros2 topic hz`).
class RateStats {
 public:
  explicit RateStats(std::size_t window) : window_(window) {}
  /// A sample arrived at `t_s` (seconds, monotonic).
  void add(double t_s);

  struct Report {
    std::size_t samples = 0;    ///< samples seen (all, not only the window's)
    std::size_t intervals = 0;  ///< intervals the figures are over
    double rate_hz = 0;         ///< 1 / mean interval (0 if no interval)
    double min_s = 0;
    double max_s = 0;
    double std_dev_s = 0;
  };
  /// Over the window.
  [[nodiscard]] Report window() const;
  /// Over every interval since the first sample.
  [[nodiscard]] Report total() const;

 private:
  std::size_t window_;
  std::deque<double> intervals_;
  std::size_t samples_ = 0;
  double last_ = 0;
  // Totals.
  double sum_ = 0;
  double sum_sq_ = 0;
  double min_ = 0;
  double max_ = 0;
  std::size_t count_ = 0;
};

/// "average rate: 20.000\n\tmin: 0.049s max: 0.051s std dev: 0.00050s window: 100", as ros2.
std::string format_report(const RateStats::Report& r);

}  // namespace wmr::topic
