#pragma once
/// @file What every process of components/ shares: the common command-line options of
/// docs/COMPONENTS.md, the run configuration they derive (config::build_run_config, as `wmr sim`),
/// the participant (loopback-only unless the deployment says otherwise), logging with the
/// component's name, and SIGINT/SIGTERM → a clean stop. No vendor DDS header.
///
/// Every main is the same:
///   return wmr::component::run_main("robot", argc, argv, add_options, run);
/// parse CLI → build config and participant → run(context) until stop_requested() or the end →
/// destructors shut the bus down (no /dev/shm leftovers).

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/bus/endpoints.hpp"
#include "wmr/bus/participant.hpp"
#include "wmr/bus/topics.hpp"
#include "wmr/config/pose_text.hpp"
#include "wmr/kinematics/types.hpp"
#include "wmr/sim/runner.hpp"

namespace CLI {
class App;
}
namespace spdlog {
class logger;
}
namespace wmr::config {
struct Fleet;
}

namespace wmr::component {

enum class Mode { kLockstep, kRealtime };
std::string_view to_string(Mode m);

/// Whether topic `robot/suffix` is chosen by `patterns` (--topics of the recorder and the bridge:
/// a suffix such as `pose`, `robot/suffix`, or a glob such as `control_*`; empty: all).
bool topic_chosen(const std::vector<std::string>& patterns, const std::string& robot,
                  std::string_view suffix);
/// @throws std::invalid_argument naming the first pattern that matches no topic of `robots`,
/// with the topic names.
void check_topic_patterns(const std::vector<std::string>& patterns,
                          const std::vector<std::string>& robots);

/// The options every process takes (docs/COMPONENTS.md).
struct CommonOptions {
  std::string robot = "mario";      ///< --robot (the controller may take several); a fleet's first
  std::vector<std::string> robots;  ///< every robot served (a fleet's, in its file's order)
  /// --fleet FILE (docs/FLEET.md): the robots of a fleet file instead of --robot; topics
  /// `<fleet>/<suffix>`, one keyed instance per robot. Null: no fleet (each robot's topics are
  /// `<robot>/<suffix>`).
  std::shared_ptr<const config::Fleet> fleet;
  std::string backend;       ///< --backend; empty: $WMR_BACKEND, else fastdds
  std::uint32_t domain = 0;  ///< --domain; default $WMR_DOMAIN, else 0
  std::string dds_profile;   ///< --dds-profile; default $WMR_DDS_PROFILE, else loopback only
  std::string qos_file;      ///< --qos-file; empty: deploy/qos/
  /// --allow-address (repeatable); default $WMR_DDS_ALLOW (comma-separated): addresses the DDS
  /// profile may use besides loopback (the launcher passes a multi-host deployment's hosts).
  std::vector<std::string> allowed_addresses;
  /// The participant's name in discovery: $WMR_COMPONENT@$WMR_HOST when the launcher started
  /// it (the supervisor waits for these names), else wmr-<component>.
  std::string participant_name;
  /// --secure DIR (default $WMR_SECURE): DDS Security with the identities `wmr security init`
  /// made there (docs/SECURITY.md). Empty: no security.
  std::string secure_dir;
  /// --identity NAME (default $WMR_IDENTITY, else $WMR_COMPONENT, else the component's kind):
  /// the identity in secure_dir this process authenticates as.
  std::string identity;
  /// $WMR_RESTART: the launcher started this process again after it died, the n-th time (0: the
  /// first start). What a restart means per component: docs/RELIABILITY.md.
  unsigned restart = 0;
  Mode mode = Mode::kLockstep;
  std::string profile = "ideal";
  std::uint64_t seed = 1;
  std::vector<std::string> sets;  ///< --set key=value
  std::string log_level = "info";
};

/// "a,b,c" → {"a", "b", "c"} (empty items dropped, spaces trimmed).
std::vector<std::string> split_list(std::string_view text);

/// True for the participant name of a robot process: "wmr-robot" (started by hand) or
/// "robot@<host>" (started by the launcher; CommonOptions::participant_name).
bool is_robot_participant(std::string_view name);
/// True for the participant name of the emergency-stop tool: "wmr-estop" or "estop@<host>".
bool is_estop_participant(std::string_view name);

/// Which robots a component serves: `several`: --robot may repeat (the controller, the
/// recorder); `fleet`: --fleet FILE is taken (docs/FLEET.md).
struct Serves {
  bool several = false;
  bool fleet = false;
};

/// Adds the common options to `app`.
void add_common_options(CLI::App& app, CommonOptions& options, Serves serves = {});

/// Adds `--initial-pose x,y,theta` (m, m, rad) and `--initial-pose-from TASK_FILE` (the task
/// file's `initial_pose`, so that a deployment names it once); the two exclude each other.
void add_initial_pose_option(CLI::App& app, Pose2& pose);

/// "x,y,theta" → Pose2 (config::parse_pose). @throws std::invalid_argument naming the text.
using config::parse_pose;

/// A DDS domain id given by `what` (e.g. "--domain", "WMR_DOMAIN"): decimal digits only (no sign,
/// space or prefix), 0..bus::kMaxDomainId. @throws std::invalid_argument naming `what`, the text
/// and the range (no wrap: 4294967301 is refused, not domain 5).
std::uint32_t parse_domain(std::string_view text, std::string_view what);

/// The log levels --log-level takes, most verbose first.
inline constexpr std::array<std::string_view, 7> kLogLevels{"trace", "debug",    "info", "warn",
                                                            "error", "critical", "off"};

/// @throws std::invalid_argument naming `level` and listing kLogLevels unless it is one of them
/// (a typo must not silently turn logging off).
void check_log_level(std::string_view level);

/// What run() is given.
struct Context {
  std::string component;  ///< e.g. "robot"
  CommonOptions options;
  sim::RunConfig run_config;  ///< build_run_config(profile, seed, sets)
  std::shared_ptr<bus::Participant> participant;
  std::shared_ptr<spdlog::logger> log;
  /// "<robot>/<suffix>" for the first (or only) robot; "<fleet>/<suffix>" in a fleet.
  [[nodiscard]] std::string topic(std::string_view suffix) const;
  /// The first parts of the topics served: the fleet's name, else every robot's.
  [[nodiscard]] std::vector<std::string> topic_prefixes() const;
  /// The QoS profile of topic `suffix` in this mode, for its writers and readers alike. Real
  /// time: the topic table's (`radio`, `state`, `telemetry`, `command`). Lockstep: `lockstep`
  /// (reliable, keep all, transient local) for every per-period topic, so that no consumer, the
  /// recorder included, ever loses a sample (a slow one slows the run instead); the table's for the
  /// topics that are not per period (TopicInfo::per_period): `command` for task and task_status,
  /// `state` for robot_status. @throws std::invalid_argument for an unknown suffix.
  [[nodiscard]] std::string_view qos(std::string_view suffix) const;
  /// qos(wheel_cmd) = qos(encoders): `lockstep` in lockstep, `radio` in real time.
  [[nodiscard]] std::string_view link_qos() const;
  /// Writes `m` on `w`. A write the bus refused or that timed out (a reliable keep-all history
  /// that stayed full: a reader stopped taking) is logged with the topic, not lost silently.
  template <class T>
  bool write(bus::Writer<T>& w, const T& m) const {
    const bus::WriteResult r = w.write(m);
    if (r != bus::WriteResult::kOk) report_write_failure(w.topic(), r);
    return r == bus::WriteResult::kOk;
  }
  void report_write_failure(std::string_view topic, bus::WriteResult r) const;
};

/// flush_writers' log line.
void report_unacknowledged(const Context& ctx, std::string_view topic,
                           std::chrono::nanoseconds timeout);

/// Waits, at most `timeout` in all, until every matched reliable reader has acknowledged every
/// sample of `writers` (bus::Writer::wait_for_acks). A component calls it at its end, before its
/// writers go: the last period's samples reach every reader (the recorder) while their writers
/// still exist — the handshake that replaces a fixed delay (docs/COMPONENTS.md, "The end of a
/// run"). A writer not acknowledged in time is logged with its topic. True when all were.
template <class... W>
bool flush_writers(const Context& ctx, std::chrono::nanoseconds timeout, W&... writers) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool all = true;
  const auto one = [&](auto& w) {
    const auto left =
        std::max(std::chrono::nanoseconds(0), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                  deadline - std::chrono::steady_clock::now()));
    if (!w.wait_for_acks(left)) {
      report_unacknowledged(ctx, w.topic(), timeout);
      all = false;
    }
  };
  (one(writers), ...);
  return all;
}
/// How long a component's end waits for flush_writers.
inline constexpr std::chrono::seconds kFlushTimeout{2};

/// A handler for Reader::on_event that says when the writers of `topic` stop (docs/RELIABILITY.md,
/// "Who notices"): a writer no longer alive (a lease-based topic: the process ended, or stopped
/// answering for its lease) and one alive again, and a deadline missed (a per-period radio topic:
/// nothing for its deadline; then at most one line every 5 s with the count). `meaning`: what it
/// means for this component ("the wheels stop by the watchdog"). Info lines: a clean end of the
/// writer looks the same to DDS.
bus::EventHandler writer_watch(const Context& ctx, std::string topic, std::string meaning);

/// Replaces the file `path` with `text` whole (written beside it, then renamed over it): a reader
/// or a crash sees the old file or the new one, never half of one. Returns the error (naming the
/// file), empty when done; on an error the old file stays.
std::string replace_file(const std::string& path, std::string_view text);

/// The participant of `options` (bus::make_participant with its loopback default). Composed
/// (enable_composition()): the process's one intra-process participant, made by the first
/// component from its options.
/// @throws what bus::make_participant throws; composed, std::invalid_argument when `options`
///         name another backend, domain, profile, QoS file or allowed address than the first
///         component's, or DDS Security (one identity per process is not supported).
std::shared_ptr<bus::Participant> make_participant(const CommonOptions& options,
                                                   std::string_view name);

/// wmr-compose: the components that run_main() starts from now on in this process share one
/// participant with intra-process delivery (docs/DEPLOYMENT.md, "Several components in one
/// process"). Call before the first run_main().
void enable_composition();

/// Installs the SIGINT/SIGTERM handlers (idempotent).
void install_stop_handlers();
/// True once SIGINT or SIGTERM arrived, or request_stop() was called.
bool stop_requested() noexcept;
void request_stop() noexcept;
/// Sleeps until `deadline` or a stop request, whichever comes first, so that a long wait (a gap
/// in a replayed recording) stays interruptible. @returns false when a stop was requested.
bool sleep_until_or_stop(std::chrono::steady_clock::time_point deadline) noexcept;

/// The main of a component: parses the command line (common options plus those `add_options`
/// adds), builds the logger, the run configuration and the participant, installs the signal
/// handlers and returns run(context). A configuration error (an exception before or from run)
/// is logged and gives exit code 2; `--help` gives 0.
int run_main(std::string_view component, int argc, char** argv,
             const std::function<void(CLI::App&)>& add_options,
             const std::function<int(Context&)>& run, Serves serves = {});

}  // namespace wmr::component
