#pragma once
/// @file Deployment files (deploy/deployments/*.yaml): which components run on the local host,
/// with which executable, arguments and environment. Read and validated as a whole before anything
/// starts; an error names the file and the line.
///
/// ```yaml
/// name: local_lockstep            # optional, defaults to the file name
/// domain: 130                     # optional: WMR_DOMAIN of every component
/// backend: fastdds                # optional: WMR_BACKEND of every component
/// grace_s: 3                      # optional: SIGINT → SIGKILL grace period when stopping
/// env: {WMR_LOG: info}            # optional: environment of every component
/// components:
///   - name: robot                 # prefix of its output lines; [A-Za-z0-9_-]+, unique
///     executable: wmr-robot       # absolute, relative to the launcher's folder, or on PATH
///     args: [--mode, lockstep]    # ${VAR} is replaced by the environment variable VAR
///     env: {KEY: value}           # optional
///     backend: cyclonedds         # optional: this component's WMR_BACKEND (mixed deployments)
///   - name: supervisor
///     executable: wmr-supervisor
///     args: [deploy/tasks/eight_matched.yaml]
///     exit_with: true             # the task ends when it exits; its exit code is the launcher's
///   - name: controller
///     executable: wmr-controller
///     ok_exit: [0, 1]             # optional: exit codes that are not a death (default [0])
///   - name: board
///     executable: wmr-board
///     participant: false          # optional: it has no DDS participant (not waited for)
///   - name: odometry
///     executable: wmr-odometry
///     restart: on-failure         # optional: started again when it dies (docs/RELIABILITY.md)
///     # or restart: {policy: on-failure, max_tries: 3, backoff_s: 0.2, max_backoff_s: 5}
///     process: control            # optional: run in one process (wmr-compose) with the other
///                                 # components of process `control` (group_processes())
///     realtime: {sched_fifo: 80, cpus: [1], mlockall: true}   # optional, per process
/// ```
///
/// A multi-host deployment (docs/DEPLOYMENT.md) names its hosts and puts every component on one:
/// ```yaml
/// hosts:
///   - {name: robot_pc, address: 10.77.0.1}
///   - {name: desk, address: 10.77.0.2}
/// discovery_server: {host: desk, port: 11811}   # optional: Fast DDS discovery server, else peers
/// components:
///   - {name: robot, host: robot_pc, executable: wmr-robot, args: [...]}
/// ```

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wmr::launch {

/// A deployment file that cannot be used: the message starts with "file:line: ".
class DeploymentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One machine of a multi-host deployment.
struct HostSpec {
  std::string name;
  std::string address;  ///< IPv4, dotted decimal: what its participants bind and peers reach
};

/// The Fast DDS discovery server of a deployment (fast-discovery-server, started on `host`).
struct DiscoveryServerSpec {
  std::string host;
  unsigned port = 11811;
};

/// What the launcher does when a component dies (docs/RELIABILITY.md, "Restarts").
struct RestartPolicy {
  enum class Mode : std::uint8_t { kNever, kOnFailure };
  Mode mode = Mode::kNever;
  int max_tries = 3;           ///< restarts over the whole run; then its death stops the run
  double backoff_s = 0.2;      ///< before the first restart; doubled for each next one
  double max_backoff_s = 5.0;  ///< the doubling stops here
  /// The wait before restart number `n` (1-based).
  [[nodiscard]] double backoff_before(int n) const;
  friend bool operator==(const RestartPolicy&, const RestartPolicy&) = default;
};

/// Real-time settings of a process (docs/DEPLOYMENT.md, "Real-time settings"), applied by the
/// launcher before it starts the executable (mlockall by the process itself: $WMR_MLOCKALL).
struct RealtimeSpec {
  std::optional<int> sched_fifo;  ///< SCHED_FIFO with this priority (1..99); none: SCHED_OTHER
  std::vector<int> cpus;          ///< CPU affinity (CPU numbers); empty: every CPU
  bool mlockall = false;          ///< lock every page, present and future, into RAM
  [[nodiscard]] bool empty() const { return !sched_fifo && cpus.empty() && !mlockall; }
  friend bool operator==(const RealtimeSpec&, const RealtimeSpec&) = default;
};

/// The components wmr-compose can host (its first argument of each group).
inline constexpr std::array<std::string_view, 6> kComposable{
    "robot", "odometry", "planner", "controller", "supervisor", "recorder"};

struct ComponentSpec {
  std::string name;
  std::string host;  ///< a HostSpec name; empty in a deployment without hosts
  std::string executable;
  std::vector<std::string> args;
  std::map<std::string, std::string> env;
  std::string backend;     ///< empty: the deployment's (or the inherited) WMR_BACKEND
  bool exit_with = false;  ///< the launcher ends with this component, with its exit code
  /// Exit codes that are a normal end, not a death (e.g. the controller's 1 after a failed step).
  std::vector<int> ok_exit{0};
  /// False for a process without a DDS participant (wmr-board): the supervisor does not wait
  /// for it.
  bool participant = true;
  /// A restarted component gets WMR_RESTART=n (n = 1, 2, ...) in its environment.
  RestartPolicy restart;
  /// The process it shares with the other components of that name (empty: its own). Resolved
  /// by group_processes(): the launcher only sees whole processes.
  std::string process;
  RealtimeSpec realtime;
};

struct Deployment {
  std::string name;
  std::optional<unsigned> domain;
  std::string backend;
  double grace_s = 3.0;
  std::map<std::string, std::string> env;
  std::vector<HostSpec> hosts;  ///< empty: one host, this one, on loopback
  std::optional<DiscoveryServerSpec> discovery_server;
  std::vector<ComponentSpec> components;
  /// DDS Security: the folder of `wmr security init` (relative: to the deployment file's folder,
  /// resolved by the launcher); every component gets it as $WMR_SECURE. Empty: no security.
  std::string security;

  [[nodiscard]] bool multi_host() const { return !hosts.empty(); }
  /// The host named `name`. @throws DeploymentError listing the hosts if there is none.
  [[nodiscard]] const HostSpec& host(const std::string& name) const;
};

/// Replaces the components that name a `process` by one component per process: `wmr-compose`
/// with each member's kind (its executable without "wmr-") and arguments, separated by "--".
/// The process takes the members' environment (merged), ok_exit (every member's) and exit_with
/// (any member's); their host, backend, restart policy and real-time settings must agree.
/// @throws DeploymentError naming the process and what does not fit.
void group_processes(Deployment& d);

/// `--compose GROUP=a,b,c` (wmr run, bench realtime): sets `process` = GROUP on the components
/// named a, b, c, then group_processes(). @throws std::invalid_argument naming the bad value.
void compose(Deployment& d, const std::vector<std::string>& specs);

/// `--realtime NAME:sched_fifo=P,cpus=A+B,mlockall`: the real-time settings of component (or
/// process) NAME. @throws std::invalid_argument naming the bad value.
void set_realtime(Deployment& d, const std::vector<std::string>& specs);

/// Reads and validates a deployment file. @throws DeploymentError ("file:line: reason").
Deployment load_deployment(const std::filesystem::path& path);

/// The same from text (`origin` names it in messages).
Deployment parse_deployment(const std::string& yaml_text, const std::string& origin);

/// The deployment as YAML text that parse_deployment() reads back.
std::string to_yaml(const Deployment& d);

}  // namespace wmr::launch
