#include "wmr/robot/wheel_board.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "wmr/util/format.hpp"

namespace wmr::robot {

void WheelBoardConfig::validate() const {
  emulator.validate();
  if (!std::isfinite(watchdog_s) || watchdog_s < 0.0) {
    throw std::invalid_argument("board watchdog_s = " + format_number(watchdog_s) +
                                ": expected a time >= 0 s (0: no watchdog)");
  }
}

WheelBoard::WheelBoard(const WheelBoardConfig& config, const Pose2& initial_pose)
    : config_((config.validate(), config)), emulator_(config.emulator, initial_pose) {
  watchdog_cycles_ = static_cast<std::uint64_t>(
      std::llround(config_.watchdog_s / config_.emulator.inner_period_s));
  if (config_.watchdog_s > 0.0 && watchdog_cycles_ == 0) watchdog_cycles_ = 1;
}

void WheelBoard::command(const WheelSpeeds& wheels) noexcept {
  emulator_.command(wheels);
  last_command_cycle_ = cycles_;
  watchdog_stopped_ = false;
  ++counters_.commands;
}

void WheelBoard::command(const link::CommandFrame& frame) noexcept {
  command(WheelSpeeds{level_speed(config_.emulator, frame.level_right),
                      level_speed(config_.emulator, frame.level_left)});
}

void WheelBoard::step_inner() noexcept {
  if (watchdog_cycles_ != 0 && !watchdog_stopped_ &&
      cycles_ - last_command_cycle_ >= watchdog_cycles_) {
    if (emulator_.quantised_command() != WheelSpeeds{}) ++counters_.watchdog_trips;  // running
    emulator_.command({});
    watchdog_stopped_ = true;
  }
  emulator_.step_inner();
  ++cycles_;
}

EncoderSample WheelBoard::latch() noexcept {
  ++counters_.reports;
  return emulator_.sample();
}

link::EncoderFrame WheelBoard::latch_frame() noexcept {
  const EncoderSample s = latch();
  link::EncoderFrame f;
  f.seq = frame_seq_++;
  f.ticks_right = s.ticks_right;
  f.ticks_left = s.ticks_left;
  f.cycle = static_cast<std::uint8_t>(cycles_ & 0xFFU);
  return f;
}

double WheelBoard::time_s() const {
  return emulator_.time_s();
}

}  // namespace wmr::robot
