// wmr-recorder: records every topic of the robot(s) into one recording (docs/TELEMETRY.md).
//
//   wmr-recorder --out FILE.db [--topics NAME|PATTERN,...] [--split-mb N] [--split-s S]
//                [--task-file FILE] [--deployment FILE] [common options]
//
// In: every topic of kTopicTable for each --robot (or those --topics names: a suffix such as
// `pose`, `robot/suffix`, or a glob such as `control_*`). Out: FILE.db, SQLite in WAL mode, one
// table per topic, a metadata table (backend, mode, profile, seed, settings, limits, task file and
// its text, the steps' laws and gains, git revision, start and end time) and per topic its
// sample count and seq gaps. Committed every 200 ms: killed, it loses at most that.
//
// SIGINT/SIGTERM: it keeps reading until the run's last period is in (when an idle task said
// which that is: its ground truth and the status that ended it) or nothing came for 200 ms (at
// most 1 s), then commits, writes the end time and
// prints the seq gaps per topic.
//
// It never aborts (docs/RELIABILITY.md): a commit that fails (disk full, a file-size limit, an
// I/O error, the file locked by another process) is logged naming the file and tried again every
// commit period, the samples held in memory meanwhile (at most 1,000,000, then dropped and
// counted); a split target that exists ends the splitting, the recording goes on in the current
// part. It goes on reading every topic, so that no writer waits for it (in lockstep the writers
// are reliable keep-all and would). Exit code 1 when the recording is incomplete (a sample
// dropped, or the last commit failed), after it closed the file with what was committed.
// --durable: synchronous=FULL (a committed sample survives a power cut; its cost is in
// docs/PERFORMANCE.md). Started again by the launcher ($WMR_RESTART), it continues FILE.db in a
// new part linked after the last one (docs/RELIABILITY.md).
//
// Lockstep: the clock readers are created last, once every other reader has matched a writer
// (or --match-timeout-s passed), so that a robot waiting for its clock readers starts only when
// the recorder knows every writer: what a writer sends before it learns of the reader comes with
// its transient-local history when it does (no fixed wait, docs/COMPONENTS.md). Every per-period
// topic is then reliable keep-all (Context::qos): the recording has every sample. robot_status is
// not waited for (a robot that does not publish it must not hold the start back by
// --match-timeout-s; it is transient local, so a reader matched late still gets the newest), and
// its samples do not keep the drain going: it is not per period. The same for emergency_stop
// (state, latched: written only when an operator raises or releases it).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "recorder_app.hpp"
#include "wmr/bus/bus.hpp"
#include "wmr/component/component.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/config/task_file.hpp"
#include "wmr/telemetry/writer.hpp"

namespace {

namespace fs = std::filesystem;
namespace bus = wmr::bus;
namespace telemetry = wmr::telemetry;
using SteadyClock = std::chrono::steady_clock;

struct Options {
  std::string out;
  std::vector<std::string> topics;
  std::string task_file;
  std::string deployment;
  double split_mb = 0.0;
  double split_s = 0.0;
  double match_timeout_s = 10.0;
  bool durable = false;
};

/// The run's end as far as the recorder can tell (from the supervisor's idle tasks): once every
/// robot recorded has its idle task, the last of their ends.
struct EndTracker {
  explicit EndTracker(std::size_t count) : robots(count) {}
  /// Robot `robot`'s idle task: its last step ended at `final`.
  void idle(std::string_view robot, std::int64_t final) {
    const std::lock_guard lock(mutex);
    finals[std::string(robot)] = final;
    if (finals.size() < robots) return;
    std::int64_t last = -1;
    for (const auto& [_, f] : finals) last = std::max(last, f);
    final_period.store(last);
  }
  const std::size_t robots;
  std::mutex mutex;
  std::map<std::string, std::int64_t> finals;  ///< by robot
  std::atomic<std::int64_t> final_period{-1};  ///< period of the last step's end, every robot's
  std::atomic<std::int64_t> truth_seq{-1};     ///< newest ground_truth seq
  std::atomic<std::int64_t> end_status{-1};    ///< period of the newest succeeded/failed status
};

/// One recorded topic: a reader whose samples go into the recording.
class TopicRecorder {
 public:
  virtual ~TopicRecorder() = default;
  virtual void close_reader() = 0;
  [[nodiscard]] virtual std::int32_t matched() const = 0;
  [[nodiscard]] std::int64_t last_sample_ns() const { return last_sample_ns_.load(); }

  std::string name;  ///< robot/suffix
  std::size_t id = 0;
  /// robot_status: its writer is not waited for before the lockstep clock readers, and its
  /// samples do not keep the drain going (it is not per period and may never come).
  bool is_status = false;

 protected:
  std::atomic<std::int64_t> last_sample_ns_{0};  ///< steady clock
};

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now().time_since_epoch())
      .count();
}

template <bus::Message T>
class TypedRecorder final : public TopicRecorder {
 public:
  TypedRecorder(bus::Participant& p, telemetry::RecordingWriter& out, const std::string& robot,
                std::string_view suffix, std::string_view qos, EndTracker& end)
      : out_(out), end_(end) {
    name = robot + "/" + std::string(suffix);
    id = out.add_topic(telemetry::topic_spec<T>(robot, std::string(suffix), std::string(qos)));
    reader_.emplace(p, bus::topic_name(robot, suffix), qos);
    reader_->on_data([this](const T& m, const bus::SampleInfo&) { on_sample(m); });
  }
  ~TypedRecorder() override { close_reader(); }
  void close_reader() override { reader_.reset(); }
  [[nodiscard]] std::int32_t matched() const override { return reader_ ? reader_->matched() : 0; }

 private:
  void on_sample(const T& m) {
    out_.append_message(id, telemetry::now_ns(), m);
    if constexpr (std::is_same_v<T, bus::GroundTruth>) {
      end_.truth_seq.store(std::max(end_.truth_seq.load(), static_cast<std::int64_t>(m.seq)));
    }
    if constexpr (std::is_same_v<T, bus::Task>) {
      if (m.kind == bus::TaskKind::kIdle && m.task_id != 0) {
        end_.idle(m.robot.view(), static_cast<std::int64_t>(m.start_period) - 1);
      }
    }
    if constexpr (std::is_same_v<T, bus::TaskStatus>) {
      if (m.state == bus::TaskState::kSucceeded || m.state == bus::TaskState::kFailed) {
        end_.end_status.store(std::max(end_.end_status.load(), std::int64_t{m.period}));
      }
    }
    last_sample_ns_.store(steady_ns());
  }

  telemetry::RecordingWriter& out_;
  EndTracker& end_;
  std::optional<bus::Reader<T>> reader_;
};

std::unique_ptr<TopicRecorder> make_recorder(bus::Participant& p, telemetry::RecordingWriter& out,
                                             const std::string& robot, const bus::TopicInfo& info,
                                             std::string_view qos, EndTracker& end) {
  return bus::dispatch(info.kind, [&]<class T>() -> std::unique_ptr<TopicRecorder> {
    return std::make_unique<TypedRecorder<T>>(p, out, robot, info.suffix, qos, end);
  });
}

/// The reader QoS that matches a topic's writers and loses nothing. The topics that are not per
/// period (task, task_status, robot_status, emergency_stop), in both modes: `command` (reliable,
/// keep last 64, transient local: a late recorder still gets the tasks and the newest robot
/// status; it matches robot_status's keep-last-1 `state` writers, which differ from it in depth
/// only). The per-period topics: in lockstep the topic's own (reliable keep-all `lockstep`); in
/// real time `command` for clock, the best-effort `radio` for wheel_cmd and encoders, and
/// `telemetry` (reliable, deep) for the rest, also for the keep-last-1 `state` topics.
std::string_view reader_qos(const bus::TopicInfo& info, const wmr::component::Context& ctx) {
  if (!info.per_period) return bus::qos::kCommand;
  if (ctx.options.mode == wmr::component::Mode::kLockstep) return ctx.qos(info.suffix);
  if (info.profile == bus::qos::kCommand || info.profile == bus::qos::kRadio) return info.profile;
  return bus::qos::kTelemetry;
}

std::string git_revision() {
#ifdef WMR_SOURCE_DIR
  const std::string cmd = std::string("git -C '") + WMR_SOURCE_DIR +
                          "' describe --always --dirty --abbrev=12 2>/dev/null";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return "";
  char buf[128] = {};
  std::string out;
  if (std::fgets(buf, sizeof buf, p) != nullptr) out = buf;
  ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
#else
  return "";
#endif
}

std::string step_kind(wmr::task::StepKind k) {
  switch (k) {
    case wmr::task::StepKind::kTrack:
      return "track";
    case wmr::task::StepKind::kPosture:
      return "posture";
    case wmr::task::StepKind::kWait:
      return "wait";
  }
  return "?";
}

/// The recording's metadata (docs/TELEMETRY.md).
std::map<std::string, std::string> metadata(const wmr::component::Context& ctx, const Options& o) {
  const auto& c = ctx.options;
  const auto& limits = ctx.run_config.command_path.limits;
  std::map<std::string, std::string> m = {
      {"backend", std::string(ctx.participant->backend())},
      {"domain", std::to_string(ctx.participant->domain_id())},
      {"mode", std::string(wmr::component::to_string(c.mode))},
      {"profile", c.profile},
      {"seed", std::to_string(c.seed)},
      {"sets", nlohmann::json(c.sets).dump()},
      {"period_s", nlohmann::json(ctx.run_config.period_s).dump()},
      {"v_max", nlohmann::json(limits.v_max_mps).dump()},
      {"omega_max", nlohmann::json(limits.omega_max_radps).dump()},
      {"robots", nlohmann::json(c.robots).dump()},
      {"deployment", o.deployment},
      {"task_file", o.task_file},
      {"task_yaml", ""},
      {"laws", "[]"},
      {"git_revision", git_revision()}};
  if (!o.task_file.empty()) {
    std::ifstream f(o.task_file);
    if (!f) throw std::invalid_argument("--task-file " + o.task_file + ": cannot read it");
    std::ostringstream text;
    text << f.rdbuf();
    m["task_yaml"] = text.str();
    const auto plan = wmr::config::load_task_file(o.task_file);
    nlohmann::json laws = nlohmann::json::array();
    for (const auto& step : plan.steps) {
      nlohmann::json params = nlohmann::json::object();
      for (const auto& [k, v] : step.task.params) params[k] = v;
      laws.push_back({{"label", step.label},
                      {"kind", step_kind(step.kind)},
                      {"law", step.task.law},
                      {"params", params}});
    }
    m["laws"] = laws.dump();
  }
  return m;
}

/// --out FILE.db, or --out DIR/ (or an existing folder): DIR/<deployment or "run">-<UTC time>.db,
/// so that a deployment can be launched again without overwriting its last recording.
fs::path recording_path(const Options& o) {
  const fs::path out(o.out);
  if (o.out.empty()) throw std::invalid_argument("--out: expected FILE.db or DIR/");
  if (o.out.back() != '/' && !fs::is_directory(out)) return out;
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
  const std::string name = o.deployment.empty() ? "run" : fs::path(o.deployment).stem().string();
  return out / (name + "-" + stamp + ".db");
}

int record(wmr::component::Context& ctx, const Options& o) {
  wmr::component::check_topic_patterns(o.topics, ctx.topic_prefixes());
  telemetry::WriterOptions wo;
  if (!(std::isfinite(o.split_mb) && o.split_mb >= 0.0)) {
    throw std::invalid_argument("--split-mb " + std::to_string(o.split_mb) + ": expected ≥ 0");
  }
  wo.split_bytes = static_cast<std::uint64_t>(o.split_mb * 1024.0 * 1024.0);
  wo.split_s = o.split_s;
  wo.durable = o.durable;
  // Started again by the launcher: the recording goes on in a new part after the killed one.
  wo.continue_existing = ctx.options.restart != 0;
  if (const char* run = std::getenv("WMR_RUN_ID"); run != nullptr) wo.run_id = run;
  // A file-size limit (ulimit -f) makes a write fail like a full disk, instead of a kill.
  ::signal(SIGXFSZ, SIG_IGN);
  telemetry::RecordingWriter out(recording_path(o), metadata(ctx, o), wo);
  const bool lockstep = ctx.options.mode == wmr::component::Mode::kLockstep;
  EndTracker end(ctx.options.robots.size());
  std::vector<std::unique_ptr<TopicRecorder>> recs;
  auto add_topics = [&](bool clocks) {
    for (const auto& robot : ctx.topic_prefixes()) {
      for (const auto& info : bus::kTopicTable) {
        if ((info.kind == bus::MessageKind::kClock) != clocks) continue;
        if (!wmr::component::topic_chosen(o.topics, robot, info.suffix)) continue;
        recs.push_back(
            make_recorder(*ctx.participant, out, robot, info, reader_qos(info, ctx), end));
        // Not waited for: robot_status, and emergency_stop (nobody writes it unless it is raised).
        recs.back()->is_status = info.kind == bus::MessageKind::kRobotStatus ||
                                 info.kind == bus::MessageKind::kEmergencyStop;
      }
    }
  };
  add_topics(false);
  if (lockstep) {
    const auto deadline =
        SteadyClock::now() + std::chrono::milliseconds(static_cast<long>(o.match_timeout_s * 1e3));
    for (;;) {
      std::string missing;
      for (const auto& r : recs) {
        if (!r->is_status && r->matched() < 1) missing += (missing.empty() ? "" : ", ") + r->name;
      }
      if (missing.empty()) break;
      if (SteadyClock::now() >= deadline || wmr::component::stop_requested()) {
        ctx.log->warn("no writer yet for {}: recording anyway", missing);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  add_topics(true);
  ctx.log->info("recording {} topics into {}", recs.size(), out.parts().front().string());

  // The first error of an outage, then every 5 s while it lasts, and its end.
  std::uint64_t errors_said = 0;
  bool failing = false;
  auto said_at = SteadyClock::now();
  auto say_health = [&] {
    const telemetry::WriterHealth h = out.health();
    const bool again = h.errors > errors_said;
    if (again && (!failing || SteadyClock::now() - said_at >= std::chrono::seconds(5))) {
      ctx.log->error("recording: {}{}", h.error,
                     h.dropped != 0 ? fmt::format("; {} samples dropped", h.dropped) : "");
      errors_said = h.errors;
      said_at = SteadyClock::now();
    }
    if (failing && !h.failing) ctx.log->warn("recording: commits succeed again, nothing held");
    failing = h.failing;
  };
  while (!wmr::component::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    say_health();
  }
  // Drain: the last samples of the run may still be on their way, or in the readers' histories
  // (a recorder behind a fleet lags by many periods).
  // Lockstep: every writer ends with component::flush_writers, which waits until this recorder
  // has acknowledged each sample, and only then leaves. So once every per-period topic's writers
  // have left and the readers have gone quiet (their histories delivered), nothing is missing.
  // A vendor may see another's participant leave only at its lease's end (Fast DDS a Cyclone
  // one): once the run's end is in, 200 ms of silence also ends it.
  // Real time: once the run's end is in (the last period's ground truth and the status that
  // ended it) and the readers are quiet; without a known end, once nothing came for 200 ms; a
  // writer that never stops is cut after 1 s.
  const std::int64_t drain_start = steady_ns();
  for (;;) {
    const std::int64_t now = steady_ns();
    std::int64_t newest = drain_start;
    bool writers_left = true;
    for (const auto& r : recs) {
      newest = std::max(newest, r->last_sample_ns());
      if (!r->is_status) writers_left = writers_left && r->matched() == 0;
    }
    const std::int64_t quiet = now - newest;
    const std::int64_t fin = end.final_period.load();
    const bool end_in = fin >= 0 && end.truth_seq.load() >= fin && end.end_status.load() >= fin;
    if (lockstep) {
      if (writers_left && quiet >= 20'000'000) break;
      if (end_in && quiet >= 200'000'000) break;
      // Every writer gone: what is left is this recorder's own backlog, up to 2.5 s (inside the
      // launcher's grace of 3 s). A writer that stays (one that is not the run's) cuts it at 1 s.
      if (now - drain_start >= (writers_left ? 2'500'000'000 : 1'000'000'000)) break;
    } else {
      if (end_in && quiet >= 20'000'000) break;
      if (quiet >= 200'000'000 || now - drain_start >= 1'000'000'000) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (auto& r : recs) r->close_reader();
  say_health();
  int rc = 0;
  try {
    out.close();
  } catch (const telemetry::RecordingError& e) {
    ctx.log->error("recording incomplete: {}", e.what());
    rc = 1;
  }
  if (const auto h = out.health(); h.dropped != 0) {
    ctx.log->error("recording incomplete: {} samples dropped while the disk failed ({})", h.dropped,
                   h.error);
    rc = 1;
  }
  std::uint64_t total = 0;
  std::uint64_t committed = 0;
  std::ostringstream gaps;
  for (const auto& r : recs) {
    const auto c = out.counters(r->id);
    total += c.samples;
    committed += c.committed;
    gaps << " " << r->name << "=" << c.samples << "/" << c.seq_gaps;
  }
  if (committed == total) {
    ctx.log->info("{} samples recorded in {} (topic=samples/seq gaps):{}", total,
                  out.parts().front().string(), gaps.str());
  } else {
    ctx.log->error("{} of {} samples received are in {} (topic=received/seq gaps):{}", committed,
                   total, out.parts().front().string(), gaps.str());
  }
  return rc;
}

}  // namespace

int wmr::recorder_app::main(int argc, char** argv) {
  Options o;
  return wmr::component::run_main(
      "recorder", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--out", o.out,
                       "the recording: FILE.db, or DIR/ for DIR/<name>-<UTC time>.db (never "
                       "overwritten)")
            ->required();
        app.add_option("--topics", o.topics,
                       "topics to record: suffix, robot/suffix or glob pattern (default: all)")
            ->delimiter(',');
        app.add_option("--split-mb", o.split_mb, "start a new part past this size (0: never)")
            ->capture_default_str()
            ->check(wmr::config::cli::number(0, 1e6, "MiB"));
        app.add_option("--split-s", o.split_s, "start a new part after this long (0: never)")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
        app.add_option("--task-file", o.task_file,
                       "the task file of the run (its text and laws go into the metadata)");
        app.add_option("--deployment", o.deployment, "the deployment file (for the metadata)");
        app.add_flag("--durable", o.durable,
                     "synchronous=FULL: a committed sample survives a power cut (slower commits)");
        app.add_option("--match-timeout-s", o.match_timeout_s,
                       "lockstep: wait this long for every topic's writer before the clock")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
      },
      [&](wmr::component::Context& ctx) { return record(ctx, o); },
      {.several = true, .fleet = true});
}
