#pragma once
/// @file The one interface every control law of the paper implements.
///
/// A law is pure: it knows nothing of DDS, clocks or files. It is configured once (its Params
/// validated by the constructor, which throws), reset at the start of every task (which may throw
/// when the task itself is infeasible for the law, e.g. a forbidden ξ(0)), and then stepped once
/// per control period. step() does not allocate and does not throw: bad input gives a status and a
/// zero command, the safe action.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "wmr/kinematics/types.hpp"
#include "wmr/trajectory/reference.hpp"

namespace wmr::control {

/// What a law is for: following a trajectory (Sec. 5) or reaching a posture (Sec. 6).
enum class LawKind : std::uint8_t { kTracking, kPosture };

/// Outcome of one step.
enum class LawStatus : std::uint8_t {
  kOk = 0,
  kInvalidInput,  ///< a non-finite pose, reference, t, dt or elapsed_s; or dt, elapsed_s <= 0
  kNotReset,      ///< step() before reset()
  kSingular,      ///< the law met its singularity (e.g. ξ = 0 in (5.15)); command is zero
};

std::string_view to_string(LawStatus s);
std::string_view to_string(LawKind k);

/// The input of one step.
struct LawInput {
  double t = 0.0;   ///< s since the law was reset (task time)
  double dt = 0.0;  ///< s, control period: the planned hold of this command (> 0)
  /// s since the law's previous step, i.e. how long its previous command was really held (> 0),
  /// several periods after lost reports; none: one dt. Laws with a state (ξ, x_d) advance it over
  /// this time (task::elapsed_since computes it for the runner and the controller process).
  std::optional<double> elapsed_s;
  Pose2 pose;                 ///< estimated posture (odometry), world frame
  Twist2 velocity;            ///< estimated (v, ω) from odometry; used by laws that ask for it
  ReferenceSample reference;  ///< tracking: q_d(t) and feedforward; posture: the goal posture
};

/// A law's internals, for telemetry: what it sees and what it keeps.
struct LawInternals {
  std::array<double, 3> error{};  ///< law-specific errors (documented per law), e.g. e of (5.5)
  double xi = 0.0;                ///< compensator state ξ (m/s) of (5.15), 0 for laws without one
  std::uint32_t phase = 0;        ///< law-specific phase (sampling interval h, reset count, ...)
};

/// The output of one step: the nominal command before the common command path.
struct LawOutput {
  Twist2 command;  ///< nominal (v, ω)
  LawStatus status = LawStatus::kOk;
  LawInternals internals;
};

/// What a law is given at the start of a task.
struct LawStart {
  Pose2 pose;                 ///< initial estimated posture
  ReferenceSample reference;  ///< initial reference (tracking) or goal (posture)
  std::optional<double> xi0;  ///< ξ(0) in m/s for laws with a compensator; none = the law's rule
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;

  /// Registry name, e.g. "nonlinear".
  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] virtual LawKind kind() const = 0;

  /// Starts a task: clears all internal state and initialises it from `start`.
  /// Calling it twice in a row is harmless.
  /// @throws std::invalid_argument when the task is infeasible for this law (the message names the
  ///         value and the rule, e.g. the forbidden ξ(0) of (6.15)).
  virtual void reset(const LawStart& start) = 0;

  /// One control step. Never throws, never allocates.
  [[nodiscard]] virtual LawOutput step(const LawInput& in) noexcept = 0;
};

/// True when every number of `in` is finite and dt > 0 (and elapsed_s, if given, > 0).
bool valid_input(const LawInput& in) noexcept;

/// The output a law returns for input it refuses: zero command with `status`.
inline LawOutput refused(LawStatus status) noexcept {
  LawOutput out;
  out.status = status;
  return out;
}

}  // namespace wmr::control
