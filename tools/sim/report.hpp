#pragma once
// Reporting of runs for the command-line tools: JSON objects, readable tables, CSV time series.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wmr/sim/runner.hpp"

namespace wmr::report {

/// The run's metrics as one JSON object: scenario, law, profile, duration_s, mean_ep_m, max_ep_m,
/// settle_s, inversions, path_m, sat_v_s, sat_w_s, final {x, y, theta}, odometry_error_m, ...,
/// guard {accepted, refused, non_finite, out_of_range, out_of_sequence, stale, watchdog_stops}.
nlohmann::json to_json(const sim::RunResult& r);

/// Commands the robot's guard refused (every kind).
std::uint64_t refused(const robot::GuardCounters& g);
/// "the robot refused N of M commands (stale ..., ...); its watchdog stopped the wheels in W
/// periods", or "" when it refused nothing and never stopped the wheels.
std::string guard_warning(const robot::GuardCounters& g);

/// A fixed-width table, one row per run (with the guard's refusals and watchdog stops; a run
/// with refusals gets a line saying how many and of which kind).
std::string table(const std::vector<sim::RunResult>& runs);

/// Writes the time series of `r` to `path` as CSV (one row per control period).
/// @throws std::runtime_error naming the path if it cannot be written.
void write_csv(const sim::RunResult& r, const std::filesystem::path& path);

}  // namespace wmr::report
