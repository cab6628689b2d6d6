#include "launch/netns.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace wmr::launch {

int run_command(const std::vector<std::string>& argv, std::string* output) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0) {
      out.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  if (pid < 0) return -1;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (output != nullptr) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

namespace {

void must(const std::vector<std::string>& argv) {
  std::string out;
  const int rc = run_command(argv, &out);
  if (rc != 0) {
    std::string cmd;
    for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    throw std::runtime_error("'" + cmd + "' failed (exit " + std::to_string(rc) + ")" +
                             (out.empty() ? std::string() : ": " + out));
  }
}

bool is_private(std::uint32_t a) {
  return (a >> 24) == 10 || (a >> 20) == ((172u << 4) | 1u) || (a >> 16) == ((192u << 8) | 168u);
}

bool valid_name(const std::string& s, std::size_t max) {
  return !s.empty() && s.size() <= max &&
         s.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") == std::string::npos;
}

}  // namespace

double parse_rate(const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string unit = text.substr(used);
  double scale = 0.0;
  if (unit.empty() || unit == "bit") scale = 1.0;
  if (unit == "kbit") scale = 1e3;
  if (unit == "mbit") scale = 1e6;
  if (used == 0 || scale == 0.0 || !std::isfinite(v) || v * scale < 1200.0 || v * scale > 1e10) {
    throw std::invalid_argument("rate '" + text +
                                "': expected N[bit|kbit|mbit] between 1200bit and 10000mbit");
  }
  return v * scale;
}

NetnsSet::NetnsSet(std::string prefix, std::vector<NetnsHost> hosts)
    : prefix_(std::move(prefix)), hosts_(std::move(hosts)) {
  if (!valid_name(prefix_, 10) || prefix_.find('-') != std::string::npos) {
    throw std::invalid_argument("namespace prefix '" + prefix_ + "': expected 1-10 of [a-z0-9_]");
  }
  if (hosts_.empty() || hosts_.size() > 32) {
    throw std::invalid_argument("network namespaces: expected 1 to 32 hosts");
  }
  std::uint32_t subnet = 0;
  for (std::size_t i = 0; i < hosts_.size(); ++i) {
    const auto& h = hosts_[i];
    if (!valid_name(h.name, 40) || h.name == "br") {
      throw std::invalid_argument("host name '" + h.name +
                                  "': expected lower-case letters, digits, '_' or '-' (not 'br')");
    }
    in_addr a{};
    if (::inet_pton(AF_INET, h.address.c_str(), &a) != 1 || !is_private(ntohl(a.s_addr))) {
      throw std::invalid_argument(
          "host " + h.name + ": address '" + h.address +
          "': expected a private IPv4 address (10/8, 172.16/12, 192.168/16): the namespaces' "
          "addresses exist inside them only");
    }
    const std::uint32_t net = ntohl(a.s_addr) & 0xffffff00u;
    const std::uint32_t low = ntohl(a.s_addr) & 0xffu;
    if (low == 0 || low == 255) {
      throw std::invalid_argument("host " + h.name + ": address " + h.address +
                                  " is a network or broadcast address of its /24");
    }
    if (i == 0) subnet = net;
    if (net != subnet) {
      throw std::invalid_argument("host " + h.name + ": address " + h.address +
                                  " is not in the /24 of " + hosts_[0].address +
                                  " (the namespaces share one bridge)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (hosts_[j].name == h.name || hosts_[j].address == h.address) {
        throw std::invalid_argument("hosts " + hosts_[j].name + " and " + h.name +
                                    " share a name or an address");
      }
    }
  }
}

NetnsSet::~NetnsSet() {
  if (made_) down();
}

std::string NetnsSet::namespace_of(const std::string& host) const {
  return prefix_ + "-" + hosts_[index_of(host)].name;
}

std::map<std::string, std::string> NetnsSet::namespaces() const {
  std::map<std::string, std::string> out;
  for (const auto& h : hosts_) out[h.name] = prefix_ + "-" + h.name;
  return out;
}

std::size_t NetnsSet::index_of(const std::string& host) const {
  for (std::size_t i = 0; i < hosts_.size(); ++i) {
    if (hosts_[i].name == host) return i;
  }
  throw std::invalid_argument("no host '" + host + "' in the network namespaces " + prefix_);
}

void NetnsSet::up() {
  down();  // what a killed earlier run of this prefix left
  made_ = true;
  try {
    const std::string br = prefix_ + "-br";
    must({"ip", "netns", "add", br});
    must({"ip", "-n", br, "link", "add", "br0", "type", "bridge"});
    must({"ip", "-n", br, "link", "set", "br0", "up"});
    for (std::size_t i = 0; i < hosts_.size(); ++i) {
      const std::string ns = prefix_ + "-" + hosts_[i].name;
      const std::string port = "v" + std::to_string(i);
      must({"ip", "netns", "add", ns});
      must({"ip", "-n", ns, "link", "set", "lo", "up"});
      // Both ends are made inside the namespaces: nothing appears in the caller's.
      must({"ip", "-n", br, "link", "add", port, "type", "veth", "peer", "name", "eth0", "netns",
            ns});
      must({"ip", "-n", br, "link", "set", port, "master", "br0", "up"});
      must({"ip", "-n", ns, "addr", "add", hosts_[i].address + "/24", "dev", "eth0"});
      must({"ip", "-n", ns, "link", "set", "eth0", "up"});
    }
  } catch (...) {
    down();
    made_ = false;
    throw;
  }
}

void NetnsSet::down() noexcept {
  remove_namespaces(prefix_);
}

void remove_namespaces(const std::string& prefix) noexcept {
  try {
    for (const auto& ns : namespaces_with_prefix(prefix)) {
      (void)run_command({"ip", "netns", "del", ns});  // its veth ends and qdiscs go with it
    }
  } catch (...) {
  }
}

void NetnsSet::set_rate(const std::string& host, const LinkRate& rate) {
  const std::size_t i = index_of(host);
  // A bucket of at least one full frame (1600 B) and 0.1 s of the rate; 400 ms of queue.
  const long burst = std::max(1600L, std::lround(rate.bits_per_s / 8.0 / 10.0));
  const std::string r = std::to_string(std::lround(rate.bits_per_s)) + "bit";
  for (const auto& [ns, dev] : {std::pair{prefix_ + "-" + hosts_[i].name, std::string("eth0")},
                                std::pair{prefix_ + "-br", "v" + std::to_string(i)}}) {
    (void)run_command({"tc", "-n", ns, "qdisc", "del", "dev", dev, "root"});
    must({"tc", "-n", ns, "qdisc", "add", "dev", dev, "root", "tbf", "rate", r, "burst",
          std::to_string(burst), "latency", "400ms"});
  }
}

void NetnsSet::set_link(const std::string& host, bool up) {
  must({"ip", "-n", namespace_of(host), "link", "set", "eth0", up ? "up" : "down"});
}

NetnsSet::LinkBytes NetnsSet::link_bytes(const std::string& host) const {
  std::string out;
  const std::vector<std::string> cmd{"ip",   "-n",  namespace_of(host), "-s", "-j", "link",
                                     "show", "eth0"};
  if (run_command(cmd, &out) != 0) {
    throw std::runtime_error("cannot read the link counters of host " + host + ": " + out);
  }
  const auto j = nlohmann::json::parse(out, nullptr, /*allow_exceptions=*/false);
  if (!j.is_array() || j.empty() || !j[0].contains("stats64")) {
    throw std::runtime_error("unexpected output of ip -s -j link show: " + out);
  }
  const auto& st = j[0]["stats64"];
  return {st["tx"]["bytes"].get<std::uint64_t>(), st["rx"]["bytes"].get<std::uint64_t>()};
}

std::vector<std::string> namespaces_with_prefix(const std::string& prefix) {
  std::string out;
  if (run_command({"ip", "netns", "list"}, &out) != 0) return {};
  std::vector<std::string> found;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    const std::string name = line.substr(0, line.find(' '));
    if (name.rfind(prefix + "-", 0) == 0) found.push_back(name);
  }
  return found;
}

}  // namespace wmr::launch
