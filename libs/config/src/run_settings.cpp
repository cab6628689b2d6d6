#include "wmr/config/run_settings.hpp"

#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

#include "wmr/util/format.hpp"

namespace wmr::config {

namespace {

using sim::RunConfig;
using Setter = std::function<void(RunConfig&, double)>;

/// Bursty loss on both links (Gilbert–Elliott, every frame lost in the bad state): sets one of
/// its two per-frame transition chances.
void set_burst(RunConfig& c, double link::RadioLinkConfig::*field, double v) {
  for (auto* l : {&c.uplink, &c.downlink}) {
    if (!*l) continue;
    (*l)->loss = link::LossModel::kGilbertElliott;
    (**l).*field = v;
    (*l)->loss_in_good = 0.0;
    (*l)->loss_in_bad = 1.0;
  }
}

bool as_bool(double v) {
  return v != 0.0;
}

/// Every run-configuration value settable with --set key=value (units in the names).
const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"period_s", [](RunConfig& c, double v) { c.period_s = v; }},
      {"v_max_mps", [](RunConfig& c, double v) { c.command_path.limits.v_max_mps = v; }},
      {"omega_max_radps",
       [](RunConfig& c, double v) { c.command_path.limits.omega_max_radps = v; }},
      {"filter_tau_s", [](RunConfig& c, double v) { c.command_path.filter_tau_s = v; }},
      {"watchdog_periods",
       [](RunConfig& c, double v) {
         // Checked before the conversion: a double beyond int's range is undefined behaviour
         // (found by fuzz_run_settings: watchdog_periods=6.7e107).
         if (!(v >= 1.0 && v <= 1000.0 && v == std::floor(v))) {
           throw std::invalid_argument("--set watchdog_periods = " + format_number(v) +
                                       ": expected an integer 1..1000 periods");
         }
         c.watchdog_periods = static_cast<int>(v);
       }},
      // Robot-side wheel limits (robot::WheelLimiter; 0: no limit).
      {"wheel_limits.max_accel_radps2",
       [](RunConfig& c, double v) { c.wheel_limits.max_accel_radps2 = v; }},
      {"wheel_limits.max_jerk_radps3",
       [](RunConfig& c, double v) { c.wheel_limits.max_jerk_radps3 = v; }},
      {"radio",
       [](RunConfig& c, double v) {
         if (!as_bool(v)) {
           c.uplink.reset();
           c.downlink.reset();
         } else if (!c.uplink) {
           c.uplink.emplace();
           c.downlink.emplace();
         }
       }},
      {"radio.extra_latency_s",
       [](RunConfig& c, double v) {
         if (c.uplink) c.uplink->extra_latency_s = c.downlink->extra_latency_s = v;
       }},
      {"radio.p_loss",
       [](RunConfig& c, double v) {
         if (c.uplink) {
           c.uplink->loss = c.downlink->loss = link::LossModel::kIid;
           c.uplink->p_loss = c.downlink->p_loss = v;
         }
       }},
      // Bursty loss (Gilbert–Elliott, every frame lost in the bad state): per-frame chances to
      // enter and to leave a burst (mean loss p_gb / (p_gb + p_bg), mean burst 1 / p_bg frames).
      {"radio.p_good_to_bad",
       [](RunConfig& c, double v) { set_burst(c, &link::RadioLinkConfig::p_good_to_bad, v); }},
      {"radio.p_bad_to_good",
       [](RunConfig& c, double v) { set_burst(c, &link::RadioLinkConfig::p_bad_to_good, v); }},
      {"radio.bit_rate_bps",
       [](RunConfig& c, double v) {
         if (c.uplink) c.uplink->bit_rate_bps = c.downlink->bit_rate_bps = v;
       }},
      {"robot.wheel_radius_right_m",
       [](RunConfig& c, double v) { c.robot.geometry.wheel_radius_right_m = v; }},
      {"robot.wheel_radius_left_m",
       [](RunConfig& c, double v) { c.robot.geometry.wheel_radius_left_m = v; }},
      {"robot.axle_length_m", [](RunConfig& c, double v) { c.robot.geometry.axle_length_m = v; }},
      // What the server believes (odometry and the (4.1) mapping): set from a calibration.
      {"model.wheel_radius_right_m",
       [](RunConfig& c, double v) {
         c.odometry.geometry.wheel_radius_right_m = c.command_path.geometry.wheel_radius_right_m =
             v;
       }},
      {"model.wheel_radius_left_m",
       [](RunConfig& c, double v) {
         c.odometry.geometry.wheel_radius_left_m = c.command_path.geometry.wheel_radius_left_m = v;
       }},
      {"model.axle_length_m",
       [](RunConfig& c, double v) {
         c.odometry.geometry.axle_length_m = c.command_path.geometry.axle_length_m = v;
       }},
      {"robot.slip", [](RunConfig& c, double v) { c.robot.nonideal.slip = as_bool(v); }},
      {"robot.slip_ratio", [](RunConfig& c, double v) { c.robot.nonideal.slip_ratio = v; }},
      {"robot.backlash", [](RunConfig& c, double v) { c.robot.nonideal.backlash = as_bool(v); }},
      {"robot.backlash_rad", [](RunConfig& c, double v) { c.robot.nonideal.backlash_rad = v; }},
      {"robot.dead_zone", [](RunConfig& c, double v) { c.robot.nonideal.dead_zone = as_bool(v); }},
      {"robot.dead_zone_pwm", [](RunConfig& c, double v) { c.robot.nonideal.dead_zone_pwm = v; }},
      {"robot.encoder_noise",
       [](RunConfig& c, double v) { c.robot.nonideal.encoder_noise = as_bool(v); }},
      {"robot.encoder_noise_ticks",
       [](RunConfig& c, double v) { c.robot.nonideal.encoder_noise_ticks = v; }},
  };
  return table;
}

}  // namespace

std::pair<std::string, double> parse_assignment(const std::string& text,
                                                const std::string& option) {
  const auto eq = text.find('=');
  double value = 0.0;
  const char* first = eq == std::string::npos ? nullptr : text.data() + eq + 1;
  const char* last = text.data() + text.size();
  if (eq == std::string::npos || eq == 0 || std::from_chars(first, last, value).ptr != last ||
      first == last) {
    throw std::invalid_argument(option + " '" + text +
                                "': expected name=value with a number, e.g. zeta=0.7");
  }
  return {text.substr(0, eq), value};
}

void apply_run_setting(RunConfig& c, const std::string& key, double value) {
  const auto& t = setters();
  const auto it = t.find(key);
  if (it == t.end()) {
    std::string keys;
    for (const auto& [k, _] : t) keys += (keys.empty() ? "" : ", ") + k;
    throw std::invalid_argument("--set: unknown key '" + key + "'; expected one of: " + keys);
  }
  it->second(c, value);
}

std::vector<std::string> run_setting_keys() {
  std::vector<std::string> keys;
  for (const auto& [k, _] : setters()) keys.push_back(k);
  return keys;
}

sim::RunConfig build_run_config(const std::string& profile, std::uint64_t seed,
                                const std::vector<std::string>& sets) {
  sim::RunConfig c = sim::make_run_config(profile, seed);
  for (const auto& s : sets) {
    const auto [k, v] = parse_assignment(s, "--set");
    apply_run_setting(c, k, v);
  }
  c.validate();
  return c;
}

}  // namespace wmr::config
