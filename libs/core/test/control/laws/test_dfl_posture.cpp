// Posture stabilisation by dynamic feedback linearisation against Theorem 6.4 and Sec. 6.4.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "support/closed_loop.hpp"
#include "wmr/control/laws/dfl_posture.hpp"
#include "wmr/kinematics/unicycle.hpp"

namespace wmr::control {
namespace {

constexpr double kVMax = 0.3;  // v_max, the paper's |ξ(0)|

ReferenceSample origin(double /*t*/) {
  return goal_reference({});
}

/// The message of the invalid_argument thrown by `f`, or "" if none is thrown.
template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

void expect_contains(const std::string& msg, const std::string& part) {
  EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
}

std::string reset_message(const Pose2& q0, std::optional<double> xi0,
                          const DflPostureParams& p = {}) {
  DflPosture law(p);
  return message_of([&] { law.reset({q0, origin(0.0), xi0}); });
}

struct Parking {
  double settle_s = -1.0;
  int inversions = 0;
  bool x_kept_its_sign = true;
  double max_late_omega = 0.0;  ///< max |ω| over the last 10 s
  Pose2 last;
};

Parking park(const Pose2& q0, std::optional<double> xi0 = std::nullopt,
             const DflPostureParams& p = {}, double duration = 30.0) {
  DflPosture law(p);
  Parking r;
  test::InversionCounter inversions;
  r.last = test::run_closed_loop(
      law, origin, q0, 0.05, duration,
      [&](const test::LoopSample& s) {
        EXPECT_EQ(s.output.status, LawStatus::kOk);
        inversions.add(s.output.command.v);
        if (s.pose.x * q0.x < 0.0) r.x_kept_its_sign = false;
        if (s.t >= duration - 10.0) {
          r.max_late_omega = std::max(r.max_late_omega, std::abs(s.output.command.omega));
        }
        const bool in = test::within_terminal_bounds(s.pose);
        if (in && r.settle_s < 0.0) r.settle_s = s.t;
        if (!in) r.settle_s = -1.0;
        return true;
      },
      xi0);
  r.inversions = inversions.count();
  return r;
}

TEST(DflPosture, EveryStartOfAGridParksWithoutMotionInversion) {
  double worst_settle = 0.0;
  int runs = 0;
  for (double x : {-1.5, -0.6, 0.6, 1.5}) {
    for (double y : {-1.2, -0.4, 0.4, 1.2}) {
      for (double th : {-2.6, -1.3, 0.0, 1.3, 2.6}) {
        const Parking r = park({x, y, th});
        EXPECT_GE(r.settle_s, 0.0) << "never settled from " << x << ", " << y << ", " << th;
        EXPECT_EQ(r.inversions, 0) << "from " << x << ", " << y << ", " << th;
        EXPECT_TRUE(r.x_kept_its_sign) << "left its region, from " << x << ", " << y << ", " << th;
        EXPECT_LT(r.max_late_omega, 1e-3) << "omega -> 0 as xi -> 0";
        worst_settle = std::max(worst_settle, r.settle_s);
        ++runs;
      }
    }
  }
  EXPECT_EQ(runs, 80);
  EXPECT_LT(worst_settle, 12.0) << "measured 7.2 s";
}

TEST(DflPosture, ForwardParkingIsFastAndNatural) {
  const Parking r = park({-1.0, -1.0, 0.0});  // Q^l: ξ(0) = +v_max by A2
  EXPECT_GE(r.settle_s, 0.0);
  EXPECT_LT(r.settle_s, 8.0) << "measured 6.5 s";
  EXPECT_EQ(r.inversions, 0);
}

TEST(DflPosture, ParallelParkingThroughAViaPointHasExactlyOneInversion) {
  // Sec. 6.4: (0, −1, 0) is in Q*. Backward to q_v = (−1, −0.6, 0) with ξ(0) = −v_max, then
  // reset the compensator to ξ = +v_max and go forward to the goal.
  const Pose2 q0{0.0, -1.0, 0.0};
  const Pose2 via{-1.0, -0.6, 0.0};
  EXPECT_NE(reset_message(q0, kVMax).find("Q*"), std::string::npos) << "direct attempt refused";
  EXPECT_NE(reset_message(q0, -kVMax).find("Q*"), std::string::npos);

  DflPosture law;
  test::InversionCounter inversions;
  double phase1_s = 0.0;
  const Pose2 switch_pose = test::run_closed_loop(
      law, [&](double) { return goal_reference(via); }, q0, 0.05, 30.0,
      [&](const test::LoopSample& s) {
        phase1_s = s.t;
        if (std::hypot(s.pose.x - via.x, s.pose.y - via.y) < 0.05) return false;
        EXPECT_LT(s.output.command.v, 0.0) << "backward to the via point";
        inversions.add(s.output.command.v);
        return true;
      },
      -kVMax);
  ASSERT_LT(std::hypot(switch_pose.x - via.x, switch_pose.y - via.y), 0.05);
  double settle = -1.0;
  const Pose2 end = test::run_closed_loop(
      law, origin, switch_pose, 0.05, 30.0,
      [&](const test::LoopSample& s) {
        EXPECT_GT(s.output.command.v, 0.0) << "forward to the goal";
        inversions.add(s.output.command.v);
        const bool in = test::within_terminal_bounds(s.pose);
        if (in && settle < 0.0) settle = s.t;
        if (!in) settle = -1.0;
        return true;
      },
      kVMax);
  EXPECT_EQ(inversions.count(), 1);
  EXPECT_GT(phase1_s, 1.0);
  EXPECT_GE(settle, 0.0) << "end " << end.x << ", " << end.y << ", " << end.theta;
  EXPECT_LT(phase1_s + settle, 15.0) << "measured " << phase1_s << " + " << settle << " s";
}

TEST(DflPosture, StartInQStarIsRefusedAskingForAViaPoint) {
  const std::string on_y_axis = reset_message({0.0, -1.0, 0.0}, std::nullopt);
  expect_contains(on_y_axis, "(0, -1, 0)");
  expect_contains(on_y_axis, "Q*");
  expect_contains(on_y_axis, "via point");
  const std::string facing_up = reset_message({0.0, 0.5, std::numbers::pi / 2}, std::nullopt);
  expect_contains(facing_up, "Q*");
  const std::string reversed_on_x = reset_message({-1.0, 0.0, std::numbers::pi}, std::nullopt);
  expect_contains(reversed_on_x, "Q*");
  EXPECT_EQ(reset_message({-1.0, 0.0, 0.0}, std::nullopt), "") << "y = 0 facing the goal is fine";
  EXPECT_EQ(reset_message({0.5, 0.5, 2.0}, std::nullopt), "") << "x = 0.5 is not x = 0";
}

TEST(DflPosture, XiZeroOfTheWrongSignIsRefused) {
  const std::string right = reset_message({1.0, -0.4, 0.0}, kVMax);
  expect_contains(right, "xi0 = 0.3 m/s has the wrong sign");
  expect_contains(right, "Q^r");
  expect_contains(right, "xi(0) < 0");
  const std::string left = reset_message({-1.0, -1.0, 0.0}, -kVMax);
  expect_contains(left, "xi0 = -0.3 m/s");
  expect_contains(left, "xi(0) > 0");
  expect_contains(reset_message({-1.0, -1.0, 0.0}, 0.0), "wrong sign");
}

TEST(DflPosture, ForbiddenXiZeroOf615IsRefused) {
  const Pose2 q0{-1.0, -1.0, 0.5};
  const auto forbidden = dfl_forbidden_xi0({}, q0);
  ASSERT_TRUE(forbidden.has_value());
  EXPECT_NEAR(forbidden->xi0_mps, 11.3755, 1e-4);
  EXPECT_NEAR(forbidden->t_s, 0.8112, 1e-4);
  const std::string msg = reset_message(q0, forbidden->xi0_mps + 1e-4);
  expect_contains(msg, "forbidden value of (6.15)");
  expect_contains(msg, format_number(forbidden->xi0_mps));
  expect_contains(msg, "t = 0.81");
  EXPECT_FALSE(dfl_forbidden_xi0({}, {-1.0, -1.0, 0.0}).has_value())
      << "theta(0) = 0: y' vanishes only at t = 0";
}

/// min over t in [0, 2] s of ξ = ‖(ẋ, ẏ)‖ along (5.17) under the PD (6.12), by RK4.
std::pair<double, double> min_speed_of_the_linear_loop(const Pose2& q0, double xi0) {
  const DflPostureParams p;
  std::array<double, 4> s{q0.x, q0.y, xi0 * std::cos(q0.theta), xi0 * std::sin(q0.theta)};
  auto rate = [&](const std::array<double, 4>& a) {
    return std::array<double, 4>{a[2], a[3], -p.kp1 * a[0] - p.kd1 * a[2],
                                 -p.kp2 * a[1] - p.kd2 * a[3]};
  };
  const double h = 1e-4;
  double min_speed = std::numeric_limits<double>::infinity();
  double at = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    const auto k1 = rate(s);
    std::array<double, 4> m{};
    for (std::size_t i = 0; i < 4; ++i) m[i] = s[i] + 0.5 * h * k1[i];
    const auto k2 = rate(m);
    for (std::size_t i = 0; i < 4; ++i) m[i] = s[i] + 0.5 * h * k2[i];
    const auto k3 = rate(m);
    for (std::size_t i = 0; i < 4; ++i) m[i] = s[i] + h * k3[i];
    const auto k4 = rate(m);
    for (std::size_t i = 0; i < 4; ++i) s[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    const double speed = std::hypot(s[2], s[3]);
    if (speed < min_speed) {
      min_speed = speed;
      at = k * h;
    }
  }
  return {min_speed, at};
}

TEST(DflPosture, CorrectedForbiddenValueMakesXiVanishThePrintedOneDoesNot) {
  // (6.15) as printed lacks the factor sin θ(0) cos θ(0) on ξ(0): see the header.
  const DflPostureParams p;
  const Pose2 q0{-1.0, -1.0, 0.5};
  const double s = std::sin(q0.theta);
  const double c = std::cos(q0.theta);
  const double printed = 2 * (p.kp1 * q0.x * s - p.kp2 * q0.y * c) / (p.kd2 - p.kd1);
  const auto corrected = dfl_forbidden_xi0(p, q0);
  ASSERT_TRUE(corrected.has_value());
  const auto [min_corrected, at] = min_speed_of_the_linear_loop(q0, corrected->xi0_mps);
  EXPECT_LT(min_corrected, 2e-3) << "of " << corrected->xi0_mps << " m/s";
  EXPECT_NEAR(at, corrected->t_s, 1e-3);
  const auto [min_printed, at_printed] = min_speed_of_the_linear_loop(q0, printed);
  EXPECT_GT(min_printed, 0.1) << "at t = " << at_printed;
}

TEST(DflPosture, AXiZeroThatWouldArriveWithThetaPiIsRefused) {
  // From (0.1, −1, 0) with ξ(0) = −0.3 (A2 satisfied) the slow mode of x(t) has the wrong sign:
  // x crosses 0 and the goal is reached backward with θ = π.
  const std::string msg = reset_message({0.1, -1.0, 0.0}, -kVMax);
  expect_contains(msg, "|xi0| cos(theta(0)) = 0.3 m/s is not below |lambda| |x(0)| = 0.2 m/s");
  expect_contains(msg, "theta = pi");
  DflPostureParams paper_a2_only;
  paper_a2_only.refuse_wrong_approach = 0.0;
  const Parking wrong = park({0.1, -1.0, 0.0}, -kVMax, paper_a2_only);
  EXPECT_LT(std::hypot(wrong.last.x, wrong.last.y), 0.002) << "at the goal position...";
  EXPECT_GT(std::abs(wrong.last.theta), 3.0) << "...facing backward";
  EXPECT_FALSE(wrong.x_kept_its_sign);
  const Parking slower = park({0.1, -1.0, 0.0}, -0.1);  // |ξ(0)| below 0.2 m/s
  EXPECT_GE(slower.settle_s, 0.0);
  EXPECT_EQ(slower.inversions, 0);
}

TEST(DflPosture, DiscreteCompensatorIsEquation515ToFirstOrder) {
  const DflPostureParams p;
  const Pose2 e{-0.7, 0.4, 0.6};
  const double xi = 0.3;
  DflPosture law;
  law.reset({e, origin(0.0), xi});
  LawInput in;
  in.dt = 1e-8;
  in.pose = e;
  in.reference = origin(0.0);
  const LawOutput out = law.step(in);
  const double c = std::cos(e.theta);
  const double s = std::sin(e.theta);
  const double u1 = -p.kp1 * e.x - p.kd1 * xi * c;
  const double u2 = -p.kp2 * e.y - p.kd2 * xi * s;
  EXPECT_EQ(out.command.v, xi);
  EXPECT_NEAR(out.command.omega, (u2 * c - u1 * s) / xi, 1e-5);
  EXPECT_NEAR((law.xi_mps() - xi) / in.dt, u1 * c + u2 * s, 1e-5);
  EXPECT_EQ(out.internals.xi, xi);
}

/// Max |θ| after a push of `push_m` along x past the goal at t = 10 s (converged by then), and
/// the pose at 30 s, on the ideal loop.
std::pair<double, Pose2> push_past_the_goal(const DflPostureParams& p, double push_m) {
  DflPosture law(p);
  Pose2 q{-1.0, -1.0, 0.0};
  law.reset({q, origin(0.0), std::nullopt});
  double max_theta = 0.0;
  for (int k = 0; k < 600; ++k) {
    if (k == 200) q.x += push_m;
    LawInput in;
    in.t = k * 0.05;
    in.dt = 0.05;
    in.pose = q;
    in.reference = origin(in.t);
    const LawOutput out = law.step(in);
    if (k >= 200) max_theta = std::max(max_theta, std::abs(q.theta));
    q = kinematics::integrate_exact(q, out.command, in.dt);
  }
  return {max_theta, q};
}

TEST(DflPosture, AtTheGoalAnOvershootIsTakenOutByCreepingNotByTurningAround) {
  // After convergence ξ ≈ 0 and the robot faces θ ≈ 0 moving forward; a 1 mm overshoot puts the
  // goal behind it. The law creeps back (ω = 0, ξ through 0) instead of turning on the spot.
  const auto [max_theta, end] = push_past_the_goal({}, 1e-3);
  EXPECT_LT(max_theta, 0.02);
  EXPECT_TRUE(test::within_terminal_bounds(end)) << end.x << ", " << end.y << ", " << end.theta;
  EXPECT_LT(std::abs(end.x), 1e-4) << "and converges";
  DflPostureParams no_creep;
  no_creep.xi_min_mps = 1e-9;
  EXPECT_GT(push_past_the_goal(no_creep, 1e-3).first, 3.0) << "without it: a turn by pi";
}

TEST(DflPosture, StartAtTheGoalHoldsZero) {
  DflPosture law;
  law.reset({{0.0, 0.0, 0.0}, origin(0.0), std::nullopt});
  LawInput in;
  in.dt = 0.05;
  in.pose = {0.0005, -0.0005, 0.0005};
  in.reference = origin(0.0);
  const LawOutput out = law.step(in);
  EXPECT_EQ(out.status, LawStatus::kOk);
  EXPECT_EQ(out.command, Twist2{});
}

TEST(DflPosture, GainsBreakingTheorem64AreRefusedByName) {
  auto params_message = [](DflPostureParams p) { return message_of([&] { p.validate(); }); };
  DflPostureParams complex_roots;
  complex_roots.kd1 = 2.0;  // 4 - 8 < 0
  expect_contains(params_message(complex_roots),
                  "'kd1' = 2: expected kd1^2 - 4 kp1 = -4 > 0 (6.13");
  DflPostureParams unequal;
  unequal.kp2 = 11.0;  // 49 - 44 = 5 != 1
  expect_contains(params_message(unequal),
                  "'kp2' = 11: expected kd2^2 - 4 kp2 = 5 equal to kd1^2 - 4 kp1 = 1 (6.13");
  DflPostureParams close;
  close.kd2 = 4.0;
  close.kp2 = 3.75;  // kd2² − 4 kp2 = 1 as for x, but kd2 − kd1 = 1 < 2
  expect_contains(params_message(close),
                  "'kd2' = 4: expected kd2 - kd1 = 1 > 2 sqrt(kd2^2 - 4 kp2) = 2 (6.14");
  DflPostureParams flag;
  flag.refuse_wrong_approach = 0.5;
  expect_contains(params_message(flag), "'refuse_wrong_approach' = 0.5: expected 0 or 1");
  EXPECT_EQ(params_message({}), "") << "the paper's gains satisfy (6.13)-(6.14)";
  EXPECT_THROW(DflPosture{complex_roots}, std::invalid_argument);
}

}  // namespace
}  // namespace wmr::control

namespace wmr::control {
namespace {

/// ω of the first step after a sideways push of `push_m` at t = 10 s (converged from (−1, −1, 0)
/// by then: the robot at rest at the goal, θ ≈ 0, ξ ≈ 0), on the ideal loop with period dt.
double omega_after_sideways_push(double push_m, double dt) {
  DflPosture law;
  Pose2 q{-1.0, -1.0, 0.0};
  law.reset({q, origin(0.0), std::nullopt});
  const long push_at = std::lround(10.0 / dt);
  for (long k = 0;; ++k) {
    if (k == push_at) q.y += push_m;
    LawInput in;
    in.t = static_cast<double>(k) * dt;
    in.dt = dt;
    in.pose = q;
    in.reference = origin(in.t);
    const LawOutput out = law.step(in);
    if (k == push_at) return out.command.omega;
    q = kinematics::integrate_exact(q, out.command, dt);
  }
}

TEST(DflPosture, TheCreepZoneIsInsideTheTerminalBoundsAtAnyPeriod) {
  // At rest the law steers for |y| >= xi_min / (kp2 tau) = 1.7 mm: a y error outside the
  // terminal bound (2 mm) is never left in the creep zone (omega = 0). Looking one period ahead
  // instead of tau, the zone reached 8.3 mm at 10 ms.
  for (const double dt : {0.05, 0.01}) {
    EXPECT_NE(omega_after_sideways_push(2.5e-3, dt), 0.0) << "dt = " << dt << ": steers";
    EXPECT_EQ(omega_after_sideways_push(1e-3, dt), 0.0) << "dt = " << dt << ": creeps";
  }
}

TEST(DflPosture, ACreepHorizonNotAboveZeroIsRefusedByName) {
  for (const double tau : {0.0, -0.05}) {
    DflPostureParams p;
    p.creep_horizon_s = tau;
    const std::string msg = message_of([&] { p.validate(); });
    expect_contains(msg, "law 'dfl_posture': parameter 'creep_horizon_s' = ");
    expect_contains(msg, "expected creep_horizon_s > 0");
  }
}

}  // namespace
}  // namespace wmr::control
