#pragma once
/// @file Runs a deployment on the local host: starts every component (fork/exec, each in its own
/// process group), prefixes each of its output lines with its name, watches them, and stops them
/// all — SIGINT by PID, then SIGKILL after the grace period — when
///   - the component marked `exit_with` exits (the end of the task): its exit code is the result;
///   - another component dies (non-zero exit or a signal): the result is kComponentDied;
///   - the launcher gets SIGINT/SIGTERM: the result is kInterrupted.
/// A component that exits with 0 before the end is reported and not waited for.
/// Fast DDS shared-memory files that a killed component left in /dev/shm are removed.
///
/// Every component gets WMR_COMPONENT (its name), WMR_HOST (its host, "local" without hosts) and
/// WMR_EXPECT (every component's "name@host": the supervisor waits for them). A multi-host
/// deployment runs one host's part (LaunchOptions::host) or every host's part, each in its
/// network namespace (LaunchOptions::netns_of); each component then also gets WMR_DDS_PROFILE,
/// its host's generated DDS file (dds_config.hpp), and WMR_DDS_ALLOW, the hosts' addresses. A
/// discovery server of the deployment is started first on its host.

#include <sys/types.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "launch/deployment.hpp"

namespace wmr::launch {

inline constexpr int kComponentDied = 3;
inline constexpr int kInterrupted = 130;

/// What a component cost (LaunchOptions::stats): CPU time from /proc/PID/stat (utime, stime) read
/// when it has exited but is not yet reaped, and its peak resident set (VmHWM of
/// /proc/PID/status), sampled every 50 ms while it runs (a zombie has none).
struct ProcessStats {
  std::string name;
  int pid = -1;
  double user_s = 0.0;
  double sys_s = 0.0;
  long vm_hwm_kib = 0;
  int status = 0;  ///< as waitpid reports it
};

struct LaunchOptions {
  /// Where relative executable names are looked up first (then PATH): the launcher's own folder.
  std::filesystem::path exe_dir;
  std::optional<unsigned> domain;                 ///< overrides the deployment's domain
  std::string backend;                            ///< overrides the deployment's backend
  std::map<std::string, std::string> backend_of;  ///< component name → backend
  std::FILE* out = stdout;                        ///< where the prefixed lines go
  bool echo = true;                               ///< false: component output is dropped
  std::vector<ProcessStats>* stats = nullptr;     ///< filled per component when given
  /// A multi-host deployment: the host whose part this launcher runs.
  std::string host;
  /// A multi-host deployment on one machine: host → network namespace it runs in (every host).
  std::map<std::string, std::string> netns_of;
  /// DDS Security folder of every component (overrides the deployment's `security`, which is
  /// relative to `deployment_dir`).
  std::string secure_dir;
  std::filesystem::path deployment_dir;
};

/// A DDS domain in [first, last] whose first participant ports (7400 + 250·d + 0, 1, 10..13) are
/// unused, held by a lock file (domain_lock.hpp: private to the user, removed at exit) for the rest
/// of this process (so that concurrent runs never share one). @throws std::runtime_error naming the
/// range when none is free.
unsigned pick_free_domain(unsigned first, unsigned last);

/// `v` in the shortest form that reads back to the same double (for command-line arguments).
std::string shortest(double v);

/// Checks that every executable exists, then runs the deployment to its end (see the file
/// comment). @throws DeploymentError before anything starts (missing executable, unknown
/// component in backend_of, undefined ${VAR}, a multi-host deployment without a host or
/// namespaces, a host with nothing to run).
int run_deployment(const Deployment& deployment, const LaunchOptions& options);

/// The executable a component runs: absolute or relative paths as given, a bare name in
/// `exe_dir`, then on PATH. @throws DeploymentError naming the component if there is none.
std::string find_executable(const ComponentSpec& component, const std::filesystem::path& exe_dir);

/// The components `o` runs of `d` (one host's, or all), with the deployment's discovery server
/// first on its host. @throws DeploymentError as run_deployment.
std::vector<ComponentSpec> components_to_run(const Deployment& d, const LaunchOptions& o);

/// The folder of the running executable (/proc/self/exe).
std::filesystem::path self_dir();

/// VmHWM (peak resident set) of /proc/PID/status in KiB (0: none, e.g. a zombie).
long read_vm_hwm_kib(pid_t pid);
/// utime and stime of /proc/PID/stat, in s. False if unreadable.
bool read_cpu_times(pid_t pid, double& user_s, double& sys_s);

}  // namespace wmr::launch
