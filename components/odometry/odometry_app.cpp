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

  bool have_baseline = false;
  bool had_writer = false;
  robot::EncoderSample last;
  bus::EncoderSample m;
  std::uint64_t samples = 0;
  while (!component::stop_requested()) {
    if (!encoders.wait(std::chrono::milliseconds(50))) {
      const int writers = encoders.matched();
      if (writers > 0) had_writer = true;
      if (had_writer && writers == 0) {
        ctx.log->info("the encoder writer left");
        break;
      }
      continue;
    }
    while (encoders.take(m)) {
      had_writer = true;  // a sample came: the writer existed, its leaving ends the run
      const robot::EncoderSample s = component::from_message(m, tick_s);
      if (!have_baseline) {
        if (m.seq != 0) ctx.log->warn("first encoder sample is {}, not 0: baseline there", m.seq);
        odometry.reset(options.initial_pose, s);
        last = s;
        have_baseline = true;
      } else if (s.stamp_s > last.stamp_s) {
        odometry.update(s, s.stamp_s - last.stamp_s);
        last = s;
      } else {
        ctx.log->warn("encoder sample {} is not newer than the last one: ignored", m.seq);
        continue;
      }
      ++samples;
      pose.write(component::to_pose_message(ctx.options.robot, m.seq, m.stamp_ns, odometry.pose(),
                                            odometry.velocity()));
    }
  }
  const Pose2& p = odometry.pose();
  ctx.log->info("{} samples ({} refused); final estimate {:.17g} {:.17g} {:.17g}", samples,
                odometry.rejected_samples(), p.x, p.y, p.theta);
  return 0;
}

}  // namespace wmr::odometry_app
