#include "wmr/robot/robot_core.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "wmr/util/format.hpp"

namespace wmr::robot {

namespace {
void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("robot: ") + name + " = " + format_number(value) +
                                ": expected " + rule);
  }
}
}  // namespace

std::string_view to_string(CommandVerdict v) {
  switch (v) {
    case CommandVerdict::kAccepted:
      return "accepted";
    case CommandVerdict::kNonFinite:
      return "non_finite";
    case CommandVerdict::kOutOfRange:
      return "out_of_range";
    case CommandVerdict::kOutOfSequence:
      return "out_of_sequence";
    case CommandVerdict::kStale:
      return "stale";
  }
  return "unknown";
}

void CommandGuardConfig::validate() const {
  require(std::isfinite(max_wheel_speed_radps) && max_wheel_speed_radps > 0.0,
          "max_wheel_speed_radps", max_wheel_speed_radps, "a speed > 0 rad/s");
  require(watchdog_periods >= 1, "watchdog_periods", watchdog_periods, "at least 1 period");
}

void RobotCoreConfig::validate() const {
  require(std::isfinite(period_s) && period_s > 0.0, "period_s", period_s, "a period > 0 s");
  emulator.validate();
  const double ratio = period_s / emulator.inner_period_s;
  require(std::abs(ratio - std::round(ratio)) < 1e-9 && ratio >= 1.0, "period_s", period_s,
          "a whole multiple of the inner period T_c");
  if (uplink) uplink->validate();
  if (downlink) downlink->validate();
  guard.validate();
}

RobotCore::RobotCore(const RobotCoreConfig& config, const Pose2& initial_pose,
                     std::uint32_t first_period)
    : config_((config.validate(), config)),
      emulator_(config.emulator, initial_pose),
      first_period_(first_period),
      period_(first_period) {
  baseline_ = emulator_.sample();
  if (config_.uplink) uplink_.emplace(*config_.uplink);
  if (config_.downlink) downlink_.emplace(*config_.downlink);
  inner_ = std::lround(config_.period_s / config_.emulator.inner_period_s);
  last_command_s_ = time_s();  // the watchdog counts from the first period
}

RobotCore::Report RobotCore::begin_period() {
  Report r;
  r.period = period_;
  r.sample = emulator_.sample();
  const double t = time_s();
  r.delivered_at_s =
      uplink_ ? uplink_->transmit(t, config_.encoder_frame_bytes) : std::optional<double>(t);
  return r;
}

bool RobotCore::receive_command(std::uint32_t seq, const WheelSpeeds& wheels, double sent_at_s) {
  const std::optional<double> arrives =
      downlink_ ? downlink_->transmit(sent_at_s, config_.command_frame_bytes)
                : std::optional<double>(sent_at_s);
  if (arrives) in_flight_.push_back({*arrives, seq, wheels});
  return arrives.has_value();
}

CommandVerdict RobotCore::judge(std::uint32_t seq, const WheelSpeeds& w) const {
  if (!std::isfinite(w.right) || !std::isfinite(w.left)) return CommandVerdict::kNonFinite;
  const double max = config_.guard.max_wheel_speed_radps;
  if (std::abs(w.right) > max || std::abs(w.left) > max) return CommandVerdict::kOutOfRange;
  if (last_seq_ && seq <= *last_seq_) return CommandVerdict::kOutOfSequence;
  if (seq > period_ || period_ - seq > config_.guard.max_age_periods) return CommandVerdict::kStale;
  return CommandVerdict::kAccepted;
}

void RobotCore::end_period() {
  const double t = time_s();
  const double tc = config_.emulator.inner_period_s;
  const double watchdog_s = config_.guard.watchdog_periods * config_.period_s;
  bool stopped = false;
  for (long j = 0; j < inner_; ++j) {
    const double ti = t + static_cast<double>(j) * tc;
    while (!in_flight_.empty() && in_flight_.front().arrival_s <= ti + 1e-9) {
      const InFlight c = in_flight_.front();
      in_flight_.pop_front();
      switch (judge(c.seq, c.wheels)) {
        case CommandVerdict::kAccepted:
          emulator_.command(c.wheels);
          last_command_s_ = ti;
          last_seq_ = c.seq;
          ++counters_.accepted;
          break;
        case CommandVerdict::kNonFinite:
          ++counters_.non_finite;
          break;
        case CommandVerdict::kOutOfRange:
          ++counters_.out_of_range;
          break;
        case CommandVerdict::kOutOfSequence:
          ++counters_.out_of_sequence;
          break;
        case CommandVerdict::kStale:
          ++counters_.stale;
          break;
      }
    }
    if (ti - last_command_s_ >= watchdog_s - 1e-9) {
      emulator_.command({});
      stopped = true;
    }
    emulator_.step_inner();
  }
  if (stopped) ++counters_.watchdog_stops;
  ++period_;
}

std::uint64_t RobotCore::frames_lost() const {
  return (uplink_ ? uplink_->stats().frames_lost : 0) +
         (downlink_ ? downlink_->stats().frames_lost : 0);
}

}  // namespace wmr::robot
