#include "topic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "wmr/bus/messages.hpp"

namespace wmr::topic {

std::string topic_suffixes() {
  std::string out;
  for (const auto& t : bus::kTopicTable) out += (out.empty() ? "" : ", ") + std::string(t.suffix);
  return out;
}

TopicArg parse_topic_arg(std::string_view text) {
  const auto slash = text.find('/');
  const std::string quoted = "'" + std::string(text) + "'";
  if (slash == std::string_view::npos) {
    throw std::invalid_argument("topic " + quoted + ": expected ROBOT/TOPIC (e.g. mario/pose), " +
                                "TOPIC one of: " + topic_suffixes());
  }
  TopicArg a;
  a.robot = std::string(text.substr(0, slash));
  const std::string_view suffix = text.substr(slash + 1);
  if (!bus::is_valid_robot_name(a.robot)) {
    throw std::invalid_argument("robot name '" + a.robot + "' in " + quoted +
                                ": expected 1-32 characters of [A-Za-z0-9_], starting with a "
                                "letter");
  }
  a.info = bus::find_topic(suffix);
  if (a.info == nullptr) {
    throw std::invalid_argument("unknown topic '" + std::string(suffix) + "' in " + quoted +
                                ": expected one of: " + topic_suffixes());
  }
  return a;
}

namespace {
bool is_known(const std::string& name, const std::string& type) {
  const auto slash = name.find('/');
  if (slash == std::string::npos || !bus::is_valid_robot_name(name.substr(0, slash))) return false;
  const auto* info = bus::find_topic(std::string_view(name).substr(slash + 1));
  return info != nullptr && bus::type_name(info->kind) == type;
}
}  // namespace

std::vector<TopicSummary> summarize(const std::vector<bus::DiscoveredEndpoint>& endpoints,
                                    std::string_view robot) {
  std::map<std::string, TopicSummary> by_name;
  const std::string prefix = robot.empty() ? "" : std::string(robot) + "/";
  for (const auto& e : endpoints) {
    if (!prefix.empty() && e.topic.rfind(prefix, 0) != 0) continue;
    auto& s = by_name[e.topic];
    s.name = e.topic;
    if (std::find(s.types.begin(), s.types.end(), e.type) == s.types.end()) {
      s.types.push_back(e.type);
    }
    (e.kind == bus::DiscoveredEndpoint::Kind::kWriter ? s.writers : s.readers).push_back(e);
  }
  std::vector<TopicSummary> out;
  for (auto& [name, s] : by_name) {
    std::sort(s.types.begin(), s.types.end());
    s.known = s.types.size() == 1 && is_known(s.name, s.types.front());
    out.push_back(std::move(s));
  }
  return out;
}

std::string_view echo_profile(const std::vector<bus::DiscoveredEndpoint>& writers,
                              const bus::TopicInfo& info) {
  if (writers.empty()) return bus::monitor_profile(info);
  const bool all_latched =
      std::all_of(writers.begin(), writers.end(), [](const bus::DiscoveredEndpoint& w) {
        return w.reliability == "reliable" && w.durability != "volatile" && !w.durability.empty();
      });
  return all_latched ? bus::qos::kMonitorLatched : bus::qos::kMonitor;
}

void RateStats::add(double t_s) {
  if (samples_++ == 0) {
    last_ = t_s;
    return;
  }
  const double dt = t_s - last_;
  last_ = t_s;
  intervals_.push_back(dt);
  if (intervals_.size() > window_) intervals_.pop_front();
  sum_ += dt;
  sum_sq_ += dt * dt;
  min_ = count_ == 0 ? dt : std::min(min_, dt);
  max_ = count_ == 0 ? dt : std::max(max_, dt);
  ++count_;
}

namespace {
RateStats::Report from_sums(std::size_t samples, std::size_t n, double sum, double sum_sq,
                            double mn, double mx) {
  RateStats::Report r;
  r.samples = samples;
  r.intervals = n;
  if (n == 0) return r;
  const double mean = sum / static_cast<double>(n);
  r.rate_hz = mean > 0 ? 1.0 / mean : 0;
  r.min_s = mn;
  r.max_s = mx;
  r.std_dev_s = std::sqrt(std::max(0.0, sum_sq / static_cast<double>(n) - mean * mean));
  return r;
}
}  // namespace

RateStats::Report RateStats::window() const {
  double sum = 0;
  double sum_sq = 0;
  double mn = intervals_.empty() ? 0 : intervals_.front();
  double mx = mn;
  for (const double dt : intervals_) {
    sum += dt;
    sum_sq += dt * dt;
    mn = std::min(mn, dt);
    mx = std::max(mx, dt);
  }
  return from_sums(samples_, intervals_.size(), sum, sum_sq, mn, mx);
}

RateStats::Report RateStats::total() const {
  return from_sums(samples_, count_, sum_, sum_sq_, min_, max_);
}

std::string format_report(const RateStats::Report& r) {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu", r.rate_hz,
                r.min_s, r.max_s, r.std_dev_s, r.intervals + 1);
  return buf;
}

}  // namespace wmr::topic
