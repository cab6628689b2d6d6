#include "launch/launcher.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <system_error>
#include <thread>
#include <vector>

#include "launch/dds_config.hpp"
#include "launch/domain_lock.hpp"

extern char** environ;  // NOLINT: POSIX

namespace wmr::launch {

namespace fs = std::filesystem;

namespace {

bool udp_port_free(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

unsigned pick_free_domain(unsigned first, unsigned last) {
  for (unsigned d = first; d <= last; ++d) {
    if (!try_lock_domain(d)) continue;  // domain_lock.hpp: private, held until exit
    const int base = 7400 + 250 * static_cast<int>(d);
    bool free = true;
    for (int off : {0, 1, 10, 11, 12, 13}) free = free && udp_port_free(base + off);
    if (free) return d;
  }
  throw std::runtime_error("no free DDS domain in " + std::to_string(first) + ".." +
                           std::to_string(last) + "; give --domain N");
}

std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<int> g_signal{0};
int g_wake_fd = -1;  // write end of the self-pipe

void on_signal(int sig) {
  g_signal.store(sig);
  if (g_wake_fd >= 0) {
    const char c = 1;
    [[maybe_unused]] const auto n = ::write(g_wake_fd, &c, 1);
  }
}

bool is_executable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::string find_executable(const ComponentSpec& c, const fs::path& exe_dir) {
  if (c.executable.find('/') != std::string::npos) {
    if (!is_executable(c.executable)) {
      throw DeploymentError("component " + c.name + ": '" + c.executable +
                            "' is not an executable file");
    }
    return c.executable;
  }
  if (!exe_dir.empty() && is_executable(exe_dir / c.executable)) {
    return (exe_dir / c.executable).string();
  }
  if (const char* path = std::getenv("PATH")) {
    std::string p = path;
    std::size_t start = 0;
    while (start <= p.size()) {
      const auto end = std::min(p.find(':', start), p.size());
      const fs::path candidate = fs::path(p.substr(start, end - start)) / c.executable;
      if (end > start && is_executable(candidate)) return candidate.string();
      start = end + 1;
    }
  }
  throw DeploymentError("component " + c.name + ": executable '" + c.executable +
                        "' not found in " + exe_dir.string() + " nor on PATH");
}

namespace {

/// The DDS Security folder every component gets (absolute), or "" for none.
/// @throws DeploymentError for a missing folder or a discovery server (no identity of its own).
std::string secure_dir_of(const Deployment& d, const LaunchOptions& o) {
  fs::path dir = !o.secure_dir.empty() ? fs::path(o.secure_dir) : fs::path(d.security);
  if (dir.empty()) return "";
  if (dir.is_relative() && o.secure_dir.empty()) dir = o.deployment_dir / dir;
  dir = fs::absolute(dir).lexically_normal();
  std::error_code ec;
  if (!fs::is_directory(dir / "identities", ec)) {
    throw DeploymentError("DDS Security folder '" + dir.string() +
                          "' has no identities: make it with tools/wmr security init " +
                          dir.string() + " --deployment FILE");
  }
  if (d.discovery_server) {
    throw DeploymentError("deployment " + d.name +
                          ": DDS Security with a discovery server is not supported (the server "
                          "has no identity); use peers (remove discovery_server)");
  }
  return dir.string();
}

/// Replaces ${VAR} by the value of VAR in `env` (then the process environment).
std::string expand(const std::string& s, const std::map<std::string, std::string>& env,
                   const std::string& where) {
  std::string out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s.compare(i, 2, "${") == 0) {
      const auto close = s.find('}', i + 2);
      if (close == std::string::npos)
        throw DeploymentError(where + ": unterminated ${ in '" + s + "'");
      const std::string name = s.substr(i + 2, close - i - 2);
      if (auto it = env.find(name); it != env.end()) {
        out += it->second;
      } else if (const char* v = std::getenv(name.c_str())) {
        out += v;
      } else {
        throw DeploymentError(where + ": ${" + name + "} is not set");
      }
      i = close + 1;
    } else {
      out += s[i++];
    }
  }
  return out;
}

/// In a forked child: its CPU affinity and scheduling class (inherited across exec). The error,
/// naming the setting and what to do; empty when applied.
std::string apply_realtime(const RealtimeSpec& r) {
  if (!r.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (const int cpu : r.cpus) CPU_SET(cpu, &set);
    if (::sched_setaffinity(0, sizeof(set), &set) != 0) {
      return "realtime.cpus: sched_setaffinity: " + std::string(std::strerror(errno)) +
             " (is every CPU listed online? nproc says how many there are)";
    }
  }
  if (r.sched_fifo) {
    sched_param p{};
    p.sched_priority = *r.sched_fifo;
    if (::sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      return "realtime.sched_fifo " + std::to_string(*r.sched_fifo) +
             ": sched_setscheduler: " + std::strerror(errno) +
             " (needs root, CAP_SYS_NICE or an rtprio limit: ulimit -r)";
    }
  }
  return {};
}

struct Child {
  std::string name;
  std::string netns_path;  ///< /run/netns/NAME to enter before exec; empty: this one
  bool service = false;    ///< the discovery server: stopped when the others have ended
  int restarts = 0;        ///< times it was started again (its RestartPolicy)
  RestartPolicy restart;   ///< its policy (the discovery server: 10 tries, at once)
  std::optional<Clock::time_point> restart_at;  ///< a restart is due then
  std::string exe;
  std::vector<std::string> argv;
  std::vector<std::string> envp;  ///< without WMR_RESTART (added for a restart)
  bool exit_with = false;
  std::vector<int> ok_exit;
  RealtimeSpec realtime;  ///< applied in the child before exec (mlockall: $WMR_MLOCKALL)
  pid_t pid = -1;
  int fd = -1;  ///< read end of its stdout+stderr pipe
  std::string partial;
  bool running = false;
  int status = 0;
  bool killed = false;
  long vm_hwm_kib = 0;  ///< the newest VmHWM seen
  double user_s = 0.0;
  double sys_s = 0.0;
};

void emit(const LaunchOptions& o, std::size_t width, const std::string& name,
          const std::string& line) {
  if (!o.echo && name != "launch") return;
  std::string text = name;
  text.resize(std::max(width, name.size()), ' ');
  text += " | " + line + "\n";
  std::fwrite(text.data(), 1, text.size(), o.out);
  std::fflush(o.out);
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  return "ended";
}

bool failed(int status, const std::vector<int>& ok_exit) {
  return !WIFEXITED(status) ||
         std::find(ok_exit.begin(), ok_exit.end(), WEXITSTATUS(status)) == ok_exit.end();
}

/// Reads what is available; emits complete lines. Returns false at EOF.
bool drain(Child& c, const LaunchOptions& o, std::size_t width) {
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(c.fd, buf, sizeof buf);
    if (n > 0) {
      c.partial.append(buf, static_cast<std::size_t>(n));
      std::size_t nl;
      while ((nl = c.partial.find('\n')) != std::string::npos) {
        emit(o, width, c.name, c.partial.substr(0, nl));
        c.partial.erase(0, nl + 1);
      }
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
    if (!c.partial.empty()) emit(o, width, c.name, c.partial);
    c.partial.clear();
    ::close(c.fd);
    c.fd = -1;
    return false;
  }
}

// ---- Fast DDS leaves /dev/shm files behind when a process is killed (DDS-NOTES.md) ----

std::set<std::string> fastdds_shm_files() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("fastrtps_", 0) == 0 || name.rfind("fast_datasharing_", 0) == 0 ||
        name.rfind("sem.fastrtps_", 0) == 0) {
      out.insert(e.path().string());
    }
  }
  return out;
}

bool lock_is_free(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  if (free) ::flock(fd, LOCK_UN);
  ::close(fd);
  return free;
}

/// The files under /dev/shm that a live process maps now (every /proc/PID/maps readable).
std::set<std::string> mapped_shm_files() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(e.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(" /dev/shm/");
      if (at != std::string::npos) out.insert(line.substr(at + 1));
    }
  }
  return out;
}

/// Removes the Fast DDS files created since `before` that nobody uses: a port segment whose
/// "<name>_el" lock is free (Fast DDS's own rule) or that has no lock and no process maps, with
/// its lock and mutex files; a data-sharing segment (fast_datasharing_*, no lock) that no process
/// maps. Returns how many segments it removed.
int remove_shm_zombies(const std::set<std::string>& before) {
  const auto now = fastdds_shm_files();
  const auto mapped = mapped_shm_files();
  int removed = 0;
  for (const auto& f : now) {
    if (before.count(f) != 0) continue;
    const std::string name = fs::path(f).filename().string();
    if (name.size() > 3 && name.compare(name.size() - 3, 3, "_el") == 0) continue;
    if (name.rfind("sem.", 0) == 0) continue;
    if (mapped.count(f) != 0) continue;
    const std::string lock = f + "_el";
    std::error_code ec;
    if (fs::exists(lock, ec) && !lock_is_free(lock)) continue;
    fs::remove(f, ec);
    fs::remove(lock, ec);
    fs::remove("/dev/shm/sem." + name + "_mutex", ec);
    ++removed;
  }
  return removed;
}

std::string join_names(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ",") + i;
  return out;
}

std::string hosts_with_components(const Deployment& d) {
  std::string out;
  for (const auto& h : d.hosts) {
    std::string names;
    for (const auto& c : d.components) {
      if (c.host == h.name) names += (names.empty() ? "" : " ") + c.name;
    }
    out += (out.empty() ? "" : "; ") + h.name + ": " + (names.empty() ? "nothing" : names);
  }
  return out;
}

/// A private folder for the generated DDS files, removed with this object.
struct GeneratedDir {
  fs::path path;
  GeneratedDir() {
    std::string tmpl = (fs::temp_directory_path() / "wmr-launch-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      throw std::system_error(errno, std::generic_category(), "mkdtemp " + tmpl);
    }
    path = tmpl;
  }
  ~GeneratedDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  GeneratedDir(const GeneratedDir&) = delete;
  GeneratedDir& operator=(const GeneratedDir&) = delete;
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path f = path / name;
    std::ofstream out(f);
    out << text;
    if (!out) throw DeploymentError("cannot write " + f.string());
    return f;
  }
};

}  // namespace

std::vector<ComponentSpec> components_to_run(const Deployment& d, const LaunchOptions& o) {
  if (!d.multi_host()) {
    if (!o.host.empty()) {
      throw DeploymentError("--host " + o.host + ": deployment " + d.name +
                            " names no hosts (it runs on this machine only)");
    }
    if (!o.netns_of.empty()) {
      throw DeploymentError("deployment " + d.name +
                            " names no hosts: nothing to put in network "
                            "namespaces");
    }
    return d.components;
  }
  if (o.host.empty() && o.netns_of.empty()) {
    throw DeploymentError("deployment " + d.name + " names hosts (" + hosts_with_components(d) +
                          "): give --host NAME to start one host's part, or run every host on "
                          "this machine in network namespaces (tools/wmr run --hosts netns)");
  }
  if (!o.host.empty()) (void)d.host(o.host);  // throws, listing the hosts
  for (const auto& h : d.hosts) {
    if (o.host.empty() && o.netns_of.count(h.name) == 0) {
      throw DeploymentError("host " + h.name + " has no network namespace to run in");
    }
  }
  std::vector<ComponentSpec> out;
  if (d.discovery_server && (o.host.empty() || o.host == d.discovery_server->host)) {
    ComponentSpec s;
    s.name = "discovery_server";
    s.host = d.discovery_server->host;
    s.executable = "fast-discovery-server";
    s.args = {"-i", "0", "-x", "${WMR_DISCOVERY_SERVER_XML}"};
    s.participant = false;
    s.ok_exit = {0, 1};
    // It serves the whole deployment: started again at once whenever it ends while others run
    // (the components already matched keep talking meanwhile; docs/DEPLOYMENT.md).
    s.restart = {RestartPolicy::Mode::kOnFailure, 10, 0.0, 0.0};
    out.push_back(std::move(s));
  }
  for (const auto& c : d.components) {
    if (o.host.empty() || c.host == o.host) out.push_back(c);
  }
  if (out.empty()) {
    throw DeploymentError("host " + o.host + " runs no component of deployment " + d.name + " (" +
                          hosts_with_components(d) + ")");
  }
  return out;
}

namespace {
bool is_service(const ComponentSpec& c) {
  return c.executable == "fast-discovery-server" && c.name == "discovery_server";
}
}  // namespace

fs::path self_dir() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : p.parent_path();
}

int run_deployment(const Deployment& d, const LaunchOptions& o) {
  for (const auto& [name, backend] : o.backend_of) {
    bool known = false;
    for (const auto& c : d.components) known = known || c.name == name;
    if (!known) throw DeploymentError("backend of '" + name + "': no such component");
  }

  // Everything is resolved before anything starts.
  const std::vector<ComponentSpec> specs = components_to_run(d, o);
  std::optional<GeneratedDir> generated;
  std::map<std::string, std::string> dds_files;  // "host/backend" → generated file
  if (d.multi_host()) {
    generated.emplace();
    for (const auto& h : d.hosts) {
      dds_files[h.name + "/fastdds"] =
          generated->write(h.name + ".fastdds.xml", fastdds_profile_xml(d, h)).string();
      if (!d.discovery_server) {
        dds_files[h.name + "/cyclonedds"] =
            generated->write(h.name + ".cyclonedds.xml", cyclonedds_config_xml(d, h)).string();
      }
    }
    if (d.discovery_server) {
      dds_files["discovery_server"] =
          generated->write("discovery_server.xml", discovery_server_xml(d)).string();
    }
  }
  const std::string expect = join_names(expected_participants(d));
  char host[64] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string run_id = std::string(host) + "-" + std::to_string(::getpid()) + "-" +
                             std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                std::chrono::system_clock::now().time_since_epoch())
                                                .count());
  const std::string allow = join_names(host_addresses(d));
  std::vector<Child> children;
  std::set<std::string> backends;  ///< of the secure participants
  std::size_t width = 6;
  for (const auto& spec : specs) {
    Child c;
    c.name = spec.name;
    c.service = is_service(spec);
    if (auto it = o.netns_of.find(spec.host); it != o.netns_of.end()) {
      c.netns_path = "/run/netns/" + it->second;
    }
    c.exit_with = spec.exit_with;
    c.ok_exit = spec.ok_exit;
    c.restart = spec.restart;
    c.realtime = spec.realtime;
    c.exe = find_executable(spec, o.exe_dir);
    std::map<std::string, std::string> env;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string kv = *e;
      const auto eq = kv.find('=');
      if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    if (d.domain) env["WMR_DOMAIN"] = std::to_string(*d.domain);
    if (o.domain) env["WMR_DOMAIN"] = std::to_string(*o.domain);
    if (!d.backend.empty()) env["WMR_BACKEND"] = d.backend;
    if (!o.backend.empty()) env["WMR_BACKEND"] = o.backend;
    for (const auto& [k, v] : d.env) env[k] = expand(v, env, d.name + ": env " + k);
    if (!spec.backend.empty()) env["WMR_BACKEND"] = spec.backend;
    if (auto it = o.backend_of.find(spec.name); it != o.backend_of.end()) {
      env["WMR_BACKEND"] = it->second;
    }
    for (const auto& [k, v] : spec.env) env[k] = expand(v, env, spec.name + ": env " + k);
    if (const auto secure = secure_dir_of(d, o); !secure.empty()) {
      env["WMR_SECURE"] = secure;
      env["WMR_IDENTITY"] = spec.name;
    }
    env.erase("WMR_RESTART");    // set for a restart only (spawn), never inherited
    env["WMR_RUN_ID"] = run_id;  // this launch: a restarted recorder continues only its own
    env["WMR_COMPONENT"] = spec.name;
    env["WMR_HOST"] = spec.host.empty() ? "local" : spec.host;
    env["WMR_EXPECT"] = expect;
    if (spec.realtime.mlockall) env["WMR_MLOCKALL"] = "1";
    if (d.multi_host()) {
      const auto b = env.find("WMR_BACKEND");
      const std::string backend = b == env.end() || b->second.empty() ? "fastdds" : b->second;
      if (c.service) {
        env["WMR_DISCOVERY_SERVER_XML"] = dds_files.at("discovery_server");
      } else if (auto f = dds_files.find(spec.host + "/" + backend); f != dds_files.end()) {
        env["WMR_DDS_PROFILE"] = f->second;
      } else {
        throw DeploymentError(spec.name + ": backend " + backend + " cannot join deployment " +
                              d.name +
                              " (Cyclone DDS cannot be a client of the Fast DDS discovery "
                              "server)");
      }
      env["WMR_DDS_ALLOW"] = allow;
    }
    c.argv.push_back(c.exe);
    for (const auto& a : spec.args) c.argv.push_back(expand(a, env, spec.name + ": args"));
    for (const auto& [k, v] : env) c.envp.push_back(k + "=" + v);
    width = std::max(width, c.name.size());
    if (spec.participant && env.count("WMR_SECURE") != 0) {
      const auto be = env.find("WMR_BACKEND");
      backends.insert(be == env.end() || be->second.empty() ? "fastdds" : be->second);
    }
    children.push_back(std::move(c));
  }
  // Secure Fast DDS 2.9 and Cyclone 0.10 participants fail their handshake (docs/SECURITY.md,
  // "Secure interop"): a mixed secure deployment would never discover itself.
  const char* mixed_ok = std::getenv("WMR_SECURITY_ALLOW_MIXED");
  if (backends.size() > 1 && !(mixed_ok != nullptr && std::string_view(mixed_ok) == "1")) {
    throw DeploymentError(
        "deployment " + d.name +
        ": DDS Security with both fastdds and cyclonedds components: secure Fast DDS 2.9 and "
        "Cyclone DDS 0.10 participants fail their handshake (\"Failed to convert octet sequence "
        "to ASN1 integer\", docs/SECURITY.md); run a secure deployment on one backend");
  }

  int wake[2];
  if (::pipe2(wake, O_CLOEXEC | O_NONBLOCK) != 0)
    throw std::system_error(errno, std::generic_category(), "pipe");
  g_wake_fd = wake[1];
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);
  const auto shm_before = fastdds_shm_files();
  const pid_t launcher = ::getpid();

  int result = 0;
  bool stopping = false;
  Clock::time_point kill_at{};
  auto stop_all = [&](const std::string& why, int code) {
    if (stopping) return;
    stopping = true;
    result = code;
    emit(o, width, "launch", why + ": stopping every component");
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      if (it->running) ::kill(it->pid, SIGINT);
    }
    kill_at = Clock::now() + std::chrono::milliseconds(static_cast<long>(d.grace_s * 1000.0));
  };

  // Starts `c`; false (and everything is being stopped) if it could not be.
  auto spawn = [&](Child& c) -> bool {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      stop_all("pipe failed", kComponentDied);
      return false;
    }
    std::vector<char*> argv;
    for (auto& a : c.argv) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env = c.envp;
    if (c.restarts > 0) env.push_back("WMR_RESTART=" + std::to_string(c.restarts));
    std::vector<char*> envp;
    for (auto& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      // Child: its own process group (the launcher decides who gets which signal), dies with the
      // launcher, output into the pipe, default signal handling.
      ::setpgid(0, 0);
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != launcher) ::_exit(127);
      ::signal(SIGINT, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      ::dup2(fds[1], 2);
      if (!c.netns_path.empty()) {
        const int ns = ::open(c.netns_path.c_str(), O_RDONLY | O_CLOEXEC);
        if (ns < 0 || ::setns(ns, CLONE_NEWNET) != 0) {
          const std::string msg =
              "cannot enter network namespace " + c.netns_path + ": " + std::strerror(errno) + "\n";
          [[maybe_unused]] const auto n = ::write(2, msg.data(), msg.size());
          ::_exit(127);
        }
        ::close(ns);
      }
      if (const std::string err = apply_realtime(c.realtime); !err.empty()) {
        const std::string msg = c.name + ": " + err + "\n";
        [[maybe_unused]] const auto n = ::write(2, msg.data(), msg.size());
        ::_exit(127);
      }
      const int devnull = ::open("/dev/null", O_RDONLY);
      if (devnull >= 0) ::dup2(devnull, 0);
      ::dup2(fds[1], 1);
      ::dup2(fds[1], 2);
      ::execve(argv[0], argv.data(), envp.data());
      const std::string msg = std::string("exec ") + argv[0] + ": " + std::strerror(errno) + "\n";
      [[maybe_unused]] const auto n = ::write(2, msg.data(), msg.size());
      ::_exit(127);
    }
    ::close(fds[1]);
    if (pid < 0) {
      ::close(fds[0]);
      stop_all(std::string("fork failed: ") + std::strerror(errno), kComponentDied);
      return false;
    }
    ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
    c.pid = pid;
    c.fd = fds[0];
    c.running = true;
    std::string line =
        "started " + c.name + " (pid " + std::to_string(pid) + ")" +
        (c.netns_path.empty() ? "" : " in " + fs::path(c.netns_path).filename().string()) + ":";
    for (std::size_t i = 0; i < c.argv.size(); ++i) {
      line += " " + (i == 0 ? fs::path(c.argv[i]).filename().string() : c.argv[i]);
    }
    emit(o, width, "launch", line);
    return true;
  };
  for (auto& c : children) {
    if (!spawn(c)) break;
  }

  for (;;) {
    std::vector<pollfd> pfds;
    std::vector<Child*> owners;
    pfds.push_back({wake[0], POLLIN, 0});
    owners.push_back(nullptr);
    for (auto& c : children) {
      if (c.fd >= 0) {
        pfds.push_back({c.fd, POLLIN, 0});
        owners.push_back(&c);
      }
    }
    ::poll(pfds.data(), pfds.size(), 50);
    for (std::size_t i = 0; i < pfds.size(); ++i) {
      if (pfds[i].revents == 0) continue;
      if (owners[i] == nullptr) {
        char b[16];
        while (::read(wake[0], b, sizeof b) > 0) {
        }
      } else {
        drain(*owners[i], o, width);
      }
    }
    for (auto& c : children) {
      if (!c.running) continue;
      if (o.stats != nullptr) {
        // Peak RSS while it runs; CPU times once it exited, before it is reaped.
        c.vm_hwm_kib = std::max(c.vm_hwm_kib, read_vm_hwm_kib(c.pid));
        siginfo_t info{};
        if (::waitid(P_PID, static_cast<id_t>(c.pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
            info.si_pid != c.pid) {
          continue;  // still running
        }
        read_cpu_times(c.pid, c.user_s, c.sys_s);
      }
      int status = 0;
      const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
      if (r != c.pid) continue;
      c.running = false;
      c.status = status;
      if (c.fd >= 0) drain(c, o, width);
      emit(o, width, "launch", c.name + " " + describe_status(status));
      if (stopping) continue;
      // A death (a signal; for any but exit_with also an exit code not in ok_exit; for the
      // discovery server any end) under a restart policy: started again after its backoff, the
      // others keep running.
      const bool died =
          c.service || WIFSIGNALED(status) || (!c.exit_with && failed(status, c.ok_exit));
      if (died && c.restart.mode == RestartPolicy::Mode::kOnFailure &&
          c.restarts < c.restart.max_tries) {
        if (WIFSIGNALED(status)) {
          const int n = remove_shm_zombies(shm_before);
          if (n > 0)
            emit(o, width, "launch",
                 "removed " + std::to_string(n) + " Fast DDS /dev/shm segment(s) it left");
        }
        const double wait = c.restart.backoff_before(c.restarts + 1);
        c.restart_at = Clock::now() + std::chrono::microseconds(static_cast<long>(wait * 1e6));
        emit(o, width, "launch",
             "restarting " + c.name + " in " + shortest(wait) + " s (restart " +
                 std::to_string(c.restarts + 1) + " of at most " +
                 std::to_string(c.restart.max_tries) + ")");
        continue;
      }
      if (c.exit_with) {
        stop_all("end of the task (" + c.name + " exited)",
                 WIFEXITED(status) ? WEXITSTATUS(status) : kComponentDied);
      } else if (failed(status, c.ok_exit)) {
        stop_all(c.name + " died" +
                     (c.restart.mode == RestartPolicy::Mode::kOnFailure
                          ? " (after " + std::to_string(c.restarts) + " restarts, its most)"
                          : std::string()),
                 kComponentDied);
      }
    }
    for (auto& c : children) {
      if (c.running || !c.restart_at || Clock::now() < *c.restart_at) continue;
      c.restart_at.reset();
      if (stopping) continue;
      if (c.fd >= 0) ::close(c.fd);
      c.fd = -1;
      c.partial.clear();
      ++c.restarts;
      spawn(c);
    }
    if (const int sig = g_signal.exchange(0); sig != 0) {
      if (stopping) {
        kill_at = Clock::now();  // a second Ctrl-C: no more grace
      } else {
        stop_all(std::string("got ") + strsignal(sig), kInterrupted);
      }
    }
    if (!stopping) {
      // The discovery server serves the others: once they have all ended, it is stopped.
      const bool others_running = std::any_of(children.begin(), children.end(), [](const Child& c) {
        return (c.running || c.restart_at) && !c.service;
      });
      const bool services_running = std::any_of(
          children.begin(), children.end(), [](const Child& c) { return c.running && c.service; });
      if (!others_running && services_running) {
        const bool any_failed = std::any_of(children.begin(), children.end(), [](const Child& c) {
          return !c.service && failed(c.status, c.ok_exit);
        });
        stop_all("every component of this part ended", any_failed ? kComponentDied : 0);
      }
    }
    const bool any_running = std::any_of(children.begin(), children.end(), [&](const Child& c) {
      return c.running || (c.restart_at && !stopping);
    });
    if (!any_running) {
      if (!stopping) {
        // Nothing marked exit_with: the deployment ends when every component has.
        const bool any_failed = std::any_of(children.begin(), children.end(), [](const Child& c) {
          return failed(c.status, c.ok_exit);
        });
        result = any_failed ? kComponentDied : 0;
      }
      break;
    }
    if (stopping && Clock::now() >= kill_at) {
      for (auto& c : children) {
        if (c.running && !c.killed) {
          emit(o, width, "launch", c.name + " did not stop within the grace period: SIGKILL");
          ::kill(c.pid, SIGKILL);
          c.killed = true;
        }
      }
    }
  }
  // What is left in the pipes (a grandchild may keep one open: do not wait for it long).
  const auto drain_until = Clock::now() + std::chrono::milliseconds(200);
  for (auto& c : children) {
    while (c.fd >= 0 && Clock::now() < drain_until) {
      pollfd p{c.fd, POLLIN, 0};
      if (::poll(&p, 1, 20) > 0) {
        drain(c, o, width);
      } else if (Clock::now() >= drain_until) {
        break;
      }
    }
    if (c.fd >= 0) ::close(c.fd);
    c.fd = -1;
  }
  if (o.stats != nullptr) {
    for (const auto& c : children) {
      o.stats->push_back({c.name, c.pid, c.user_s, c.sys_s, c.vm_hwm_kib, c.status});
    }
  }
  // Whatever a killed component (or one killed earlier and restarted) left, now that none runs.
  if (const int n = remove_shm_zombies(shm_before); n > 0) {
    emit(
        o, width, "launch",
        "removed " + std::to_string(n) + " Fast DDS /dev/shm segment(s) left by killed components");
  }

  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  g_wake_fd = -1;
  ::close(wake[0]);
  ::close(wake[1]);
  return result;
}

/// VmHWM of /proc/PID/status in KiB (0: none, e.g. a zombie).
long read_vm_hwm_kib(pid_t pid) {
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/status").c_str(), "r");
  if (f == nullptr) return 0;
  char line[256];
  long kib = 0;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
  }
  std::fclose(f);
  return kib;
}

/// utime and stime (fields 14 and 15) of /proc/PID/stat, in s. False if unreadable.
bool read_cpu_times(pid_t pid, double& user_s, double& sys_s) {
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (f == nullptr) return false;
  char buf[1024];
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  buf[n] = '\0';
  // The command name (field 2) is in parentheses and may contain spaces: parse after the last ')'.
  const char* p = std::strrchr(buf, ')');
  if (p == nullptr) return false;
  unsigned long utime = 0;
  unsigned long stime = 0;
  // Fields 3..15 after ")": state ppid pgrp session tty tpgid flags minflt cminflt majflt cmajflt
  // utime stime.
  if (std::sscanf(p + 1, " %*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %lu %lu", &utime, &stime) !=
      2) {
    return false;
  }
  const double tick = static_cast<double>(::sysconf(_SC_CLK_TCK));
  user_s = static_cast<double>(utime) / tick;
  sys_s = static_cast<double>(stime) / tick;
  return true;
}

}  // namespace wmr::launch
