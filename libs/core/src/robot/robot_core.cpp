#include "wmr/robot/robot_core.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "wmr/robot/emulator_driver.hpp"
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
    case CommandVerdict::kEstopped:
      return "estopped";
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
  require(std::isfinite(board_watchdog_s) && board_watchdog_s >= 0.0, "board_watchdog_s",
          board_watchdog_s, "a time >= 0 s (0: no board watchdog)");
  guard.validate();
  limiter.validate();
}

namespace {
EmulatorDriverConfig emulator_driver_config(const RobotCoreConfig& c) {
  EmulatorDriverConfig d;
  d.board.emulator = c.emulator;
  d.board.watchdog_s = c.board_watchdog_s;
  d.uplink = c.uplink;
  d.downlink = c.downlink;
  d.encoder_frame_bytes = c.encoder_frame_bytes;
  d.command_frame_bytes = c.command_frame_bytes;
  return d;
}
}  // namespace

RobotCore::RobotCore(const RobotCoreConfig& config, const Pose2& initial_pose,
                     std::uint32_t first_period)
    : RobotCore(std::make_unique<EmulatorDriver>(
                    emulator_driver_config((config.validate(), config)), initial_pose),
                config, first_period) {}

RobotCore::RobotCore(std::unique_ptr<WheelDriver> driver, const RobotCoreConfig& config,
                     std::uint32_t first_period)
    : config_((config.validate(), config)),
      driver_(std::move(driver)),
      limiter_(config_.limiter, config_.period_s),
      first_period_(first_period),
      period_(first_period),
      last_accepted_period_(first_period) {  // the watchdog counts from the first period
  if (!driver_) throw std::invalid_argument("robot: no wheel driver");
  if (const auto* e = dynamic_cast<const EmulatorDriver*>(driver_.get())) baseline_ = e->baseline();
}

const Emulator& RobotCore::emulator() const {
  const Emulator* e = driver_->emulator();
  if (e == nullptr) {
    throw std::logic_error("robot: the " + std::string(driver_->name()) +
                           " driver has no emulator (real hardware has no ground truth)");
  }
  return *e;
}

RobotCore::Report RobotCore::begin_period(std::optional<double> now_s) {
  Report r;
  r.period = period_;
  commanded_ = false;
  const double t = now_s.value_or(time_s());
  hand_over_s_ = t;
  if (auto d = driver_->read(period_, t)) {
    if (last_report_) {
      // The boards' clock: this report is n periods after the previous one.
      constexpr long kMaxCatchUp = 40;  // 2 s at 20 Hz: more is a jump of the boards' clock
      const long n = std::lround((d->sample.stamp_s - last_report_->stamp_s) / config_.period_s);
      const long ahead = static_cast<long>(last_report_->period) + n - static_cast<long>(period_);
      if (ahead > 0 && ahead <= kMaxCatchUp) {
        period_ += static_cast<std::uint32_t>(ahead);
        skipped_ += static_cast<std::uint64_t>(ahead);
        r.period = period_;
      }
    }
    last_report_ = LastReport{period_, d->sample.stamp_s};
    r.sample = d->sample;
    r.delivered_at_s = d->delivered_at_s;
    hand_over_s_ = d->delivered_at_s;
  }
  return r;
}

CommandVerdict RobotCore::receive_command(std::uint32_t seq, const WheelSpeeds& wheels,
                                          double sent_at_s) {
  const CommandVerdict v = judge(seq, wheels);
  switch (v) {
    case CommandVerdict::kAccepted:
      last_seq_ = seq;
      last_accepted_period_ = period_;
      held_ = wheels;
      commanded_ = true;
      ++counters_.accepted;
      hand_to_driver(wheels, sent_at_s);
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
    case CommandVerdict::kEstopped:
      ++counters_.estopped;
      break;
  }
  return v;
}

CommandVerdict RobotCore::judge(std::uint32_t seq, const WheelSpeeds& w) const {
  if (estop_) return CommandVerdict::kEstopped;  // before the guard: nothing else counts
  if (!std::isfinite(w.right) || !std::isfinite(w.left)) return CommandVerdict::kNonFinite;
  const double max = config_.guard.max_wheel_speed_radps;
  if (std::abs(w.right) > max || std::abs(w.left) > max) return CommandVerdict::kOutOfRange;
  if (last_seq_ && seq <= *last_seq_) return CommandVerdict::kOutOfSequence;
  if (seq > period_ || period_ - seq > config_.guard.max_age_periods) return CommandVerdict::kStale;
  return CommandVerdict::kAccepted;
}

void RobotCore::set_emergency_stop(bool engaged) {
  if (engaged == estop_.has_value()) return;
  if (engaged) {
    estop_ = period_;
  } else {
    estop_.reset();
    last_accepted_period_ = period_;  // the watchdog counts from the release
  }
  held_ = {};
  limiter_.reset();
}

void RobotCore::hand_to_driver(const WheelSpeeds& wheels, double at_s) {
  const WheelSpeeds out = limiter_.apply(wheels);
  if (limiter_.acted()) ++counters_.limited;
  driver_->write(out, at_s);
}

void RobotCore::end_period(std::optional<double> now_s) {
  watchdog_stopped_ = false;
  const double at = now_s.value_or(hand_over_s_);
  if (estop_) {
    // The emergency stop: zero, past the limiter (a stop is never rate-limited).
    driver_->write({}, at);
  } else if (!commanded_) {
    if (period_ - last_accepted_period_ >=
        static_cast<std::uint32_t>(config_.guard.watchdog_periods)) {
      held_ = {};
      watchdog_stopped_ = true;
      ++counters_.watchdog_stops;
      limiter_.reset();
      driver_->write(held_, at);
    } else {
      hand_to_driver(held_, at);
    }
  }
  ++period_;
  driver_->finish_period(now_s.value_or(time_s()));
}

std::uint64_t RobotCore::frames_lost() const {
  return driver_->status().counters.frames_lost;
}

}  // namespace wmr::robot
