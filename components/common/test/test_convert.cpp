// Conversions core ↔ bus message, without DDS: round trips keep every double, bad input is refused
// with a message that names the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "wmr/component/component.hpp"
#include "wmr/component/convert.hpp"

namespace wmr::component {
namespace {

task::PlanStep track_step() {
  task::PlanStep s;
  s.label = "eight";
  s.kind = task::StepKind::kTrack;
  s.task.law = "dfl";
  s.task.params = {{"kp1", 2.0}, {"kd1", 3.0}};
  s.task.xi0 = -0.25;
  s.trajectory.path = "waypoints";
  s.trajectory.timing = "smooth_start";
  s.trajectory.params = {{"rate", 0.1}, {"ramp_s", 2.0}};
  s.trajectory.waypoints = {{0.0, 0.0}, {1.0, 0.5}, {2.0, -0.1}};
  s.trajectory.backward = true;
  s.end.max_duration_s = 62.8;
  s.end.timeout_fails = true;
  return s;
}

TEST(ComponentConvert, TrackStepRoundTrip) {
  const task::PlanStep s = track_step();
  const bus::Task m = to_message(s, {"luigi", 7, 1, 3, 1234});
  EXPECT_EQ(m.robot, "luigi");
  EXPECT_EQ(m.task_id, 7u);
  EXPECT_EQ(m.step, 1u);
  EXPECT_EQ(m.steps_total, 3u);
  EXPECT_EQ(m.start_period, 1234u);
  EXPECT_EQ(m.kind, bus::TaskKind::kTrack);
  EXPECT_EQ(m.label, "eight");
  ASSERT_EQ(m.trajectory.params.size(), 2u);
  const task::PlanStep b = to_plan_step(m);
  EXPECT_EQ(b.label, s.label);
  EXPECT_EQ(b.kind, s.kind);
  EXPECT_EQ(b.task.law, s.task.law);
  EXPECT_EQ(b.task.params, s.task.params);
  EXPECT_EQ(b.task.xi0, s.task.xi0);
  EXPECT_EQ(b.trajectory.path, s.trajectory.path);
  EXPECT_EQ(b.trajectory.timing, s.trajectory.timing);
  EXPECT_EQ(b.trajectory.params, s.trajectory.params);
  EXPECT_EQ(b.trajectory.waypoints, s.trajectory.waypoints);
  EXPECT_EQ(b.trajectory.backward, true);
  EXPECT_EQ(b.end.max_duration_s, 62.8);
  EXPECT_TRUE(b.end.timeout_fails);
  EXPECT_FALSE(b.end.terminal_bounds);
  EXPECT_FALSE(b.end.within_distance_m.has_value());
}

TEST(ComponentConvert, PostureStepRoundTrip) {
  task::PlanStep s;
  s.label = "backward to q_v";
  s.kind = task::StepKind::kPosture;
  s.task.law = "dfl_posture";
  s.goal = {-1.0, -0.6, 0.1};
  s.end.max_duration_s = 30.0;
  s.end.within_distance_m = 0.05;
  s.end.terminal_bounds = true;
  const task::PlanStep b = to_plan_step(to_message(s, {}));
  EXPECT_EQ(b.goal, s.goal);
  EXPECT_FALSE(b.task.xi0.has_value());
  EXPECT_EQ(b.end.within_distance_m, 0.05);
  EXPECT_TRUE(b.end.terminal_bounds);
  EXPECT_FALSE(b.end.timeout_fails);
}

TEST(ComponentConvert, BadTasksAreRefused) {
  bus::Task m = to_message(track_step(), {});
  bus::Task idle = idle_task({"mario", 1, 3, 3, 99});
  EXPECT_EQ(idle.kind, bus::TaskKind::kIdle);
  EXPECT_EQ(idle.start_period, 99u);
  EXPECT_THROW(to_plan_step(idle), std::invalid_argument);

  bus::Task unknown = m;
  unknown.kind = static_cast<bus::TaskKind>(17);
  try {
    (void)to_plan_step(unknown);
    FAIL() << "an unknown kind was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown kind 17"), std::string::npos) << e.what();
  }

  bus::Task many = m;
  many.params.resize(bus::kTaskParamsMax + 1);
  EXPECT_THROW(to_plan_step(many), std::invalid_argument);

  bus::Task dup = m;
  dup.params = {{"k", 1.0}, {"k", 2.0}};
  EXPECT_THROW(to_plan_step(dup), std::invalid_argument);

  bus::Task no_time = m;
  no_time.timeout_s = 0.0;
  EXPECT_THROW(to_plan_step(no_time), std::invalid_argument);

  task::PlanStep s = track_step();
  for (int i = 0; i < 17; ++i) s.trajectory.params["p" + std::to_string(i)] = i;
  try {
    (void)to_message(s, {});
    FAIL() << "17 trajectory parameters were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory parameters"), std::string::npos) << e.what();
  }
  s = track_step();
  s.task.law = std::string(33, 'x');
  EXPECT_THROW(to_message(s, {}), std::invalid_argument);
}

TEST(ComponentConvert, EncoderStampsComeBackOnTheInnerGrid) {
  for (std::uint64_t k : {0ull, 1ull, 3ull, 7ull, 1999ull, 123457ull}) {
    robot::EncoderSample s;
    s.seq = static_cast<std::uint32_t>(k);
    s.stamp_s = static_cast<double>(10 * k) * 0.005;  // as the emulator: steps · T_c
    s.ticks_right = 65535;
    s.ticks_left = 3;
    s.dphi_right_rad = 0.1 / 3.0;
    s.dphi_left_rad = -1e-17;
    const bus::EncoderSample m = to_message(s, "mario");
    EXPECT_EQ(m.stamp_ns, static_cast<std::int64_t>(k) * 50'000'000);
    const robot::EncoderSample b = from_message(m, 0.005);
    EXPECT_EQ(b.stamp_s, s.stamp_s) << k;  // bit for bit
    EXPECT_EQ(b.seq, s.seq);
    EXPECT_EQ(b.ticks_right, s.ticks_right);
    EXPECT_EQ(b.ticks_left, s.ticks_left);
    EXPECT_EQ(b.dphi_right_rad, s.dphi_right_rad);
    EXPECT_EQ(b.dphi_left_rad, s.dphi_left_rad);
  }
  bus::EncoderSample m;
  m.stamp_ns = 1'500'000'001;
  EXPECT_DOUBLE_EQ(from_message(m, 0.0).stamp_s, 1.500000001);
}

TEST(ComponentConvert, PoseReferenceWheelsAndControlState) {
  const Pose2 p{-1.0 / 3.0, 2.0 / 7.0, -3.1};
  const Twist2 v{0.123456789, -1e-9};
  const bus::Pose pm = to_pose_message("mario", 5, 250'000'000, p, v);
  EXPECT_EQ(pm.seq, 5u);
  EXPECT_EQ(pose_of(pm), p);
  EXPECT_EQ(velocity_of(pm), v);

  ReferenceSample r;
  r.t = 0.35;
  r.pose = p;
  r.feedforward = v;
  r.x_dot = 1.0 / 9.0;
  r.y_dot = -2.0;
  r.x_ddot = 1e-300;
  r.y_ddot = 4.5;
  const ReferenceSample rb = from_message(to_message(r, "mario", 7, 350'000'000, 2));
  EXPECT_EQ(rb.t, r.t);
  EXPECT_EQ(rb.pose, r.pose);
  EXPECT_EQ(rb.feedforward, r.feedforward);
  EXPECT_EQ(rb.x_dot, r.x_dot);
  EXPECT_EQ(rb.y_dot, r.y_dot);
  EXPECT_EQ(rb.x_ddot, r.x_ddot);
  EXPECT_EQ(rb.y_ddot, r.y_ddot);

  const WheelSpeeds w{1.0 / 3.0, -2.5};
  const bus::WheelCommand wm = to_wheel_command("mario", 9, 450'000'000, w);
  EXPECT_EQ(wm.seq, 9u);
  EXPECT_EQ(wheels_of(wm), w);

  task::PeriodOutput period;
  control::ControllerOutput& out = period.output;
  out.law.command = {0.4, -0.2};
  out.law.status = control::LawStatus::kSingular;
  out.law.internals.error = {1.0, 2.0, 3.0};
  out.law.internals.xi = 0.7;
  out.law.internals.phase = 4;
  out.command.filtered = {0.3, -0.1};
  out.command.scaled = {{0.3, -0.15}, 1.5, false, true};
  period.task_t = 2.25;
  period.reference.pose = {1.5, -0.5, 0.25};
  period.reference.feedforward = {0.2, 0.1};
  const bus::ControlState cs = to_control_state("mario", 9, 450'000'000, 2, "polar", period, 3);
  EXPECT_EQ(cs.law, "polar");
  EXPECT_EQ(cs.status, static_cast<std::uint8_t>(control::LawStatus::kSingular));
  EXPECT_EQ(cs.e3, 3.0);
  EXPECT_EQ(cs.xi, 0.7);
  EXPECT_EQ(cs.phase, 4u);
  EXPECT_EQ(cs.v_nominal, 0.4);
  EXPECT_EQ(cs.omega_cmd, -0.1);
  EXPECT_EQ(cs.sigma, 1.5);
  EXPECT_EQ(cs.v_scaled, 0.3);
  EXPECT_EQ(cs.omega_scaled, -0.15);
  EXPECT_FALSE(cs.v_saturated);
  EXPECT_TRUE(cs.omega_saturated);
  EXPECT_EQ(cs.task_t, 2.25);
  EXPECT_EQ(cs.ref_x, 1.5);
  EXPECT_EQ(cs.ref_y, -0.5);
  EXPECT_EQ(cs.ref_theta, 0.25);
  EXPECT_EQ(cs.ref_v, 0.2);
  EXPECT_EQ(cs.ref_omega, 0.1);
  EXPECT_EQ(cs.overruns, 3u);

  const bus::GroundTruth g = to_ground_truth("mario", 3, 150'000'000, p, v);
  EXPECT_EQ(g.x, p.x);
  EXPECT_EQ(g.omega, v.omega);
  EXPECT_EQ(period_stamp_ns(2000, 0.05), 100'000'000'000LL);
}

TEST(ComponentConvert, RobotStatusCarriesEveryGuardAndLinkCounter) {
  robot::GuardCounters g{1, 2, 3, 4, 5, 6, 7, 8};
  robot::LinkStatus l;
  l.state = robot::LinkState::kDown;
  l.reason = "device /dev/ttyUSB0: hung up (EIO)" + std::string(200, '!');
  l.counters = {11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23};
  const bus::RobotStatus m =
      to_status("mario", 7, 40, 2'000'000'000, "serial", "/dev/ttyUSB0", g, l);
  EXPECT_EQ(m.robot.view(), "mario");
  EXPECT_EQ(m.seq, 7u);
  EXPECT_EQ(m.period, 40u);
  EXPECT_EQ(m.stamp_ns, 2'000'000'000);
  EXPECT_EQ(m.driver.view(), "serial");
  EXPECT_EQ(m.device.view(), "/dev/ttyUSB0");
  EXPECT_EQ(m.link_state, bus::kLinkDown);
  EXPECT_EQ(m.link_reason.view().substr(0, 34), "device /dev/ttyUSB0: hung up (EIO)");
  EXPECT_EQ(m.link_reason.view().size(), bus::kLinkReasonMax) << "cut, not refused";
  const std::uint64_t guard[] = {m.accepted, m.non_finite,     m.out_of_range, m.out_of_sequence,
                                 m.stale,    m.watchdog_stops, m.estopped,     m.limited};
  for (std::uint64_t i = 0; i < 8; ++i) EXPECT_EQ(guard[i], i + 1);
  const std::uint64_t link[] = {
      m.frames_rx, m.frames_tx,  m.bytes_rx,    m.bytes_tx,   m.crc_errors, m.bad_frames, m.resyncs,
      m.seq_gaps,  m.duplicates, m.frames_lost, m.superseded, m.link_downs, m.reconnects};
  for (std::uint64_t i = 0; i < 13; ++i) EXPECT_EQ(link[i], 11 + i);
  l.state = robot::LinkState::kUp;
  EXPECT_EQ(to_status("mario", 0, 0, 0, "emulator", "", g, l).link_state, bus::kLinkUp);
}

TEST(ComponentOptions, ParsePose) {
  EXPECT_EQ(parse_pose("-1,-1,0"), (Pose2{-1.0, -1.0, 0.0}));
  EXPECT_EQ(parse_pose("0.2,-0.3,1.0471975511965976"), (Pose2{0.2, -0.3, 1.0471975511965976}));
  EXPECT_THROW(parse_pose("1,2"), std::invalid_argument);
  EXPECT_THROW(parse_pose("1;2;3"), std::invalid_argument);
  EXPECT_THROW(parse_pose("1,2,3,4"), std::invalid_argument);
  EXPECT_THROW(parse_pose("nan,0,0"), std::invalid_argument) << "a NaN pose is refused";
  EXPECT_THROW(parse_pose("0,inf,0"), std::invalid_argument);
}

}  // namespace
}  // namespace wmr::component
