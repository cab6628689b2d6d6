#include "wmr/robot/emulator_driver.hpp"

#include <cmath>

namespace wmr::robot {

std::string_view to_string(LinkState s) {
  return s == LinkState::kUp ? "up" : "down";
}

void EmulatorDriverConfig::validate() const {
  board.validate();
  if (uplink) uplink->validate();
  if (downlink) downlink->validate();
}

EmulatorDriver::EmulatorDriver(const EmulatorDriverConfig& config, const Pose2& initial_pose)
    : config_((config.validate(), config)), board_(config.board, initial_pose) {
  baseline_ = board_.latch();
  if (config_.uplink) uplink_.emplace(*config_.uplink);
  if (config_.downlink) downlink_.emplace(*config_.downlink);
}

std::optional<DriverReport> EmulatorDriver::read(std::uint32_t period, double t_s) {
  (void)period;
  period_start_s_ = t_s;
  DriverReport r;
  r.sample = board_.latch();
  const std::optional<double> arrives =
      uplink_ ? uplink_->transmit(t_s, config_.encoder_frame_bytes) : std::optional<double>(t_s);
  if (!arrives) return std::nullopt;
  ++counters_.frames_rx;
  counters_.bytes_rx += config_.encoder_frame_bytes;
  r.delivered_at_s = *arrives;
  return r;
}

void EmulatorDriver::send(const WheelSpeeds& wheels, double t_s) {
  ++counters_.frames_tx;
  counters_.bytes_tx += config_.command_frame_bytes;
  const std::optional<double> arrives = downlink_
                                            ? downlink_->transmit(t_s, config_.command_frame_bytes)
                                            : std::optional<double>(t_s);
  if (arrives) in_flight_.push_back({*arrives, wheels});
}

void EmulatorDriver::flush_waiting(double t_s) {
  if (!waiting_ || !downlink_) return;
  const double free_at = downlink_->busy_until_s();
  if (free_at > t_s + 1e-12) return;
  const Waiting w = *waiting_;
  waiting_.reset();
  send(w.wheels, std::max(w.handed_s, free_at));
}

void EmulatorDriver::write(const WheelSpeeds& wheels, double t_s) {
  flush_waiting(t_s);
  if (downlink_ && downlink_->busy_until_s() > t_s + 1e-12) {
    // The modem is still sending the previous frame: this one waits, replacing a waiting one.
    if (waiting_) ++counters_.superseded;
    waiting_ = Waiting{t_s, wheels};
    return;
  }
  send(wheels, t_s);
}

void EmulatorDriver::finish_period(double t_end_s) {
  const double tc = config_.board.emulator.inner_period_s;
  const long inner = std::lround((t_end_s - period_start_s_) / tc);
  for (long j = 0; j < inner; ++j) {
    const double ti = period_start_s_ + static_cast<double>(j) * tc;
    flush_waiting(ti);
    while (!in_flight_.empty() && in_flight_.front().arrival_s <= ti + 1e-9) {
      board_.command(in_flight_.front().wheels);
      in_flight_.pop_front();
    }
    board_.step_inner();
  }
  period_start_s_ = t_end_s;
}

LinkStatus EmulatorDriver::status() const {
  LinkStatus s;
  s.counters = counters_;
  s.counters.frames_lost = (uplink_ ? uplink_->stats().frames_lost : 0) +
                           (downlink_ ? downlink_->stats().frames_lost : 0);
  return s;
}

}  // namespace wmr::robot
