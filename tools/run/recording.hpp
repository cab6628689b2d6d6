#pragma once
/// @file Reading a recording of wmr-recorder (docs/TELEMETRY.md) back into the runner's trace,
/// so that a distributed run is reported exactly as `wmr sim` reports its own:
///   truth      = ground_truth{k}
///   estimate   = pose{k}, or the newest pose before k when period k was not measured (its
///                encoder report was lost on the emulated radio)
///   law, scaled, sent, reference = control_state{k}, as the controller published them: the law's
///                output (nominal command, status, errors, ξ, phase), σ and its saturation flags,
///                the σ-scaled and the sent command, the reference the law was given; for a track
///                step the planner's reference{j} (j ≤ k) with that pose — none: an error (the
///                planner and the controller disagree). Nothing is recomputed.
///   step       = the task message whose start_period ≤ k, up to its task_status's period e
/// Periods after the last step's end are ignored (the robot may have begun one more).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wmr/sim/runner.hpp"

namespace wmr::run {

/// What a recording gives besides the trace.
struct Rebuilt {
  sim::RunResult result;
  std::vector<std::string> warnings;  ///< missing samples, duplicated periods, ...
};

/// Rebuilds the RunResult of the recording `file` of a run of `plan` under `config` for `robot`.
/// metrics = sim::compute_metrics; frames_lost = the unmeasured periods (uplink losses; the
/// downlink's are not on the bus).
/// `strict` (lockstep, where every per-period topic is reliable keep-all, so nothing is lost):
/// every sample of every period of every step must be in the recording. Otherwise (real time,
/// where the first periods may pass before every process listens and the recorder may lag) a
/// period without its ground truth or reference is left out and a missing pose, clock or
/// control_state is taken from the previous sample; `warnings` counts them.
/// `truth`: where the truth columns come from when the robot had no emulator (a real driver
/// publishes no ground_truth): `by_period` (wmr-board's trace of a lockstep run), or, with
/// `estimate`, the odometry's pose (said in `warnings`). Default: the recorded ground_truth.
/// @throws std::runtime_error when the recording, a topic or (strict) a sample is missing.
struct TruthSource {
  std::optional<std::map<std::uint64_t, Pose2>> by_period;
  bool estimate = false;
};
/// Whose samples: `robot` (the key) on the topics `<prefix>/...` — a fleet's name and the robot's
/// index in it (docs/FLEET.md), or the robot's own name and 0.
struct RobotOf {
  std::string robot;
  std::string prefix;
  std::size_t index = 0;
};
Rebuilt rebuild(const std::filesystem::path& file, const RobotOf& who, const task::Plan& plan,
                const sim::RunConfig& config, bool strict = true, const TruthSource& truth = {});

}  // namespace wmr::run
