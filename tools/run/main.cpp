// wmr-run: runs a task file on the distributed system (robot, odometry, planner, controller,
// recorder, supervisor as processes on this host), then reports it from the recording exactly as
// `wmr sim --task FILE` reports its in-process run (same table, same JSON).
//
//   wmr-run TASK_FILE [--backend fastdds|cyclonedds] [--backend-of NAME=BACKEND]...
//           [--mode lockstep|realtime] [--driver emulator|serial]
//           [--profile ideal|supermario] [--seed N] [--set key=value]...
//           [--record FILE.db] [--json] [--domain N] [--robot NAME] [--quiet]
//           [--restart NAME,...] [--compose GROUP=NAME,NAME,...]...
//           [--hosts local|netns [--discovery peers|server] [--host-rate HOST=RATE]...]
//   wmr-run TASK_FILE --from-recording FILE.db [same options as the run]
//
// --hosts netns: the same processes on three hosts, each a network namespace of this machine with
// a private address, joined by a bridge (docs/DEPLOYMENT.md); the namespaces are removed at the
// end.
// --driver serial: the robot process drives the wheel boards of `wmr-board` over a fresh pty
// (docs/DRIVERS.md); the board's trace gives the truth columns (a real robot has no ground truth).
// Domain: --domain, else $WMR_DOMAIN, else a free one (150..199, its ports unused, held by a lock
// file in /tmp for the run). Component logs go to stderr, prefixed with their name (--quiet drops
// them). Exit code: 0 every step succeeded, 1 a step failed, 2 bad input, 3 a component died,
// 4 the recording is incomplete (the recorder could not write it all: a full disk), 130
// interrupted.

#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "launch/deployment.hpp"
#include "launch/launcher.hpp"
#include "launch/netns.hpp"
#include "run/recording.hpp"
#include "sim/report.hpp"
#include "wmr/component/component.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/config/fleet_file.hpp"
#include "wmr/config/run_settings.hpp"
#include "wmr/config/task_file.hpp"

namespace {

/// The run ended, but the recorder could not write all of it (docs/RELIABILITY.md).
constexpr int kRecordingIncomplete = 4;

namespace fs = std::filesystem;

struct Options {
  std::string task_file;
  std::string backend;
  std::vector<std::string> backend_of;
  std::string mode = "lockstep";
  std::string driver = "emulator";
  std::vector<std::string> board_args;  ///< --board-arg: more options of wmr-board (faults)
  std::vector<std::string> restart;     ///< --restart NAME: restart: on-failure for those
  std::vector<std::string> compose;     ///< --compose GROUP=a,b: those in one process
  std::string profile = "ideal";
  std::uint64_t seed = 1;
  std::vector<std::string> sets;
  std::string record;
  std::string from_recording;
  bool json = false;
  std::optional<std::string> domain;  ///< checked by component::parse_domain
  std::string robot = "mario";
  bool quiet = false;
  double grace_s = 3.0;
  std::string hosts = "local";          ///< local | netns
  std::string discovery = "peers";      ///< peers | server (Fast DDS discovery server)
  std::vector<std::string> host_rates;  ///< --host-rate HOST=RATE (netns)
  std::string secure;                   ///< --secure DIR: DDS Security (docs/SECURITY.md)
  std::string fleet_file;               ///< --fleet FILE (docs/FLEET.md)
  std::optional<wmr::config::Fleet> fleet;
};

/// --hosts netns: the three machines of a lab set-up, in network namespaces of this one.
const std::vector<wmr::launch::HostSpec> kNetnsHosts{
    {"robot", "10.77.0.1"}, {"control", "10.77.0.2"}, {"ops", "10.77.0.3"}};

wmr::launch::Deployment make_deployment(const Options& o, const wmr::task::Plan& plan,
                                        const wmr::sim::RunConfig& config,
                                        const fs::path& recording, const fs::path& run_dir) {
  const std::string pose = wmr::launch::shortest(plan.initial_pose.x) + "," +
                           wmr::launch::shortest(plan.initial_pose.y) + "," +
                           wmr::launch::shortest(plan.initial_pose.theta);
  std::vector<std::string> common{"--mode",  o.mode,   "--profile",
                                  o.profile, "--seed", std::to_string(o.seed)};
  if (o.fleet) {
    common.insert(common.begin(), {"--fleet", fs::absolute(o.fleet_file).string()});
  } else {
    common.insert(common.begin(), {"--robot", o.robot});
  }
  for (const auto& s : o.sets) {
    common.push_back("--set");
    common.push_back(s);
  }
  auto component = [&](std::string name, std::vector<std::string> args, bool exit_with = false) {
    wmr::launch::ComponentSpec c;
    c.executable = "wmr-" + name;
    c.name = std::move(name);
    c.args = common;
    c.args.insert(c.args.end(), args.begin(), args.end());
    c.exit_with = exit_with;
    return c;
  };
  wmr::launch::Deployment d;
  d.name = "run_" + plan.name;
  d.grace_s = o.grace_s;
  d.backend = o.backend;
  // The recorder first: the robot waits for it (a clock reader) before it starts.
  d.components.push_back(component("recorder", {"--out", recording.string()}));
  if (!o.fleet) {
    d.components.back().args.insert(d.components.back().args.end(),
                                    {"--task-file", fs::absolute(o.task_file).string()});
  }
  // A fleet's robots start where their task files (or the fleet file) say.
  d.components.push_back(component("odometry", {}));
  if (!o.fleet)
    d.components.back().args.insert(d.components.back().args.end(), {"--initial-pose", pose});
  // Real time: the estimate a restarted odometry goes on from (docs/RELIABILITY.md).
  if (o.mode == "realtime" && !o.fleet) {
    d.components.back().args.insert(d.components.back().args.end(),
                                    {"--state-file", (run_dir / "odometry.state").string()});
  }
  d.components.push_back(component("planner", {}));
  d.components.push_back(component("controller", {}));
  if (!o.fleet)
    d.components.back().args.insert(d.components.back().args.end(), {"--initial-pose", pose});
  d.components.back().ok_exit = {0, 1};  // 1: a step failed (the supervisor says so too)
  std::vector<std::string> supervisor;
  if (!o.fleet) supervisor.push_back(o.task_file);
  if (o.mode == "realtime") {
    // In real time a run that cannot progress (a network that carries too little) would wait
    // for ever: it fails once the plan's longest possible duration has passed 1.5 times over.
    double longest = 0.0;
    for (const auto& s : plan.steps) longest += s.end.max_duration_s;
    if (o.fleet) {
      for (const auto& r : o.fleet->robots) {
        double one = 0.0;
        for (const auto& s : r.plan.steps) one += s.end.max_duration_s;
        longest = std::max(longest, one);
      }
    }
    supervisor.insert(supervisor.end(),
                      {"--wall-timeout-s", wmr::launch::shortest(1.5 * longest + 10.0)});
  }
  d.components.push_back(component("supervisor", supervisor, /*exit_with=*/true));
  // The robot starts when its clock has 3 readers (controller, planner, recorder) and its
  // encoders 2 (odometry, recorder): a reader that matched late would miss period 0.
  // --report: the guard's final counters, written at the robot's exit (the recorder may stop
  // before the robot's last robot_status).
  std::vector<std::string> robot{"--wait-for", "3",        "--wait-for-encoders",
                                 "2",          "--report", (run_dir / "robot.json").string()};
  if (!o.fleet) robot.insert(robot.begin(), {"--initial-pose", pose});
  if (o.driver == "serial") {
    // The wheel boards on a pty of their own; the robot reaches it through a link in the run's
    // folder, reopening it until the board has made it (--reconnect).
    const std::string tty = (run_dir / "board.tty").string();
    wmr::launch::ComponentSpec b;
    b.name = "board";
    b.executable = "wmr-board";
    b.args = {"--link",         tty,
              "--profile",      o.profile,
              "--seed",         std::to_string(o.seed),
              "--initial-pose", pose,
              "--period-s",     wmr::launch::shortest(config.period_s),
              "--trace",        (run_dir / "board.jsonl").string()};
    if (o.mode == "lockstep") b.args.push_back("--lockstep");
    for (const auto& s : o.sets) {
      b.args.push_back("--set");
      b.args.push_back(s);
    }
    b.args.insert(b.args.end(), o.board_args.begin(), o.board_args.end());
    b.participant = false;  // no DDS: the supervisor does not wait for it
    d.components.insert(d.components.begin(), b);
    robot.insert(robot.begin(), {"--driver", "serial", "--device", tty, "--reconnect"});
  } else {
    robot.insert(robot.begin(), {"--driver", "emulator"});
  }
  d.components.push_back(component("robot", robot));
  for (auto& c : d.components) {
    if (std::find(o.restart.begin(), o.restart.end(), c.name) != o.restart.end()) {
      c.restart.mode = wmr::launch::RestartPolicy::Mode::kOnFailure;
    }
  }
  if (o.hosts == "netns") {
    // robot (+ its boards) on the robot; the control loop on a desk machine; the supervisor and
    // the recorder on a third.
    d.hosts = kNetnsHosts;
    for (auto& c : d.components) {
      c.host = c.name == "robot" || c.name == "board"           ? "robot"
               : c.name == "supervisor" || c.name == "recorder" ? "ops"
                                                                : "control";
    }
    if (o.discovery == "server") d.discovery_server = wmr::launch::DiscoveryServerSpec{"control"};
  }
  return d;
}

/// The board's true pose at the start of each control period (wmr-board --trace, JSON Lines: the
/// line of period k is written at its end), for the truth columns of a serial lockstep run, where
/// the board's period k is the system's.
std::map<std::uint64_t, wmr::Pose2> board_truth(const fs::path& trace, const wmr::Pose2& initial) {
  std::map<std::uint64_t, wmr::Pose2> out{{0, initial}};
  std::ifstream f(trace);
  if (!f) {
    throw std::runtime_error(trace.string() +
                             ": no board trace (a serial run's truth; wmr run --record keeps it "
                             "beside the recording)");
  }
  for (std::string line; std::getline(f, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || !j.contains("period") || !j.contains("x")) continue;
    out[j["period"].get<std::uint64_t>() + 1] = {j["x"].get<double>(), j["y"].get<double>(),
                                                 j["theta"].get<double>()};
  }
  return out;
}

/// Where a run's truth columns come from: the recorded ground truth (the emulator); for a serial
/// run, which has none on the bus, the board's trace `trace` in lockstep (its period k is the
/// system's), the estimate in real time (the board's periods are its own).
wmr::run::TruthSource truth_source(const Options& o, const wmr::task::Plan& plan,
                                   const fs::path& trace) {
  wmr::run::TruthSource t;
  if (o.driver != "serial") return t;
  if (o.mode == "lockstep") {
    t.by_period = board_truth(trace, plan.initial_pose);
  } else {
    t.estimate = true;
  }
  return t;
}

/// A fleet's recording, robot by robot: each robot's run as `wmr sim --task <its task> --seed
/// <seed + its index>` reports it (docs/FLEET.md). Exit 0 when every robot's task succeeded.
int report_fleet(const Options& o, const fs::path& recording, int supervisor_rc) {
  std::vector<wmr::sim::RunResult> results;
  bool all_ok = true;
  for (std::size_t i = 0; i < o.fleet->robots.size(); ++i) {
    const wmr::config::FleetRobot& robot = o.fleet->robots[i];
    const auto config =
        wmr::config::build_run_config(o.profile, o.seed + robot.seed_offset, o.sets);
    auto rebuilt = wmr::run::rebuild(recording, {robot.name, o.fleet->name, i}, robot.plan, config,
                                     o.mode == "lockstep");
    for (const auto& w : rebuilt.warnings) {
      std::cerr << "wmr run: warning: " << robot.name << ": " << w << "\n";
    }
    all_ok = all_ok && rebuilt.result.ok;
    results.push_back(std::move(rebuilt.result));
  }
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
      j.push_back({{"robot", o.fleet->robots[i].name}, {"run", wmr::report::to_json(results[i])}});
    }
    std::cout << j.dump(2) << "\n";
  } else {
    // The table names each row by its robot (its task is in the fleet file).
    for (std::size_t i = 0; i < results.size(); ++i) {
      results[i].plan.name = o.fleet->robots[i].name;
    }
    std::cout << wmr::report::table(results);
  }
  if (all_ok != (supervisor_rc == 0)) {
    std::cerr << "wmr run: the supervisor's exit code (" << supervisor_rc
              << ") disagrees with the recording\n";
  }
  return all_ok ? 0 : 1;
}

int run(Options& o) {
  // Everything is checked before anything starts.
  wmr::task::Plan plan;
  wmr::sim::RunConfig config;
  try {
    if (o.task_file.empty() == o.fleet_file.empty()) {
      std::cerr << "wmr run: give a task file or --fleet FILE (one of the two)\n";
      return 2;
    }
    if (!o.fleet_file.empty()) {
      o.fleet = wmr::config::load_fleet_file(o.fleet_file);
      plan = o.fleet->robots.front().plan;
      plan.name = o.fleet->name;
    } else {
      plan = wmr::config::load_task_file(o.task_file);
    }
    config = wmr::config::build_run_config(o.profile, o.seed, o.sets);
  } catch (const std::exception& e) {
    std::cerr << "wmr run: " << e.what() << "\n";
    return 2;
  }
  if (o.fleet && o.driver != "emulator") {
    std::cerr << "wmr run: --fleet with --driver " << o.driver
              << ": a fleet's robots are emulated (docs/FLEET.md)\n";
    return 2;
  }
  if (!o.board_args.empty() && o.driver != "serial") {
    std::cerr << "wmr run: --board-arg " << o.board_args.front()
              << ": only with --driver serial (it is an option of wmr-board)\n";
    return 2;
  }
  wmr::launch::LaunchOptions lo;
  lo.exe_dir = wmr::launch::self_dir();
  lo.out = stderr;
  if (!o.secure.empty()) lo.secure_dir = fs::absolute(o.secure).string();
  for (const auto& b : o.backend_of) {
    const auto eq = b.find('=');
    const std::string value = eq == std::string::npos ? "" : b.substr(eq + 1);
    if (eq == std::string::npos || (value != "fastdds" && value != "cyclonedds")) {
      std::cerr << "wmr run: --backend-of '" << b << "': expected NAME=fastdds|cyclonedds\n";
      return 2;
    }
    lo.backend_of[b.substr(0, eq)] = value;
  }
  if (o.domain) {
    lo.domain = wmr::component::parse_domain(*o.domain, "--domain");
  } else if (const char* env = std::getenv("WMR_DOMAIN"); env != nullptr && *env != '\0') {
    lo.domain = wmr::component::parse_domain(env, "WMR_DOMAIN");
  } else {
    lo.domain = wmr::launch::pick_free_domain(150, 199);
  }

  if (o.driver == "serial" && o.mode == "lockstep" &&
      ((config.uplink && config.uplink->stationary_loss() > 0.0) ||
       (config.downlink && config.downlink->stationary_loss() > 0.0))) {
    std::cerr << "wmr run: --driver serial in lockstep: the radio loses no frames there (a pty "
                 "loses no bytes, and wmr-board --lockstep models no loss), so the radio.* loss "
                 "settings would make it differ from wmr sim; use --mode realtime with "
                 "--board-arg=--drop-bytes=P for a lossy serial link\n";
    return 2;
  }
  if (o.fleet && !o.from_recording.empty()) return report_fleet(o, o.from_recording, 0);
  if (!o.from_recording.empty()) {
    // Report a recording again (the options must be those of its run: profile, seed, --set).
    auto rebuilt = wmr::run::rebuild(
        o.from_recording, {o.robot, o.robot, 0}, plan, config, o.mode == "lockstep",
        truth_source(o, plan, fs::path(o.from_recording).replace_extension(".board.jsonl")));
    for (const auto& w : rebuilt.warnings) std::cerr << "wmr run: warning: " << w << "\n";
    const auto& r = rebuilt.result;
    std::cout << (o.json ? wmr::report::to_json(r).dump(2) + "\n" : wmr::report::table({r}));
    return r.ok ? 0 : 1;
  }
  // The run's folder (deployment, launch log; the recording unless --record) is temporary.
  std::string tmpl = (fs::temp_directory_path() / "wmr-run-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  const fs::path rec_dir = tmpl;
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{rec_dir};
  fs::path recording = rec_dir / "recording.db";
  if (!o.record.empty()) {
    recording = fs::absolute(o.record);
    if (fs::exists(recording)) {
      std::cerr << "wmr run: --record " << o.record
                << ": the file exists (a recording is never overwritten); remove it or choose "
                   "another name\n";
      return 2;
    }
    if (!recording.parent_path().empty()) fs::create_directories(recording.parent_path());
  }

  auto d = make_deployment(o, plan, config, recording, rec_dir);
  for (const auto& r : o.restart) {
    if (std::none_of(d.components.begin(), d.components.end(),
                     [&](const auto& c) { return c.name == r; })) {
      std::string names;
      for (const auto& c : d.components) names += (names.empty() ? "" : ", ") + c.name;
      std::cerr << "wmr run: --restart '" << r << "': no such component; expected one of: " << names
                << "\n";
      return 2;
    }
  }
  try {
    wmr::launch::compose(d, o.compose);  // after --restart: it names components
  } catch (const std::invalid_argument& e) {
    std::cerr << "wmr run: " << e.what() << "\n";
    return 2;
  }
  for (const auto& [name, backend] : lo.backend_of) {
    if (std::none_of(d.components.begin(), d.components.end(),
                     [&](const auto& c) { return c.name == name; })) {
      std::string names;
      for (const auto& c : d.components) names += (names.empty() ? "" : ", ") + c.name;
      std::cerr << "wmr run: --backend-of '" << name << "=" << backend
                << "': no such process (a composed component takes its process's backend); "
                   "expected one of: "
                << names << "\n";
      return 2;
    }
  }

  // --hosts netns: a namespace per host, removed on every way out of this function.
  std::optional<wmr::launch::NetnsSet> netns;
  if (o.hosts == "netns") {
    std::vector<wmr::launch::NetnsHost> hosts;
    for (const auto& h : d.hosts) hosts.push_back({h.name, h.address});
    netns.emplace("wmrn" + std::to_string(*lo.domain), hosts);
    netns->up();
    for (const auto& r : o.host_rates) {
      const auto eq = r.find('=');
      if (eq == std::string::npos) {
        throw std::invalid_argument("--host-rate '" + r + "': expected HOST=RATE");
      }
      netns->set_rate(r.substr(0, eq), {wmr::launch::parse_rate(r.substr(eq + 1))});
    }
    lo.netns_of = netns->namespaces();
  }
  {
    std::ofstream f(rec_dir / "deployment.yaml");
    f << "# generated by wmr run (domain " << *lo.domain << ")\n" << wmr::launch::to_yaml(d);
  }
  // --quiet: the components' lines go to DIR/launch.log, shown only when the run breaks.
  const fs::path log_path = rec_dir / "launch.log";
  std::FILE* log = nullptr;
  if (o.quiet) {
    log = std::fopen(log_path.c_str(), "w");
    if (log != nullptr) lo.out = log;
  }
  std::vector<wmr::launch::ProcessStats> stats;
  lo.stats = &stats;
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = wmr::launch::run_deployment(d, lo);
  std::vector<std::pair<std::string, wmr::launch::NetnsSet::LinkBytes>> link_bytes;
  if (netns) {
    for (const auto& h : d.hosts) link_bytes.emplace_back(h.name, netns->link_bytes(h.name));
    netns.reset();  // the namespaces go now, also when the report below fails
  }
  if (o.driver == "serial" && !o.record.empty()) {
    // The board's trace (its true pose, frames and timings) beside the kept recording.
    std::error_code ec;
    fs::copy_file(rec_dir / "board.jsonl", fs::path(recording).replace_extension(".board.jsonl"),
                  fs::copy_options::overwrite_existing, ec);
  }
  if (!o.record.empty()) {
    // The robot's report (guard counters, watchdog events, latencies) beside the kept recording.
    std::error_code ec;
    fs::copy_file(rec_dir / "robot.json", fs::path(recording).replace_extension(".robot.json"),
                  fs::copy_options::overwrite_existing, ec);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (log != nullptr) std::fclose(log);
  if (rc != 0 && rc != 1) {
    if (log != nullptr) {
      std::ifstream f(log_path);
      std::vector<std::string> lines;
      for (std::string line; std::getline(f, line);) lines.push_back(line);
      const std::size_t from = lines.size() > 40 ? lines.size() - 40 : 0;
      for (std::size_t i = from; i < lines.size(); ++i) std::cerr << lines[i] << "\n";
    }
    std::cerr << "wmr run: the deployment ended with " << rc
              << (rc == wmr::launch::kComponentDied ? " (a component died)" : "") << "\n";
    return rc;
  }
  // The recorder could not write the whole run (a full disk, an I/O error: it said which file
  // and why above): no report, exit 4 (the supervisor's exit code is said).
  for (const auto& st : stats) {
    if (st.name == "recorder" && (!WIFEXITED(st.status) || WEXITSTATUS(st.status) != 0)) {
      std::cerr << "wmr run: the recording " << recording.string()
                << " is incomplete (the recorder "
                << (WIFEXITED(st.status) ? "exited with " + std::to_string(WEXITSTATUS(st.status))
                                         : std::string("was killed"))
                << "; its errors above say why): no report; the supervisor's exit code was " << rc
                << "\n";
      return kRecordingIncomplete;
    }
  }
  if (o.fleet) {
    std::cerr << "wmr run: fleet " << o.fleet->name << " (" << o.fleet->robots.size()
              << " robots) in " << o.mode << " mode, domain " << *lo.domain << ": " << wall
              << " s wall\n";
    return report_fleet(o, recording, rc);
  }
  std::optional<wmr::run::Rebuilt> rebuilt_or;
  try {
    rebuilt_or =
        wmr::run::rebuild(recording, {o.robot, o.robot, 0}, plan, config, o.mode == "lockstep",
                          truth_source(o, plan, rec_dir / "board.jsonl"));
  } catch (const std::exception& e) {
    if (rc == 0) throw;
    // The supervisor failed before the task began (it said why above, e.g. a component
    // never discovered): a failed run, not bad input.
    std::cerr << "wmr run: the task did not run (" << e.what()
              << "); the supervisor's error above says why\n";
    return rc;
  }
  auto& rebuilt = *rebuilt_or;
  for (const auto& w : rebuilt.warnings) std::cerr << "wmr run: warning: " << w << "\n";
  auto& r = rebuilt.result;
  if (std::ifstream rf(rec_dir / "robot.json"); rf) {
    try {
      const auto c = nlohmann::json::parse(rf).at("commands");
      r.guard = {c.at("accepted"),        c.at("non_finite"), c.at("out_of_range"),
                 c.at("out_of_sequence"), c.at("stale"),      c.at("watchdog_stops"),
                 c.at("estopped"),        c.at("limited")};
    } catch (const nlohmann::json::exception& e) {
      std::cerr << "wmr run: warning: the robot's report: " << e.what() << "\n";
    }
  }
  std::cout << (o.json ? wmr::report::to_json(r).dump(2) + "\n" : wmr::report::table({r}));
  std::cerr << "wmr run: " << plan.name << " in " << o.mode << " mode, domain " << *lo.domain
            << ": " << r.trace.size() << " periods in " << wall << " s wall\n";
  for (const auto& [host, b] : link_bytes) {
    const double periods = std::max<double>(1.0, static_cast<double>(r.trace.size()));
    std::cerr << "wmr run: host " << host << " link: sent " << b.tx << " B, received " << b.rx
              << " B (" << static_cast<long>(static_cast<double>(b.tx) / periods) << " + "
              << static_cast<long>(static_cast<double>(b.rx) / periods) << " B per period)\n";
  }
  if (r.ok != (rc == 0)) {
    std::cerr << "wmr run: the supervisor's exit code (" << rc
              << ") disagrees with the recording\n";
  }
  return r.ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmr-run: a task file on the distributed system, reported as wmr sim reports it"};
  Options o;
  auto* task_opt = app.add_option("task_file", o.task_file, "task file (deploy/tasks/*.yaml)");
  app.add_option("--fleet", o.fleet_file,
                 "FILE: run a fleet (deploy/fleets/*.yaml, docs/FLEET.md): every robot its own "
                 "task; reported robot by robot")
      ->excludes(task_opt);
  app.add_option("--backend", o.backend, "DDS backend of every component")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--backend-of", o.backend_of,
                 "NAME=BACKEND for one component (robot, odometry, planner, controller, "
                 "recorder, supervisor); repeatable");
  app.add_option("--mode", o.mode, "lockstep | realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--driver", o.driver,
                 "emulator | serial (the wheel boards of wmr-board over a pty: docs/DRIVERS.md)")
      ->check(CLI::IsMember({"emulator", "serial"}))
      ->capture_default_str();
  app.add_option("--restart", o.restart,
                 "restart: on-failure (3 tries, backoff 0.2 s doubling) for these components "
                 "(docs/RELIABILITY.md)")
      ->delimiter(',');
  app.add_option("--compose", o.compose,
                 "GROUP=NAME,NAME,...: these components in one process, wmr-compose, with "
                 "intra-process delivery (docs/DEPLOYMENT.md); repeatable");
  app.add_option("--board-arg", o.board_args,
                 "--driver serial: one more option of wmr-board, e.g. --board-arg=--unplug-at=3 "
                 "(repeatable; faults in real time only)");
  app.add_option("--profile", o.profile, "robot profile: ideal | supermario")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the emulator and the radio")
      ->capture_default_str()
      ->transform(wmr::config::cli::integer(0, UINT64_MAX));
  app.add_option("--set", o.sets, "run configuration override key=value (repeatable)");
  app.add_option("--secure", o.secure,
                 "DDS Security for every component: a folder of tools/wmr security init");
  app.add_option("--record", o.record, "keep the recording in FILE.db (docs/TELEMETRY.md)");
  app.add_flag("--json", o.json, "print the run as JSON (as wmr sim --json)");
  app.add_option("--from-recording", o.from_recording,
                 "start nothing: report the recording FILE.db (a --record of an earlier run "
                 "with the same options)");
  app.add_option("--domain", o.domain,
                 "DDS domain id 0..232 (default $WMR_DOMAIN, else a free one)");
  app.add_option("--robot", o.robot, "robot name")->capture_default_str();
  app.add_flag("--quiet", o.quiet,
               "components' log lines to the recording's launch.log (shown if the run breaks)");
  app.add_option("--grace-s", o.grace_s, "SIGINT → SIGKILL grace when stopping")
      ->capture_default_str()
      ->check(wmr::config::cli::number(0, 60, "s"));
  app.add_option("--hosts", o.hosts,
                 "local: every component on this host; netns: on three hosts (robot; controller, "
                 "planner, odometry; supervisor, recorder) in network namespaces (needs root; "
                 "docs/DEPLOYMENT.md)")
      ->check(CLI::IsMember({"local", "netns"}))
      ->capture_default_str();
  app.add_option("--discovery", o.discovery,
                 "--hosts netns: peers (unicast to every host) or server (a Fast DDS discovery "
                 "server on the control host)")
      ->check(CLI::IsMember({"peers", "server"}))
      ->capture_default_str();
  app.add_option("--host-rate", o.host_rates,
                 "--hosts netns: HOST=RATE caps a host's link both ways (tc tbf), e.g. "
                 "robot=64kbit (repeatable)");
  CLI11_PARSE(app, argc, argv);
  if (o.hosts != "netns" && (o.discovery != "peers" || !o.host_rates.empty())) {
    std::cerr << "wmr run: --discovery and --host-rate need --hosts netns\n";
    return 2;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "wmr run: " << e.what() << "\n";
    return 2;
  }
}
