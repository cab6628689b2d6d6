#include "planner_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <memory>
#include <optional>

#include "wmr/bus/bus.hpp"
#include "wmr/component/convert.hpp"
#include "wmr/trajectory/spec.hpp"

namespace wmr::planner_app {

namespace {

struct Step {
  bus::Task task;
  std::shared_ptr<const trajectory::Trajectory> trajectory;  ///< track steps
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

  std::map<std::uint32_t, Step> steps;   // by start_period
  std::optional<std::uint32_t> clock_k;  // the latest clock
  // What was published for clock_k: (task_id, step) of the reference.
  std::optional<std::pair<std::uint32_t, std::uint32_t>> published;
  bool had_writer = false;
  std::uint64_t count = 0;

  auto in_force = [&](std::uint32_t k) -> const Step* {
    auto it = steps.upper_bound(k);
    if (it == steps.begin()) return nullptr;
    return &std::prev(it)->second;
  };
  auto publish = [&]() -> bool {  // false: the run ended
    if (!clock_k) return true;
    const Step* s = in_force(*clock_k);
    if (s == nullptr) return true;
    if (s->task.kind == bus::TaskKind::kIdle) return false;
    if (!s->trajectory) return true;
    const std::pair key{s->task.task_id, s->task.step};
    if (published == key) return true;
    const double t = static_cast<double>(*clock_k - s->task.start_period) * ts;
    bus::ReferenceSample m =
        component::to_message(s->trajectory->sample(t), ctx.options.robot, *clock_k,
                              component::period_stamp_ns(*clock_k, ts), s->task.task_id);
    m.step = s->task.step;
    ctx.write(reference, m);
    published = key;
    ++count;
    return true;
  };

  bus::Task t;
  bus::Clock c;
  bool running = true;
  while (running && !component::stop_requested()) {
    bool any = false;
    while (tasks.take(t)) {
      any = true;
      Step s{t, nullptr};
      if (t.kind == bus::TaskKind::kTrack) {
        try {
          s.trajectory = trajectory::make_trajectory(component::to_plan_step(t).trajectory);
        } catch (const std::invalid_argument& e) {
          ctx.log->error("task {} step {}: {}", t.task_id, t.step, e.what());
        }
      }
      ctx.log->debug("task {} step {} ({}) from period {}", t.task_id, t.step,
                     bus::to_string(t.kind), t.start_period);
      const bool idle = t.kind == bus::TaskKind::kIdle;
      steps[t.start_period] = std::move(s);
      running = publish() && !idle;  // an idle task ends the plan: no reference is needed after it
    }
    while (running && clocks.take(c)) {
      any = true;
      had_writer = true;  // its leaving ends the run
      if (!clock_k || c.step != *clock_k) published.reset();
      clock_k = c.step;
      running = publish();
    }
    if (!running) break;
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
  ctx.log->info("{} references published", count);
  component::flush_writers(ctx, component::kFlushTimeout, reference);
  return 0;
}

}  // namespace wmr::planner_app
