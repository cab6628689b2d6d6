#include "planner_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wmr/bus/bus.hpp"
#include "wmr/component/convert.hpp"
#include "wmr/component/fleet.hpp"
#include "wmr/trajectory/spec.hpp"

namespace wmr::planner_app {

namespace {

struct Step {
  bus::Task task;
  std::shared_ptr<const trajectory::Trajectory> trajectory;  ///< track steps
};

/// The plan of one robot.
struct RobotPlan {
  std::string robot;
  std::map<std::uint32_t, Step> steps;  ///< by start_period
  /// What was published for the latest clock: (task_id, step) of the reference.
  std::optional<std::pair<std::uint32_t, std::uint32_t>> published;
  bool ended = false;  ///< its idle task came: no reference is needed after it

  [[nodiscard]] const Step* in_force(std::uint32_t k) const {
    auto it = steps.upper_bound(k);
    if (it == steps.begin()) return nullptr;
    return &std::prev(it)->second;
  }
};

}  // namespace

int run(component::Context& ctx) {
  bus::Reader<bus::Task> tasks(*ctx.participant, ctx.topic(bus::topics::kTask), bus::qos::kCommand);
  bus::Reader<bus::Clock> clocks(*ctx.participant, ctx.topic(bus::topics::kClock),
                                 ctx.qos(bus::topics::kClock));
  clocks.on_event(
      component::writer_watch(ctx, clocks.topic(), "no reference until the robot is back"));
  bus::Writer<bus::ReferenceSample> reference(*ctx.participant, ctx.topic(bus::topics::kReference),
                                              ctx.qos(bus::topics::kReference));
  const double ts = ctx.run_config.period_s;
  const component::RobotIndex index(ctx.options.robots);
  std::vector<RobotPlan> plans;
  for (const auto& robot : ctx.options.robots) plans.push_back({robot, {}, {}, false});
  std::size_t ended = 0;  // robots whose plan ended

  std::optional<std::uint32_t> clock_k;  // the latest clock (one for all the robots)
  bool had_writer = false;
  std::uint64_t count = 0;
  std::uint64_t foreign = 0;

  // The reference of the latest clock for robot `p`, once per (clock, step).
  auto publish = [&](RobotPlan& p) {
    if (!clock_k || p.ended) return;
    const Step* s = p.in_force(*clock_k);
    if (s == nullptr) return;
    if (s->task.kind == bus::TaskKind::kIdle) {
      p.ended = true;
      ++ended;
      return;
    }
    if (!s->trajectory) return;
    const std::pair key{s->task.task_id, s->task.step};
    if (p.published == key) return;
    const double t = static_cast<double>(*clock_k - s->task.start_period) * ts;
    bus::ReferenceSample m =
        component::to_message(s->trajectory->sample(t), p.robot, *clock_k,
                              component::period_stamp_ns(*clock_k, ts), s->task.task_id);
    m.step = s->task.step;
    ctx.write(reference, m);
    p.published = key;
    ++count;
  };

  bus::Task t;
  bus::Clock c;
  // An idle task ends a robot's plan: the planner ends when every robot's has.
  while (ended < plans.size() && !component::stop_requested()) {
    bool any = false;
    while (tasks.take(t)) {
      any = true;
      const auto i = index.find(t.robot.view());
      if (!i) {
        if (foreign++ == 0) {
          ctx.log->warn("a task for robot '{}' on {}: not served here: ignored", t.robot.view(),
                        tasks.topic());
        }
        continue;
      }
      RobotPlan& p = plans[*i];
      Step s{t, nullptr};
      if (t.kind == bus::TaskKind::kTrack) {
        try {
          s.trajectory = trajectory::make_trajectory(component::to_plan_step(t).trajectory);
        } catch (const std::invalid_argument& e) {
          ctx.log->error("{}: task {} step {}: {}", p.robot, t.task_id, t.step, e.what());
        }
      }
      ctx.log->debug("{}: task {} step {} ({}) from period {}", p.robot, t.task_id, t.step,
                     bus::to_string(t.kind), t.start_period);
      const bool idle = t.kind == bus::TaskKind::kIdle;
      p.steps[t.start_period] = std::move(s);
      publish(p);
      if (idle && !p.ended) {
        p.ended = true;
        ++ended;
      }
    }
    while (ended < plans.size() && clocks.take(c)) {
      any = true;
      had_writer = true;  // its leaving ends the run
      const bool fresh = !clock_k || c.step != *clock_k;
      clock_k = c.step;
      for (RobotPlan& p : plans) {
        if (fresh) p.published.reset();
        publish(p);
      }
    }
    if (ended == plans.size()) break;
    if (!any) {
      const int writers = clocks.matched();
      if (writers > 0) had_writer = true;
      if (had_writer && writers == 0) {
        if (ctx.options.mode == component::Mode::kLockstep) {
          ctx.log->info("the clock writer left");
          break;
        }
        // Real time: the robot process may be replaced (wmr-robot --resume); wait for the next.
        ctx.log->info("the clock writer left: waiting for another one");
        had_writer = false;
      }
      clocks.wait(std::chrono::milliseconds(20));
    }
  }
  ctx.log->info("{} references published for {} robot(s)", count, plans.size());
  component::flush_writers(ctx, component::kFlushTimeout, reference);
  return 0;
}

}  // namespace wmr::planner_app
