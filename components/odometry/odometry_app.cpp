#include "odometry_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "wmr/bus/bus.hpp"
#include "wmr/component/convert.hpp"
#include "wmr/odometry/odometry.hpp"

namespace wmr::odometry_app {

int run(component::Context& ctx, const OdometryOptions& options) {
  odometry::Odometry odometry(ctx.run_config.odometry);
  bus::Reader<bus::EncoderSample> encoders(*ctx.participant, ctx.topic(bus::topics::kEncoders),
                                           ctx.link_qos());
  bus::Writer<bus::Pose> pose(*ctx.participant, ctx.topic(bus::topics::kPose),
                              ctx.qos(bus::topics::kPose));
  // Lockstep stamps lie on the emulator's inner grid: convert them back to its exact doubles.
  const double tick_s =
      ctx.options.mode == component::Mode::kLockstep ? ctx.run_config.robot.inner_period_s : 0.0;

  // Real time: a robot process may be replaced mid-deployment (wmr-robot --resume). When the
  // encoder writer leaves, the odometry keeps running and keeps its estimate; the first sample of
  // the next writer is the new baseline (its counters start afresh).
  const bool realtime = ctx.options.mode == component::Mode::kRealtime;
  bool have_baseline = false;
  bool had_writer = false;
  bool rebaseline = false;
  std::uint64_t writers_seen = 0;
  robot::EncoderSample last;
  bus::EncoderSample m;
  std::uint64_t samples = 0;
  std::uint32_t last_seq = 0;
  while (!component::stop_requested()) {
    if (!encoders.wait(std::chrono::milliseconds(50))) {
      const int writers = encoders.matched();
      if (writers > 0) had_writer = true;
      if (had_writer && writers == 0) {
        if (!realtime) {
          ctx.log->info("the encoder writer left");
          break;
        }
        if (have_baseline) {
          ctx.log->info(
              "the encoder writer left after sample {}: keeping the estimate, the next "
              "writer's first sample is the new baseline",
              last_seq);
          have_baseline = false;
          rebaseline = true;
        }
      }
      continue;
    }
    while (encoders.take(m)) {
      had_writer = true;  // a sample came: the writer existed, its leaving ends the run
      const robot::EncoderSample s = component::from_message(m, tick_s);
      if (!have_baseline) {
        ++writers_seen;
        if (rebaseline) {
          ctx.log->info("new encoder writer: baseline at sample {}, estimate kept", m.seq);
          const Pose2 kept = odometry.pose();
          odometry.reset(kept, s);
        } else {
          if (m.seq != 0) ctx.log->warn("first encoder sample is {}, not 0: baseline there", m.seq);
          odometry.reset(options.initial_pose, s);
        }
        last = s;
        last_seq = m.seq;
        have_baseline = true;
      } else if (s.stamp_s > last.stamp_s) {
        odometry.update(s, s.stamp_s - last.stamp_s);
        last = s;
        last_seq = m.seq;
      } else {
        ctx.log->warn("encoder sample {} is not newer than the last one: ignored", m.seq);
        continue;
      }
      ++samples;
      ctx.write(pose, component::to_pose_message(ctx.options.robot, m.seq, m.stamp_ns,
                                                 odometry.pose(), odometry.velocity()));
    }
  }
  const Pose2& p = odometry.pose();
  ctx.log->info(
      "{} samples ({} refused) from {} encoder writer(s); final estimate {:.17g} "
      "{:.17g} {:.17g}",
      samples, odometry.rejected_samples(), writers_seen, p.x, p.y, p.theta);
  return 0;
}

}  // namespace wmr::odometry_app
