// wmr-lockstep-check: a small driver that checks a distributed lockstep run against sim::run.
//
//   wmr-lockstep-check --scenario forward_parking --law polar [common options]
//   wmr-lockstep-check --scenario eight_matched --law dfl --print-initial-pose
//
// It runs the scenario's plan in process (sim::run, the reference), then plays a minimal
// supervisor on the bus (docs/COMPONENTS.md: step 0 at start_period 0, step i+1 at e + 1 after
// task_status{period = e}, an idle task at the end), records every pose{k} and ground_truth{k},
// and compares them bit for bit with the trace: estimate and truth of every period, and the final
// ones. Exit code 0 only if every period arrived (ground truth each, pose each measured one), each
// is identical, and the final period matches.
//
// @system
//   in:  <robot>/task_status, <robot>/pose, <robot>/ground_truth, <robot>/clock (to be counted
//        by the robot's --wait-for)
//   out: <robot>/task
// @endsystem
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <thread>

#include "wmr/bus/bus.hpp"
#include "wmr/component/component.hpp"
#include "wmr/component/convert.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/sim/runner.hpp"
#include "wmr/sim/scenario.hpp"

namespace {

using namespace wmr;

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
bool same(const Pose2& a, const Pose2& b) {
  return bits(a.x) == bits(b.x) && bits(a.y) == bits(b.y) && bits(a.theta) == bits(b.theta);
}

struct Options {
  std::string scenario = "forward_parking";
  std::string law = "polar";
  double timeout_s = 120.0;
  bool print_initial_pose = false;
};

int run(component::Context& ctx, const Options& o) {
  const task::Plan plan = sim::make_plan(o.scenario, o.law);
  if (o.print_initial_pose) {  // for --initial-pose of the robot and the odometry
    std::printf("%.17g,%.17g,%.17g\n", plan.initial_pose.x, plan.initial_pose.y,
                plan.initial_pose.theta);
    return 0;
  }
  const sim::RunResult ref = sim::run(plan, ctx.run_config);
  ctx.log->info("reference: {} periods, final estimate {:.17g} {:.17g} {:.17g}", ref.trace.size(),
                ref.metrics.final_estimate.x, ref.metrics.final_estimate.y,
                ref.metrics.final_estimate.theta);

  auto& p = *ctx.participant;
  bus::Writer<bus::Task> tasks(p, ctx.topic(bus::topics::kTask), bus::qos::kCommand);
  bus::Reader<bus::TaskStatus> status(p, ctx.topic(bus::topics::kTaskStatus), bus::qos::kCommand);
  bus::Reader<bus::Pose> poses(p, ctx.topic(bus::topics::kPose), ctx.qos(bus::topics::kPose));
  bus::Reader<bus::GroundTruth> truths(p, ctx.topic(bus::topics::kGroundTruth),
                                       ctx.qos(bus::topics::kGroundTruth));
  bus::Reader<bus::Clock> clocks(p, ctx.topic(bus::topics::kClock), ctx.qos(bus::topics::kClock));

  const auto n = static_cast<std::uint32_t>(plan.steps.size());
  auto header = [&](std::uint32_t i, std::uint32_t start) {
    return component::TaskHeader{ctx.options.robot, 1, i, n, start};
  };
  tasks.write(component::to_message(plan.steps[0], header(0, 0)));

  std::map<std::uint32_t, Pose2> estimate;
  std::map<std::uint32_t, Pose2> truth;
  std::optional<std::uint32_t> last_period;
  bool all_ok = true;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(o.timeout_s));
  bus::TaskStatus s;
  bus::Pose pm;
  bus::GroundTruth gm;
  bus::Clock cm;
  // For testing this checker: WMR_LOCKSTEP_CHECK_DROP_PERIOD=K forgets what period K brought, as
  // if it never arrived (the check must then fail).
  std::optional<std::uint32_t> drop;
  if (const char* d = std::getenv("WMR_LOCKSTEP_CHECK_DROP_PERIOD"); d != nullptr && *d != '\0') {
    drop = static_cast<std::uint32_t>(
        config::parse_decimal(d, "WMR_LOCKSTEP_CHECK_DROP_PERIOD", 0, 4294967295u));
  }
  auto drain = [&] {
    while (poses.take(pm)) {
      if (pm.seq != drop) estimate[pm.seq] = component::pose_of(pm);
    }
    while (truths.take(gm)) {
      if (gm.seq != drop) truth[gm.seq] = {gm.x, gm.y, gm.theta};
    }
    while (clocks.take(cm)) {
    }
  };
  while (!last_period && !component::stop_requested()) {
    if (std::chrono::steady_clock::now() > deadline) {
      ctx.log->error("time-out: no end of the plan in {} s", o.timeout_s);
      return 1;
    }
    drain();
    while (status.take(s)) {
      if (s.source != "controller") continue;
      if (s.state != bus::TaskState::kSucceeded && s.state != bus::TaskState::kFailed) continue;
      const bool ok = s.state == bus::TaskState::kSucceeded;
      all_ok = all_ok && ok;
      ctx.log->info("step {} {} at period {}: {}", s.step, bus::to_string(s.state), s.period,
                    s.message.view());
      const std::uint32_t next = s.step + 1;
      const bool go_on =
          next < n && (ok || plan.steps[s.step].on_failure == task::OnFailure::kContinue);
      if (go_on) {
        tasks.write(component::to_message(plan.steps[next], header(next, s.period + 1)));
      } else {
        tasks.write(component::idle_task(header(next, s.period + 1)));
        last_period = s.period;
      }
    }
    poses.wait(std::chrono::milliseconds(20));
  }
  if (!last_period) return 1;
  // The last period's messages may still be in flight.
  for (int i = 0; i < 100 && !(estimate.count(*last_period) && truth.count(*last_period)); ++i) {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  drain();

  std::size_t compared = 0;
  std::size_t differ = 0;
  for (const auto& [k, e] : estimate) {
    if (k > *last_period || k >= ref.trace.size()) continue;
    ++compared;
    if (!same(e, ref.trace[k].estimate)) {
      if (differ++ < 5) ctx.log->error("pose{{{}}} differs from the reference", k);
    }
  }
  for (const auto& [k, t] : truth) {
    if (k > *last_period || k >= ref.trace.size()) continue;
    ++compared;
    if (!same(t, ref.trace[k].truth)) {
      if (differ++ < 5) ctx.log->error("ground_truth{{{}}} differs from the reference", k);
    }
  }
  // Every period must be there: a period that never arrived is a failure, not one fewer to compare.
  std::size_t missing = 0;
  for (std::uint32_t k = 0; k <= *last_period && k < ref.trace.size(); ++k) {
    const bool want_pose = ref.trace[k].measured;  // odometry publishes measured periods only
    if (truth.count(k) == 0 || (want_pose && estimate.count(k) == 0)) {
      if (missing++ < 5) {
        ctx.log->error("period {}: no {} received", k,
                       truth.count(k) == 0 ? "ground_truth" : "pose");
      }
    }
  }
  const bool periods_match = *last_period + 1 == ref.trace.size();
  const bool have_final = estimate.count(*last_period) && truth.count(*last_period);
  const bool final_same = have_final && same(estimate[*last_period], ref.metrics.final_estimate) &&
                          same(truth[*last_period], ref.metrics.final_truth);
  const Pose2 fe = have_final ? estimate[*last_period] : Pose2{};
  const Pose2 ft = have_final ? truth[*last_period] : Pose2{};
  std::printf(
      "{\"scenario\": \"%s\", \"law\": \"%s\", \"periods\": %u, \"reference_periods\": %zu, "
      "\"compared\": %zu, \"differ\": %zu, \"missing\": %zu,\n \"final_estimate\": [%.17g, %.17g, "
      "%.17g], "
      "\"reference_final_estimate\": [%.17g, %.17g, %.17g],\n \"final_truth\": [%.17g, %.17g, "
      "%.17g], \"reference_final_truth\": [%.17g, %.17g, %.17g],\n \"identical\": %s}\n",
      o.scenario.c_str(), o.law.c_str(), *last_period + 1, ref.trace.size(), compared, differ,
      missing, fe.x, fe.y, fe.theta, ref.metrics.final_estimate.x, ref.metrics.final_estimate.y,
      ref.metrics.final_estimate.theta, ft.x, ft.y, ft.theta, ref.metrics.final_truth.x,
      ref.metrics.final_truth.y, ref.metrics.final_truth.theta,
      (differ == 0 && missing == 0 && periods_match && final_same) ? "true" : "false");
  return differ == 0 && missing == 0 && periods_match && final_same && all_ok == ref.ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return wmr::component::run_main(
      "lockstep-check", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--scenario", o.scenario, "scenario (wmr-sim scenarios)")
            ->capture_default_str();
        app.add_option("--law", o.law, "law")->capture_default_str();
        app.add_option("--timeout", o.timeout_s, "s for the whole run")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
        app.add_flag("--print-initial-pose", o.print_initial_pose,
                     "print the plan's initial pose as x,y,theta and exit");
      },
      [&](wmr::component::Context& ctx) { return run(ctx, o); });
}
