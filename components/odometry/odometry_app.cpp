#include "odometry_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "wmr/bus/bus.hpp"
#include "wmr/component/convert.hpp"
#include "wmr/component/fleet.hpp"
#include "wmr/odometry/odometry.hpp"

namespace wmr::odometry_app {

std::string to_text(const OdometryState& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "wmr-odometry-state/1 %u %.17g %u %u %.17g %.17g %.17g\n",
                s.sample.seq, s.sample.stamp_s, unsigned{s.sample.ticks_right},
                unsigned{s.sample.ticks_left}, s.pose.x, s.pose.y, s.pose.theta);
  return buf;
}

OdometryState parse_state(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  std::string tag;
  OdometryState s;
  unsigned long seq = 0;
  unsigned long right = 0;
  unsigned long left = 0;
  std::string rest;
  in >> tag >> seq >> s.sample.stamp_s >> right >> left >> s.pose.x >> s.pose.y >> s.pose.theta;
  const bool ok = !in.fail() && tag == "wmr-odometry-state/1" && seq <= 0xffffffffUL &&
                  right <= 0xffffUL && left <= 0xffffUL && std::isfinite(s.sample.stamp_s) &&
                  std::isfinite(s.pose.x) && std::isfinite(s.pose.y) &&
                  std::isfinite(s.pose.theta) && !(in >> rest);
  if (!ok) {
    throw std::invalid_argument(what + ": '" + text.substr(0, 120) +
                                "': expected one line 'wmr-odometry-state/1 seq stamp_s "
                                "ticks_right ticks_left x y theta' of finite numbers");
  }
  s.sample.seq = static_cast<std::uint32_t>(seq);
  s.sample.ticks_right = static_cast<std::uint16_t>(right);
  s.sample.ticks_left = static_cast<std::uint16_t>(left);
  return s;
}

namespace {

std::optional<OdometryState> load_state(const component::Context& ctx, const OdometryOptions& o) {
  if (ctx.options.restart == 0 || ctx.options.mode != component::Mode::kRealtime) {
    return std::nullopt;
  }
  if (o.state_file.empty()) {
    ctx.log->warn(
        "restart {} without --state-file: the estimate starts again from the initial "
        "pose",
        ctx.options.restart);
    return std::nullopt;
  }
  std::ifstream f(o.state_file);
  if (!f) {
    ctx.log->warn("restart {}: no {} yet: the estimate starts from the initial pose",
                  ctx.options.restart, o.state_file);
    return std::nullopt;
  }
  std::string line;
  std::getline(f, line);
  return parse_state(line, "--state-file " + o.state_file);
}

}  // namespace

namespace {

/// The estimate of one robot.
struct Track {
  Track(std::string r, const Pose2& start, const odometry::OdometryConfig& c)
      : robot(std::move(r)), initial_pose(start), odometry(c) {}
  std::string robot;
  Pose2 initial_pose;
  odometry::Odometry odometry;
  bool have_baseline = false;
  bool rebaseline = false;  ///< the encoder writer was replaced: the next sample is a baseline
  robot::EncoderSample last;
  std::uint32_t last_seq = 0;
  std::uint64_t samples = 0;
  std::uint64_t writers_seen = 0;
};

}  // namespace

int run(component::Context& ctx, const OdometryOptions& options) {
  const std::vector<std::string>& robots = ctx.options.robots;
  if (robots.size() > 1 && !options.state_file.empty()) {
    throw std::invalid_argument(
        "--state-file " + options.state_file +
        ": a fleet's odometry keeps no state file (one "
        "file per robot and period); a restart starts its estimates afresh (docs/FLEET.md)");
  }
  std::vector<Track> tracks;
  tracks.reserve(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const Pose2 start =
        ctx.options.fleet ? ctx.options.fleet->robots[i].plan.initial_pose : options.initial_pose;
    tracks.emplace_back(robots[i], start, ctx.run_config.odometry);
  }
  const component::RobotIndex index(robots);
  bus::Reader<bus::EncoderSample> encoders(*ctx.participant, ctx.topic(bus::topics::kEncoders),
                                           ctx.link_qos());
  bus::Writer<bus::Pose> pose(*ctx.participant, ctx.topic(bus::topics::kPose),
                              ctx.qos(bus::topics::kPose));
  encoders.on_event(
      component::writer_watch(ctx, encoders.topic(), "no pose until the robot reports again"));
  // Lockstep stamps lie on the emulator's inner grid: convert them back to its exact doubles.
  const double tick_s =
      ctx.options.mode == component::Mode::kLockstep ? ctx.run_config.robot.inner_period_s : 0.0;

  // Real time: a robot process may be replaced mid-deployment (wmr-robot --resume). When the
  // encoder writer leaves, the odometry keeps running and keeps its estimates; the first sample
  // of each robot from the next writer is its new baseline (its counters start afresh).
  const bool realtime = ctx.options.mode == component::Mode::kRealtime;
  bool had_writer = false;
  // Restarted: the previous life's newest estimate and the encoder sample it was at.
  const std::optional<OdometryState> resumed = load_state(ctx, options);
  if (resumed) {
    ctx.log->warn("restart {}: going on from sample {} at {:.17g} {:.17g} {:.17g} ({})",
                  ctx.options.restart, resumed->sample.seq, resumed->pose.x, resumed->pose.y,
                  resumed->pose.theta, options.state_file);
  }
  bus::EncoderSample m;
  std::uint64_t foreign = 0;
  while (!component::stop_requested()) {
    if (!encoders.wait(std::chrono::milliseconds(50))) {
      const int writers = encoders.matched();
      if (writers > 0) had_writer = true;
      if (had_writer && writers == 0) {
        if (!realtime) {
          ctx.log->info("the encoder writer left");
          break;
        }
        std::size_t kept = 0;
        for (Track& t : tracks) {
          if (!t.have_baseline) continue;
          t.have_baseline = false;
          t.rebaseline = true;
          ++kept;
        }
        if (kept > 0) {
          ctx.log->info(
              "the encoder writer left (robot {} after sample {}): keeping {} estimate(s), the "
              "next writer's first sample of each robot is its new baseline",
              tracks.front().robot, tracks.front().last_seq, kept);
        }
      }
      continue;
    }
    while (encoders.take(m)) {
      had_writer = true;  // a sample came: the writer existed, its leaving ends the run
      const auto i = index.find(m.robot.view());
      if (!i) {
        if (foreign++ == 0) {
          ctx.log->warn("encoders of robot '{}' on {}: not served here (served: {}): ignored",
                        m.robot.view(), encoders.topic(), tracks.front().robot);
        }
        continue;
      }
      Track& t = tracks[*i];
      odometry::Odometry& odometry = t.odometry;
      const robot::EncoderSample s = component::from_message(m, tick_s);
      if (!t.have_baseline) {
        ++t.writers_seen;
        if (t.rebaseline) {
          ctx.log->info("{}: new encoder writer: baseline at sample {}, estimate kept", t.robot,
                        m.seq);
          const Pose2 kept = odometry.pose();
          odometry.reset(kept, s);
        } else if (resumed && s.seq > resumed->sample.seq && s.stamp_s > resumed->sample.stamp_s) {
          // The same writer's counters: the ticks since the saved sample are integrated.
          odometry.reset(resumed->pose, resumed->sample);
          odometry.update(s, s.stamp_s - resumed->sample.stamp_s);
          ctx.log->info("resumed: samples {}..{} integrated at once", resumed->sample.seq + 1,
                        m.seq);
        } else if (resumed) {
          ctx.log->warn(
              "resumed: sample {} is not after the saved {} (a new robot process): "
              "baseline there, estimate kept",
              m.seq, resumed->sample.seq);
          odometry.reset(resumed->pose, s);
        } else {
          if (m.seq != 0) {
            ctx.log->warn("{}: first encoder sample is {}, not 0: baseline there", t.robot, m.seq);
          }
          odometry.reset(t.initial_pose, s);
        }
        t.last = s;
        t.last_seq = m.seq;
        t.have_baseline = true;
      } else if (s.stamp_s > t.last.stamp_s) {
        odometry.update(s, s.stamp_s - t.last.stamp_s);
        t.last = s;
        t.last_seq = m.seq;
      } else {
        ctx.log->warn("{}: encoder sample {} is not newer than the last one: ignored", t.robot,
                      m.seq);
        continue;
      }
      ++t.samples;
      ctx.write(pose, component::to_pose_message(t.robot, m.seq, m.stamp_ns, odometry.pose(),
                                                 odometry.velocity()));
      // A full disk: the previous state stays, the run goes on.
      if (!options.state_file.empty()) {
        (void)component::replace_file(options.state_file, to_text({t.last, odometry.pose()}));
      }
    }
  }
  std::uint64_t samples = 0;
  std::uint64_t refused = 0;
  for (const Track& t : tracks) {
    samples += t.samples;
    refused += t.odometry.rejected_samples();
  }
  if (tracks.size() == 1) {
    const Pose2& p = tracks.front().odometry.pose();
    ctx.log->info(
        "{} samples ({} refused) from {} encoder writer(s); final estimate {:.17g} "
        "{:.17g} {:.17g}",
        samples, refused, tracks.front().writers_seen, p.x, p.y, p.theta);
  } else {
    ctx.log->info("{} robots: {} samples ({} refused, {} of robots not served)", tracks.size(),
                  samples, refused, foreign);
    for (const Track& t : tracks) {
      const Pose2& p = t.odometry.pose();
      ctx.log->debug("{}: {} samples; final estimate {:.17g} {:.17g} {:.17g}", t.robot, t.samples,
                     p.x, p.y, p.theta);
    }
  }
  component::flush_writers(ctx, component::kFlushTimeout, pose);
  return 0;
}

}  // namespace wmr::odometry_app
