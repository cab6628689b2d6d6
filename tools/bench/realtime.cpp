// wmr-bench-realtime (tools/wmr bench realtime): the local deployment (recorder, odometry, planner,
// controller, supervisor, robot) in real time for N control cycles, then what it cost:
//   - sense-to-actuate latency, measured inside wmr-robot on its monotonic clock: encoders{k}
//     written → the wheel_cmd{k} answering it handed to the robot core (the emulated radio
//     modem's delay is not in it: it lives in emulated time), median / p99 / max;
//   - wake-up jitter of the robot's period loop (wake-up − absolute deadline): the robot is the
//     only process that loops on deadlines (the others react to samples);
//   - CPU time (user + sys, /proc/PID/stat) and peak RSS (VmHWM, /proc/PID/status) per process.
//
//   wmr-bench-realtime [--task deploy/tasks/eight_matched.yaml] [--cycles 2000]
//                      [--profile ideal|supermario] [--backend fastdds|cyclonedds] [--set k=v]...
//                      [--domain N] [--json] [--no-recorder] [--log FILE]
//                      [--compose GROUP=NAME,NAME,...]... [--realtime NAME:SETTINGS]...
//
// The run ends when the robot has run --cycles periods after its first accepted command
// (wmr-robot --max-served-periods; it is the deployment's exit_with): the periods before, while
// discovery completes, are not measured. Exit code: 0 done, 1 fewer cycles than asked or no latency
// sample, 2 bad input, 3 a component died.
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "launch/deployment.hpp"
#include "launch/launcher.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/config/run_settings.hpp"
#include "wmr/config/task_file.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Options {
  std::string secure;  ///< --secure DIR: DDS Security (docs/SECURITY.md)
  std::string task_file;
  std::uint32_t cycles = 2000;
  std::string profile = "ideal";
  std::string backend;
  std::vector<std::string> sets;
  std::optional<unsigned> domain;
  bool json = false;
  bool no_recorder = false;
  std::string log_file;
  std::vector<std::string> compose;   ///< --compose GROUP=a,b (wmr-compose)
  std::vector<std::string> realtime;  ///< --realtime NAME:sched_fifo=P,cpus=A+B,mlockall
};

wmr::launch::Deployment make_deployment(const Options& o, const wmr::task::Plan& plan,
                                        const fs::path& dir) {
  const std::string pose = wmr::launch::shortest(plan.initial_pose.x) + "," +
                           wmr::launch::shortest(plan.initial_pose.y) + "," +
                           wmr::launch::shortest(plan.initial_pose.theta);
  std::vector<std::string> common{"--mode", "realtime", "--profile", o.profile};
  for (const auto& s : o.sets) {
    common.push_back("--set");
    common.push_back(s);
  }
  auto component = [&](std::string name, std::vector<std::string> args) {
    wmr::launch::ComponentSpec c;
    c.executable = "wmr-" + name;
    c.name = std::move(name);
    c.args = common;
    c.args.insert(c.args.end(), args.begin(), args.end());
    return c;
  };
  wmr::launch::Deployment d;
  d.name = "bench_realtime_" + plan.name;
  d.backend = o.backend;
  if (!o.no_recorder) {
    d.components.push_back(
        component("recorder", {"--out", (dir / "recording").string(), "--task-file", o.task_file}));
  }
  d.components.push_back(component("odometry", {"--initial-pose", pose}));
  d.components.push_back(component("planner", {}));
  d.components.push_back(component("controller", {"--initial-pose", pose}));
  d.components.back().ok_exit = {0, 1};
  d.components.push_back(component("supervisor", {o.task_file}));
  d.components.back().ok_exit = {0, 1};  // stopped before its task ends: 1
  d.components.push_back(
      component("robot", {"--driver", "emulator", "--initial-pose", pose, "--max-served-periods",
                          std::to_string(o.cycles), "--report", (dir / "robot.json").string()}));
  d.components.back().exit_with = true;
  return d;
}

std::string us(const json& v) {
  if (v.is_null()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", v.get<double>());
  return buf;
}

int run(const Options& o) {
  wmr::task::Plan plan;
  wmr::sim::RunConfig config;
  try {
    plan = wmr::config::load_task_file(o.task_file);
    config = wmr::config::build_run_config(o.profile, 1, o.sets);
  } catch (const std::exception& e) {
    std::cerr << "wmr bench realtime: " << e.what() << "\n";
    return 2;
  }
  if (o.cycles < 10) {
    std::cerr << "wmr bench realtime: --cycles " << o.cycles << ": expected at least 10\n";
    return 2;
  }
  wmr::launch::LaunchOptions lo;
  lo.exe_dir = wmr::launch::self_dir();
  if (!o.secure.empty()) lo.secure_dir = fs::absolute(o.secure).string();
  lo.domain = o.domain;
  if (!lo.domain) {
    if (const char* env = std::getenv("WMR_DOMAIN"); env != nullptr && *env != '\0') {
      try {
        lo.domain = static_cast<unsigned>(wmr::config::parse_decimal(env, "WMR_DOMAIN", 0, 232));
      } catch (const std::invalid_argument& e) {
        std::cerr << "wmr bench realtime: " << e.what() << "\n";
        return 2;
      }
    } else {
      lo.domain = wmr::launch::pick_free_domain(140, 149);
    }
  }
  std::string tmpl = (fs::temp_directory_path() / "wmr-bench-realtime-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  const fs::path dir = tmpl;
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{dir};
  const fs::path log_path = o.log_file.empty() ? dir / "launch.log" : fs::path(o.log_file);
  std::FILE* log = std::fopen(log_path.c_str(), "w");
  if (log == nullptr) throw std::runtime_error("--log " + log_path.string() + ": cannot write");
  lo.out = log;
  std::vector<wmr::launch::ProcessStats> stats;
  lo.stats = &stats;

  auto d = make_deployment(o, plan, dir);
  wmr::launch::compose(d, o.compose);
  wmr::launch::set_realtime(d, o.realtime);  // by process: a group's name after --compose
  std::cerr << "wmr bench realtime: " << plan.name << ", profile " << o.profile << ", "
            << (o.backend.empty() ? "default backend" : o.backend) << ", period "
            << config.period_s * 1e3 << " ms, " << o.cycles << " cycles (~"
            << std::lround(o.cycles * config.period_s) << " s), domain " << *lo.domain << "\n";
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = wmr::launch::run_deployment(d, lo);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fclose(log);
  json robot;
  {
    std::ifstream f(dir / "robot.json");
    if (f) robot = json::parse(f, nullptr, false);
  }
  if (rc != 0 || robot.is_discarded() || robot.is_null()) {
    std::ifstream f(log_path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(f, line);) lines.push_back(line);
    for (std::size_t i = lines.size() > 40 ? lines.size() - 40 : 0; i < lines.size(); ++i)
      std::cerr << lines[i] << "\n";
    std::cerr << "wmr bench realtime: the deployment ended with " << rc
              << (robot.is_null() || robot.is_discarded() ? " (no robot report)" : "") << "\n";
    return rc == 0 ? 1 : rc;
  }

  json out;
  out["task"] = plan.name;
  out["profile"] = o.profile;
  out["backend"] = o.backend.empty() ? "default" : o.backend;
  out["domain"] = *lo.domain;
  out["period_s"] = config.period_s;
  const std::uint64_t served = robot["served_from_period"].is_null()
                                   ? 0
                                   : robot["next_period"].get<std::uint64_t>() -
                                         robot["served_from_period"].get<std::uint64_t>();
  out["cycles"] = served;
  out["periods_before_served"] = robot["periods"].get<std::uint64_t>() - served;
  out["wall_s"] = wall;
  out["sense_to_actuate_us"] = robot["sense_to_actuate_us"];
  out["unanswered"] = robot["unanswered_once_served"];
  out["sense_to_command_written_us"] = robot["sense_to_command_written_us"];
  out["command_hop_us"] = robot["command_hop_us"];
  out["wakeup_jitter_us"] = robot["wakeup_jitter_us"];
  out["overruns"] = robot["overruns"];
  out["commands"] = robot["commands"];
  json procs = json::array();
  for (const auto& s : stats) {
    procs.push_back({{"name", s.name},
                     {"pid", s.pid},
                     {"user_s", s.user_s},
                     {"sys_s", s.sys_s},
                     {"cpu_s", s.user_s + s.sys_s},
                     {"cpu_percent", 100.0 * (s.user_s + s.sys_s) / wall},
                     {"peak_rss_kib", s.vm_hwm_kib},
                     {"loops_on_deadlines", s.name == "robot"}});
  }
  out["processes"] = procs;
  const json& lat = out["sense_to_actuate_us"];
  const bool enough = served >= o.cycles;
  const bool measured = !lat["p99"].is_null() && std::isfinite(lat["p99"].get<double>());
  out["p99_target_us"] = 1000;
  out["p99_target_met"] = measured && lat["p99"].get<double>() <= 1000.0;

  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    const json& jit = out["wakeup_jitter_us"];
    std::printf(
        "%s in real time: %s cycles of %g ms measured (%s periods before the first command "
        "came not counted), %.1f s wall (%s profile, %s backend)\n",
        plan.name.c_str(), out["cycles"].dump().c_str(), config.period_s * 1e3,
        out["periods_before_served"].dump().c_str(), wall, o.profile.c_str(),
        out["backend"].get<std::string>().c_str());
    std::printf(
        "sense-to-actuate (wmr-robot: encoders{k} written -> wheel_cmd{k} applied; emulated radio "
        "delay excluded):\n  %s samples: median %s us, p99 %s us, max %s us (target p99 <= 1000 "
        "us: %s); %s reports unanswered within half a period\n",
        lat["count"].dump().c_str(), us(lat["median"]).c_str(), us(lat["p99"]).c_str(),
        us(lat["max"]).c_str(), out["p99_target_met"].get<bool>() ? "met" : "missed",
        out["unanswered"].dump().c_str());
    const json& up = out["sense_to_command_written_us"];
    const json& hop = out["command_hop_us"];
    std::printf(
        "  of which encoders{k} written -> wheel_cmd{k} written (odometry, controller, 2 hops): "
        "median %s us, p99 %s us;\n  wheel_cmd hop (written -> applied): median %s us, p99 %s "
        "us\n",
        us(up["median"]).c_str(), us(up["p99"]).c_str(), us(hop["median"]).c_str(),
        us(hop["p99"]).c_str());
    std::printf(
        "period wake-up jitter (wake-up - absolute deadline; robot, the only process looping on "
        "deadlines):\n  %s periods: median %s us, p99 %s us, max %s us; %s overruns\n",
        jit["count"].dump().c_str(), us(jit["median"]).c_str(), us(jit["p99"]).c_str(),
        us(jit["max"]).c_str(), out["overruns"].dump().c_str());
    std::printf("%-11s %8s %8s %8s %7s %14s\n", "process", "user s", "sys s", "cpu s", "cpu %",
                "peak RSS MiB");
    for (const auto& p : procs) {
      std::printf("%-11s %8.2f %8.2f %8.2f %7.1f %14.1f\n", p["name"].get<std::string>().c_str(),
                  p["user_s"].get<double>(), p["sys_s"].get<double>(), p["cpu_s"].get<double>(),
                  p["cpu_percent"].get<double>(), p["peak_rss_kib"].get<double>() / 1024.0);
    }
  }
  if (!enough) {
    std::cerr << "wmr bench realtime: only " << out["cycles"] << " of " << o.cycles
              << " cycles ran (the task ended first? use a longer task or fewer --cycles)\n";
    return 1;
  }
  if (!measured) {
    std::cerr << "wmr bench realtime: no sense-to-actuate sample\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmr-bench-realtime: latency, jitter, CPU and memory of the real-time deployment"};
  Options o;
  const fs::path root = wmr::launch::self_dir().parent_path().parent_path().parent_path();
  o.task_file = (root / "deploy/tasks/eight_matched.yaml").string();
  app.add_option("--task", o.task_file, "task file the supervisor runs")->capture_default_str();
  app.add_option("--cycles", o.cycles, "control cycles (robot periods) to run")
      ->capture_default_str()
      ->transform(wmr::config::cli::integer(10, 10000000));
  app.add_option("--profile", o.profile, "robot profile: ideal | supermario")
      ->check(CLI::IsMember({"ideal", "supermario"}))
      ->capture_default_str();
  app.add_option("--backend", o.backend, "DDS backend of every component")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--set", o.sets, "run setting key=value (e.g. period_s=0.01), repeatable");
  app.add_option("--domain", o.domain, "DDS domain id (default $WMR_DOMAIN, else a free one)")
      ->transform(wmr::config::cli::integer(0, 232));
  app.add_flag("--json", o.json, "print the results as JSON");
  app.add_option("--secure", o.secure,
                 "DDS Security for every component: a folder of tools/wmr security init");
  app.add_flag("--no-recorder", o.no_recorder, "leave the recorder out of the deployment");
  app.add_option("--log", o.log_file, "keep the components' log lines in FILE");
  app.add_option("--compose", o.compose,
                 "GROUP=NAME,NAME,...: these components in one process (wmr-compose, "
                 "intra-process delivery); repeatable");
  app.add_option("--realtime", o.realtime,
                 "NAME:sched_fifo=P,cpus=A+B,mlockall: real-time settings of a process (a "
                 "component, or a --compose group); repeatable");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "wmr bench realtime: " << e.what() << "\n";
    return 2;
  }
}
