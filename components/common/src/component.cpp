#include "wmr/component/component.hpp"

#include <fnmatch.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "wmr/bus/topics.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/config/fleet_file.hpp"
#include "wmr/config/run_settings.hpp"
#include "wmr/config/task_file.hpp"

namespace wmr::component {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int /*signal*/) {
  g_stop.store(true);
}

std::string env_or(const char* name, std::string fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

std::uint32_t default_domain() {
  const char* env = std::getenv("WMR_DOMAIN");
  if (env == nullptr || *env == '\0') return 0;
  return parse_domain(env, "WMR_DOMAIN");
}

}  // namespace

std::uint32_t parse_domain(std::string_view text, std::string_view what) {
  const auto bad = [&] {
    return std::invalid_argument(std::string(what) + " = '" + std::string(text) +
                                 "': expected a DDS domain id 0.." +
                                 std::to_string(bus::kMaxDomainId) + " in decimal digits");
  };
  if (text.empty()) throw bad();
  std::uint32_t value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') throw bad();
    value = value * 10 + static_cast<std::uint32_t>(c - '0');
    if (value > bus::kMaxDomainId) throw bad();  // before it can wrap
  }
  return value;
}

bool is_robot_participant(std::string_view name) {
  return name == "wmr-robot" || name.starts_with("robot@");
}

bool is_estop_participant(std::string_view name) {
  return name == "wmr-estop" || name.starts_with("estop@");
}

std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = std::min(text.find(',', start), text.size());
    auto item = text.substr(start, end - start);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (!item.empty()) out.emplace_back(item);
    start = end + 1;
  }
  return out;
}

void check_log_level(std::string_view level) {
  for (const auto l : kLogLevels) {
    if (l == level) return;
  }
  std::string list;
  for (const auto l : kLogLevels) list += (list.empty() ? "" : "|") + std::string(l);
  throw std::invalid_argument("log level '" + std::string(level) + "': expected one of " + list);
}

bool topic_chosen(const std::vector<std::string>& patterns, const std::string& robot,
                  std::string_view suffix) {
  if (patterns.empty()) return true;
  const std::string s(suffix);
  const std::string full = robot + "/" + s;
  return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) {
    return ::fnmatch(p.c_str(), s.c_str(), 0) == 0 || ::fnmatch(p.c_str(), full.c_str(), 0) == 0;
  });
}

void check_topic_patterns(const std::vector<std::string>& patterns,
                          const std::vector<std::string>& robots) {
  for (const auto& t : patterns) {
    bool known = false;
    for (const auto& robot : robots) {
      for (const auto& info : bus::kTopicTable)
        known = known || topic_chosen({t}, robot, info.suffix);
    }
    if (!known) {
      std::string list;
      for (const auto& info : bus::kTopicTable)
        list += (list.empty() ? "" : ", ") + std::string(info.suffix);
      throw std::invalid_argument("--topics: '" + t +
                                  "' matches no topic; expected names or patterns of: " + list);
    }
  }
}

std::string_view to_string(Mode m) {
  return m == Mode::kLockstep ? "lockstep" : "realtime";
}

void add_common_options(CLI::App& app, CommonOptions& o, Serves serves) {
  CLI::Option* robot = nullptr;
  if (serves.several) {
    robot = app.add_option("--robot", o.robots, "robot name (repeat for several robots)")
                ->default_str("mario");
  } else {
    robot = app.add_option("--robot", o.robot, "robot name (topics <robot>/...)")
                ->capture_default_str();
  }
  if (serves.fleet) {
    app.add_option_function<std::string>(
           "--fleet",
           [&o](const std::string& f) {
             o.fleet = std::make_shared<const config::Fleet>(config::load_fleet_file(f));
           },
           "FILE: serve the robots of a fleet file (docs/FLEET.md): topics <fleet>/..., one "
           "instance per robot")
        ->excludes(robot);
  }
  app.add_option("--backend", o.backend, "fastdds|cyclonedds (default $WMR_BACKEND, else fastdds)");
  app.add_option_function<std::string>(
      "--domain", [&o](const std::string& s) { o.domain = parse_domain(s, "--domain"); },
      "DDS domain id 0.." + std::to_string(bus::kMaxDomainId) + " (default $WMR_DOMAIN, else 0)");
  o.dds_profile = env_or("WMR_DDS_PROFILE", "");
  o.allowed_addresses = split_list(env_or("WMR_DDS_ALLOW", ""));
  app.add_option("--dds-profile", o.dds_profile,
                 "vendor participant profile file (default $WMR_DDS_PROFILE, else loopback "
                 "only)");
  app.add_option("--qos-file", o.qos_file, "endpoint QoS profiles file (default: deploy/qos)");
  app.add_option("--allow-address", o.allowed_addresses,
                 "an IPv4 address the DDS profile may use besides loopback (repeatable; default "
                 "$WMR_DDS_ALLOW, comma-separated)");
  o.secure_dir = env_or("WMR_SECURE", "");
  o.identity = env_or("WMR_IDENTITY", env_or("WMR_COMPONENT", ""));
  app.add_option("--secure", o.secure_dir,
                 "DDS Security: the folder of `tools/wmr security init` (default $WMR_SECURE; "
                 "docs/SECURITY.md)");
  app.add_option("--identity", o.identity,
                 "the identity in the --secure folder (default $WMR_IDENTITY, else "
                 "$WMR_COMPONENT, else the component's name)");
  app.add_option_function<std::string>(
         "--mode",
         [&o](const std::string& s) {
           o.mode = s == "realtime" ? Mode::kRealtime : Mode::kLockstep;
         },
         "lockstep|realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->default_str("lockstep");
  app.add_option("--profile", o.profile, "ideal|supermario")->capture_default_str();
  app.add_option("--seed", o.seed, "random seed of the run")
      ->capture_default_str()
      ->transform(wmr::config::cli::integer(0, UINT64_MAX));
  // One value per --set: a positional argument after it (a task file) is not taken as a setting.
  app.add_option("--set", o.sets, "run setting key=value (as wmr sim --set; repeatable)")
      ->allow_extra_args(false);
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error|critical|off")
      ->capture_default_str()
      ->check(
          [](const std::string& s) {
            try {
              check_log_level(s);
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
            return std::string();
          },
          "LEVEL");
}

void add_initial_pose_option(CLI::App& app, Pose2& pose) {
  auto* given = app.add_option_function<std::string>(
                       "--initial-pose", [&pose](const std::string& s) { pose = parse_pose(s); },
                       "initial posture x,y,theta (m, m, rad)")
                    ->default_str("0,0,0");
  app.add_option_function<std::string>(
         "--initial-pose-from",
         [&pose](const std::string& f) { pose = config::load_task_file(f).initial_pose; },
         "initial posture from a task file's initial_pose")
      ->excludes(given);
}

std::string Context::topic(std::string_view suffix) const {
  return bus::topic_name(options.fleet ? options.fleet->name : options.robot, suffix);
}

std::vector<std::string> Context::topic_prefixes() const {
  if (options.fleet) return {options.fleet->name};
  return options.robots;
}

std::string_view Context::qos(std::string_view suffix) const {
  for (const auto& info : bus::kTopicTable) {
    if (info.suffix != suffix) continue;
    // task, task_status and robot_status are not per period: they keep their profile.
    return options.mode == Mode::kLockstep && info.per_period ? bus::qos::kLockstep : info.profile;
  }
  throw std::invalid_argument("no topic '" + std::string(suffix) + "' in the topic table");
}

std::string_view Context::link_qos() const {
  return qos(bus::topics::kWheelCmd);
}

void Context::report_write_failure(std::string_view topic, bus::WriteResult r) const {
  log->error(
      "write on {} failed: {} (the sample is not sent; in lockstep a reader has stopped "
      "taking samples)",
      topic, bus::to_string(r));
}

void report_unacknowledged(const Context& ctx, std::string_view topic,
                           std::chrono::nanoseconds timeout) {
  ctx.log->warn(
      "{}: not every reader acknowledged the last samples within {:.1f} s; a reader that lags "
      "behind (the recorder) may miss them",
      topic, std::chrono::duration<double>(timeout).count());
}

std::string replace_file(const std::string& path, std::string_view text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << text;
    if (!f.flush()) return tmp + ": cannot write (disk full?)";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  return ec ? path + ": " + ec.message() : std::string();
}

bus::EventHandler writer_watch(const Context& ctx, std::string topic, std::string meaning) {
  struct State {
    std::mutex mutex;
    bool lost = false;
    std::optional<std::chrono::steady_clock::time_point> said_at;  ///< the last deadline line
  };
  auto state = std::make_shared<State>();
  return [log = ctx.log, topic = std::move(topic), meaning = std::move(meaning),
          state](const bus::Event& e) {
    std::lock_guard lock(state->mutex);
    if (e.kind == bus::EventKind::kLivelinessChanged) {
      if (e.change < 0) {
        state->lost = true;
        log->info(
            "{}: a writer is no longer alive ({} left; it ended, or was silent for its "
            "lease){}{}",
            topic, e.current, meaning.empty() ? "" : ": ", meaning);
      } else if (e.change > 0 && state->lost) {
        state->lost = false;
        log->info("{}: a writer is alive again ({} alive)", topic, e.current);
      }
    } else if (e.kind == bus::EventKind::kDeadlineMissed) {
      const auto now = std::chrono::steady_clock::now();
      if (!state->said_at || now - *state->said_at >= std::chrono::seconds(5)) {
        log->info("{}: nothing within its deadline ({} missed so far){}{}", topic, e.total,
                  meaning.empty() ? "" : ": ", meaning);
        state->said_at = now;
      }
    }
  };
}

namespace {

/// The process's shared participant (enable_composition()).
struct Composition {
  std::mutex mutex;
  bool enabled = false;
  std::string first;  ///< the component that made it
  bus::ParticipantOptions options;
  std::weak_ptr<bus::Participant> participant;
};
Composition& composition() {
  static Composition c;
  return c;
}

}  // namespace

void enable_composition() {
  const std::lock_guard lock(composition().mutex);
  composition().enabled = true;
}

std::shared_ptr<bus::Participant> make_participant(const CommonOptions& o, std::string_view name) {
  bus::ParticipantOptions p;
  p.backend = o.backend;
  p.domain_id = o.domain;
  p.name = o.participant_name.empty() ? "wmr-" + std::string(name) : o.participant_name;
  p.dds_profile_file = o.dds_profile;  // empty: the loopback-only default of libs/bus
  p.qos_file = o.qos_file;
  p.allowed_addresses = o.allowed_addresses;
  if (!o.secure_dir.empty()) {
    p.secure_dir = o.secure_dir;
    p.identity = o.identity.empty() ? std::string(name) : o.identity;
  }
  Composition& c = composition();
  const std::lock_guard lock(c.mutex);
  if (!c.enabled) return bus::make_participant(p);
  if (!p.secure_dir.empty()) {
    throw std::invalid_argument(
        std::string(name) +
        ": DDS Security in a composed process is not supported (its components would share one "
        "identity): run the components as separate processes with --secure");
  }
  p.backend = bus::resolve_backend(p.backend);
  p.intra_process = true;
  if (auto shared = c.participant.lock()) {
    const auto differs = [&](std::string_view what, const auto& mine, const auto& theirs) {
      if (mine == theirs) return;
      throw std::invalid_argument(std::string(name) + ": its " + std::string(what) +
                                  " differs from that of " + c.first +
                                  ", in the same process: components composed into one process "
                                  "share one participant (backend, domain, profiles, addresses)");
    };
    differs("backend", p.backend, c.options.backend);
    differs("domain", p.domain_id, c.options.domain_id);
    differs("--dds-profile", p.dds_profile_file, c.options.dds_profile_file);
    differs("--qos-file", p.qos_file, c.options.qos_file);
    differs("--allow-address list", p.allowed_addresses, c.options.allowed_addresses);
    return shared;
  }
  auto shared = bus::make_participant(p);
  c.first = std::string(name);
  c.options = p;
  c.participant = shared;
  return shared;
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A launcher that died (SIGKILL) leaves its components' output pipes without a reader: their
  // last log lines must not kill them (SIGPIPE) before they shut down and free their shared
  // memory. Writes then fail with EPIPE, which logging ignores.
  signal(SIGPIPE, SIG_IGN);
}

bool stop_requested() noexcept {
  return g_stop.load();
}
void request_stop() noexcept {
  g_stop.store(true);
}

bool sleep_until_or_stop(std::chrono::steady_clock::time_point deadline) noexcept {
  constexpr auto kSlice = std::chrono::milliseconds(20);  // the most a stop waits
  for (;;) {
    if (stop_requested()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return true;
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(deadline - now, kSlice));
  }
}

int run_main(std::string_view component, int argc, char** argv,
             const std::function<void(CLI::App&)>& add_options,
             const std::function<int(Context&)>& run, Serves serves) {
  const std::string name(component);
  CLI::App app{"wmr-" + name + ": a process of the wmr system (docs/COMPONENTS.md)", "wmr-" + name};
  Context ctx;
  ctx.component = name;
  if (const std::string c = env_or("WMR_COMPONENT", ""); !c.empty()) {
    ctx.options.participant_name = c + "@" + env_or("WMR_HOST", "local");
  }
  try {
    ctx.options.domain = default_domain();
    if (const std::string r = env_or("WMR_RESTART", "0"); r != "0") {
      if (r.size() > 6 || r.find_first_not_of("0123456789") != std::string::npos) {
        throw std::invalid_argument("WMR_RESTART = '" + r +
                                    "': expected a restart count in decimal digits");
      }
      ctx.options.restart = static_cast<unsigned>(std::stoul(r));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmr-%s: %s\n", name.c_str(), e.what());
    return 2;
  }
  add_common_options(app, ctx.options, serves);
  if (add_options) add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;   // --help: 0; a bad command line: 2
  } catch (const std::exception& e) {  // an option callback (e.g. --initial-pose)
    std::fprintf(stderr, "wmr-%s: %s\n", name.c_str(), e.what());
    return 2;
  }
  if (ctx.options.fleet) {
    ctx.options.robots = ctx.options.fleet->names();
    ctx.options.robot = ctx.options.robots.front();
  } else if (serves.several) {
    if (ctx.options.robots.empty()) ctx.options.robots.push_back(ctx.options.robot);
    ctx.options.robot = ctx.options.robots.front();
  } else {
    ctx.options.robots = {ctx.options.robot};
  }

  auto log = spdlog::stderr_color_mt(name);
  log->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  log->set_level(spdlog::level::from_str(ctx.options.log_level));
  ctx.log = log;
  try {
    if (env_or("WMR_MLOCKALL", "") == "1") {
      // With a finite memlock limit (and no CAP_IPC_LOCK) mlockall succeeds and later
      // allocations fail mid-run: refuse it now instead.
      rlimit limit{};
      if (::geteuid() != 0 &&
          (::getrlimit(RLIMIT_MEMLOCK, &limit) != 0 || limit.rlim_cur != RLIM_INFINITY)) {
        throw std::invalid_argument(
            "WMR_MLOCKALL=1 (realtime.mlockall): the memlock limit is finite (ulimit -l); every "
            "page of the process would have to fit in it: run as root, or with ulimit -l "
            "unlimited");
      }
      if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        throw std::invalid_argument(std::string("WMR_MLOCKALL=1 (realtime.mlockall): mlockall: ") +
                                    std::strerror(errno) + " (needs root or CAP_IPC_LOCK)");
      }
    }
    for (const auto& r : ctx.options.robots) {
      if (!bus::is_valid_robot_name(r)) {
        throw std::invalid_argument("--robot '" + r +
                                    "': expected 1-32 characters of [A-Za-z0-9_], starting "
                                    "with a letter");
      }
    }
    ctx.run_config =
        config::build_run_config(ctx.options.profile, ctx.options.seed, ctx.options.sets);
    ctx.participant = make_participant(ctx.options, name);
    if (const auto exposed = ctx.participant->exposed_addresses(); !exposed.empty()) {
      std::string list;
      for (const auto& a : exposed) list += (list.empty() ? "" : ", ") + a;
      log->warn(
          "Cyclone DDS 0.10 receives on every address of this machine, also on {}, which the "
          "deployment does not use; on a machine with other networks use the fastdds backend "
          "or a firewall (docs/BUS.md)",
          list);
    }
    install_stop_handlers();
    log->info("{} mode, profile {}, seed {}, backend {}, domain {}", to_string(ctx.options.mode),
              ctx.options.profile, ctx.options.seed, ctx.participant->backend(),
              ctx.participant->domain_id());
    if (ctx.options.restart != 0) {
      log->warn(
          "started again by the launcher (restart {}): docs/RELIABILITY.md says what it resumes",
          ctx.options.restart);
    }
    const int rc = run(ctx);
    log->info("exit {}", rc);
    return rc;
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 2;
  }
}

}  // namespace wmr::component
