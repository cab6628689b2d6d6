#include "launch/deployment.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "launch/launcher.hpp"
#include "wmr/config/yaml_reader.hpp"

namespace wmr::launch {

namespace {

bool has_host(const Deployment& d, const std::string& name) {
  return std::any_of(d.hosts.begin(), d.hosts.end(),
                     [&](const HostSpec& h) { return h.name == name; });
}

std::string host_names(const Deployment& d) {
  std::string out;
  for (const auto& h : d.hosts) out += (out.empty() ? "" : ", ") + h.name;
  return out;
}

class Reader : public config::YamlReader<DeploymentError> {
 public:
  using YamlReader::YamlReader;

  bool boolean(const YAML::Node& n, const std::string& what) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(n, what + " must be true/false");
    return v;
  }

  std::map<std::string, std::string> env(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) fail(n, what + " must be a mapping of NAME: value");
    std::map<std::string, std::string> out;
    for (const auto& kv : n) {
      const auto key = text(kv.first, what + " key");
      if (key.empty() || key.find('=') != std::string::npos) {
        fail(kv.first, what + ": bad variable name '" + key + "'");
      }
      out[key] = text(kv.second, what + "." + key);
    }
    return out;
  }

  std::string backend(const YAML::Node& n, const std::string& what) const {
    const auto b = text(n, what);
    if (b != "fastdds" && b != "cyclonedds") {
      fail(n, what + " = '" + b + "': expected fastdds or cyclonedds");
    }
    return b;
  }

  std::string name(const YAML::Node& n, const std::string& what) const {
    const std::string v = text(n, what);
    if (v.empty() ||
        v.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                            "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos) {
      fail(n, what + " '" + v + "' must be letters, digits, '_' or '-'");
    }
    return v;
  }

  HostSpec host(const YAML::Node& n, std::size_t index) const {
    const std::string what = "host " + std::to_string(index + 1);
    if (!n.IsMap()) fail(n, what + " must be a mapping {name: NAME, address: A.B.C.D}");
    only_keys(n, {"name", "address"}, what);
    if (!n["name"]) fail(n, what + ": 'name' is required");
    if (!n["address"]) fail(n, what + ": 'address' is required (its IPv4 address)");
    HostSpec h;
    h.name = name(n["name"], what + ".name");
    h.address = text(n["address"], h.name + ".address");
    in_addr a{};
    if (::inet_pton(AF_INET, h.address.c_str(), &a) != 1) {
      fail(n["address"], h.name + ".address '" + h.address +
                             "': expected an IPv4 address in dotted decimal (a.b.c.d)");
    }
    const auto first = ntohl(a.s_addr) >> 24;
    if (a.s_addr == 0 || (first >= 224 && first <= 239) || first == 255) {
      fail(n["address"], h.name + ".address '" + h.address +
                             "': a wildcard, multicast or broadcast address cannot be a host's");
    }
    return h;
  }

  ComponentSpec component(const YAML::Node& n, std::size_t index) const {
    const std::string what = "component " + std::to_string(index + 1);
    only_keys(n,
              {"name", "host", "executable", "args", "env", "backend", "exit_with", "ok_exit",
               "participant", "restart", "process", "realtime"},
              what);
    ComponentSpec c;
    if (!n["name"]) fail(n, what + ": 'name' is required");
    c.name = name(n["name"], what + ": name");
    if (n["host"]) c.host = name(n["host"], c.name + ".host");
    if (n["participant"]) c.participant = boolean(n["participant"], c.name + ".participant");
    if (!n["executable"]) fail(n, what + " (" + c.name + "): 'executable' is required");
    c.executable = text(n["executable"], c.name + ".executable");
    if (c.executable.empty()) fail(n["executable"], c.name + ".executable is empty");
    if (n["args"]) {
      if (!n["args"].IsSequence()) fail(n["args"], c.name + ".args must be a list of strings");
      for (const auto& a : n["args"]) c.args.push_back(text(a, c.name + ".args item"));
    }
    if (n["env"]) c.env = env(n["env"], c.name + ".env");
    if (n["backend"]) c.backend = backend(n["backend"], c.name + ".backend");
    if (n["exit_with"]) c.exit_with = boolean(n["exit_with"], c.name + ".exit_with");
    if (n["ok_exit"]) {
      const YAML::Node codes = n["ok_exit"];
      if (!codes.IsSequence()) fail(codes, c.name + ".ok_exit must be a list of exit codes");
      c.ok_exit.clear();
      for (const auto& code : codes) {
        c.ok_exit.push_back(static_cast<int>(integer(code, c.name + ".ok_exit item", 0, 255)));
      }
    }
    if (n["restart"]) c.restart = restart(n["restart"], c.name + ".restart");
    if (n["process"]) c.process = name(n["process"], c.name + ".process");
    if (n["realtime"]) c.realtime = realtime(n["realtime"], c.name + ".realtime");
    return c;
  }

  /// {sched_fifo: 1..99, cpus: [N, ...], mlockall: bool}
  RealtimeSpec realtime(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) fail(n, what + " must be a mapping {sched_fifo: P, cpus: [N], mlockall: B}");
    only_keys(n, {"sched_fifo", "cpus", "mlockall"}, what);
    RealtimeSpec r;
    if (n["sched_fifo"]) {
      r.sched_fifo = static_cast<int>(integer(n["sched_fifo"], what + ".sched_fifo", 1, 99));
    }
    if (n["cpus"]) {
      if (!n["cpus"].IsSequence() || n["cpus"].size() == 0) {
        fail(n["cpus"], what + ".cpus must be a non-empty list of CPU numbers");
      }
      for (const auto& cpu : n["cpus"]) {
        r.cpus.push_back(static_cast<int>(integer(cpu, what + ".cpus item", 0, 1023)));
      }
    }
    if (n["mlockall"]) r.mlockall = boolean(n["mlockall"], what + ".mlockall");
    return r;
  }

  /// `restart: never | on-failure`, or the mapping {policy, max_tries, backoff_s, max_backoff_s}.
  RestartPolicy restart(const YAML::Node& n, const std::string& what) const {
    RestartPolicy r;
    auto mode = [&](const YAML::Node& m) {
      const std::string v = text(m, what);
      if (v == "never") return RestartPolicy::Mode::kNever;
      if (v == "on-failure") return RestartPolicy::Mode::kOnFailure;
      fail(m, what + " = '" + v + "': expected never or on-failure");
    };
    if (n.IsScalar()) {
      r.mode = mode(n);
      return r;
    }
    if (!n.IsMap()) {
      fail(n, what + " must be never, on-failure or {policy: on-failure, max_tries: N, ...}");
    }
    only_keys(n, {"policy", "max_tries", "backoff_s", "max_backoff_s"}, what);
    if (!n["policy"]) fail(n, what + ": 'policy' is required (never or on-failure)");
    r.mode = mode(n["policy"]);
    if (n["max_tries"]) {
      r.max_tries = static_cast<int>(integer(n["max_tries"], what + ".max_tries", 1, 1000));
    }
    auto seconds = [&](const char* key, double& out) {
      if (!n[key]) return;
      out = number(n[key], what + "." + key);
      if (!(out >= 0.0 && out <= 3600.0)) {
        fail(n[key], what + "." + key + " = " + shortest(out) + ": expected 0 to 3600 s");
      }
    };
    seconds("backoff_s", r.backoff_s);
    seconds("max_backoff_s", r.max_backoff_s);
    if (r.max_backoff_s < r.backoff_s) {
      fail(n, what + ": max_backoff_s " + shortest(r.max_backoff_s) + " < backoff_s " +
                  shortest(r.backoff_s) + ": expected max_backoff_s ≥ backoff_s");
    }
    return r;
  }

  Deployment deployment(const YAML::Node& root, const std::string& default_name) const {
    if (!root.IsDefined() || root.IsNull()) fail(root, "empty deployment file");
    only_keys(root,
              {"name", "description", "domain", "backend", "grace_s", "env", "hosts",
               "discovery_server", "components", "security"},
              "the deployment");
    Deployment d;
    d.name = root["name"] ? text(root["name"], "name") : default_name;
    if (root["domain"]) {
      d.domain = static_cast<unsigned>(integer(root["domain"], "domain (a DDS domain id)", 0, 232));
    }
    if (root["backend"]) d.backend = backend(root["backend"], "backend");
    if (root["security"]) {
      d.security = text(root["security"], "security (a folder of tools/wmr security init)");
      if (d.security.empty())
        fail(root["security"], "security: give the folder, or remove the key");
    }
    if (root["grace_s"]) {
      double g = 0.0;
      if (!YAML::convert<double>::decode(root["grace_s"], g) || !std::isfinite(g) || g < 0.0 ||
          g > 60.0) {
        fail(root["grace_s"], "grace_s must be a number of seconds in [0, 60]");
      }
      d.grace_s = g;
    }
    if (root["env"]) d.env = env(root["env"], "env");
    if (const YAML::Node hosts = root["hosts"]) {
      if (!hosts.IsSequence() || hosts.size() == 0) {
        fail(hosts, "hosts must be a non-empty list of {name, address}");
      }
      for (std::size_t i = 0; i < hosts.size(); ++i) {
        HostSpec h = host(hosts[i], i);
        for (const auto& other : d.hosts) {
          if (other.name == h.name)
            fail(hosts[i]["name"], "host name '" + h.name + "' is used twice");
          if (other.address == h.address) {
            fail(hosts[i]["address"],
                 "hosts " + other.name + " and " + h.name + " have the same address " + h.address);
          }
        }
        d.hosts.push_back(std::move(h));
      }
    }
    if (const YAML::Node ds = root["discovery_server"]) {
      if (d.hosts.empty()) fail(ds, "discovery_server needs hosts (a multi-host deployment)");
      if (!ds.IsMap()) fail(ds, "discovery_server must be a mapping {host: NAME, port: N}");
      only_keys(ds, {"host", "port"}, "discovery_server");
      if (!ds["host"]) fail(ds, "discovery_server: 'host' is required");
      DiscoveryServerSpec server;
      server.host = name(ds["host"], "discovery_server.host");
      if (!has_host(d, server.host)) {
        fail(ds["host"], "discovery_server.host '" + server.host + "' is not one of the hosts (" +
                             host_names(d) + ")");
      }
      if (ds["port"]) {
        long port = 0;
        if (!ds["port"].IsScalar() || !YAML::convert<long>::decode(ds["port"], port) ||
            port < 1024 || port > 65535) {
          fail(ds["port"], "discovery_server.port must be a UDP port 1024..65535");
        }
        server.port = static_cast<unsigned>(port);
      }
      d.discovery_server = server;
    }
    const YAML::Node list = root["components"];
    if (!list) fail(root, "'components' is required");
    if (!list.IsSequence() || list.size() == 0) {
      fail(list, "components must be a non-empty list");
    }
    std::set<std::string> names;
    int exit_with = 0;
    for (std::size_t i = 0; i < list.size(); ++i) {
      ComponentSpec c = component(list[i], i);
      if (!names.insert(c.name).second) {
        fail(list[i]["name"], "component name '" + c.name + "' is used twice");
      }
      if (c.exit_with) ++exit_with;
      if (d.hosts.empty() && !c.host.empty()) {
        fail(list[i]["host"],
             c.name + ".host '" + c.host + "': the deployment names no hosts (add a 'hosts' list)");
      }
      if (!d.hosts.empty() && c.host.empty()) {
        fail(list[i],
             c.name + ": 'host' is required in a deployment with hosts (" + host_names(d) + ")");
      }
      if (!c.host.empty() && !has_host(d, c.host)) {
        fail(list[i]["host"],
             c.name + ".host '" + c.host + "' is not one of the hosts (" + host_names(d) + ")");
      }
      if (d.discovery_server && c.backend == "cyclonedds") {
        fail(list[i]["backend"], c.name +
                                     ".backend cyclonedds: Cyclone DDS cannot be a client of the "
                                     "Fast DDS discovery server (use peers: remove "
                                     "discovery_server)");
      }
      d.components.push_back(std::move(c));
    }
    if (exit_with > 1) fail(list, "at most one component may have exit_with: true");
    try {
      group_processes(d);
    } catch (const DeploymentError& e) {
      fail(list, e.what());
    }
    return d;
  }
};

}  // namespace

const HostSpec& Deployment::host(const std::string& host_name) const {
  for (const auto& h : hosts) {
    if (h.name == host_name) return h;
  }
  throw DeploymentError("deployment " + name + ": no host '" + host_name + "'" +
                        (hosts.empty() ? std::string(" (it names no hosts)")
                                       : " (its hosts: " + host_names(*this) + ")"));
}

Deployment parse_deployment(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw DeploymentError(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const Reader reader(origin);
  reader.check_document(root);
  return reader.deployment(root, std::filesystem::path(origin).stem().string());
}

Deployment load_deployment(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw DeploymentError(path.string() + ":0: cannot read the file");
  std::ostringstream text;
  text << f.rdbuf();
  return parse_deployment(text.str(), path.string());
}

namespace {

std::vector<std::string> split_items(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = std::min(text.find(sep, start), text.size());
    if (end > start) out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::optional<int> parse_int(const std::string& s) {
  if (s.empty() || s.size() > 4 || s.find_first_not_of("0123456789") != std::string::npos) {
    return std::nullopt;
  }
  return std::stoi(s);
}

}  // namespace

std::string to_yaml(const Deployment& d) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << d.name;
  if (d.domain) out << YAML::Key << "domain" << YAML::Value << *d.domain;
  if (!d.backend.empty()) out << YAML::Key << "backend" << YAML::Value << d.backend;
  out << YAML::Key << "grace_s" << YAML::Value << d.grace_s;
  if (!d.env.empty()) {
    out << YAML::Key << "env" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : d.env) out << YAML::Key << k << YAML::Value << v;
    out << YAML::EndMap;
  }
  if (!d.hosts.empty()) {
    out << YAML::Key << "hosts" << YAML::Value << YAML::BeginSeq;
    for (const auto& h : d.hosts) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << h.name
          << YAML::Key << "address" << YAML::Value << h.address << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!d.security.empty()) out << YAML::Key << "security" << YAML::Value << d.security;
  if (d.discovery_server) {
    out << YAML::Key << "discovery_server" << YAML::Value << YAML::Flow << YAML::BeginMap
        << YAML::Key << "host" << YAML::Value << d.discovery_server->host << YAML::Key << "port"
        << YAML::Value << d.discovery_server->port << YAML::EndMap;
  }
  out << YAML::Key << "components" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : d.components) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << c.name;
    if (!c.host.empty()) out << YAML::Key << "host" << YAML::Value << c.host;
    out << YAML::Key << "executable" << YAML::Value << c.executable;
    out << YAML::Key << "args" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& a : c.args) out << YAML::DoubleQuoted << a;
    out << YAML::EndSeq;
    if (!c.env.empty()) {
      out << YAML::Key << "env" << YAML::Value << YAML::BeginMap;
      for (const auto& [k, v] : c.env) out << YAML::Key << k << YAML::Value << v;
      out << YAML::EndMap;
    }
    if (!c.backend.empty()) out << YAML::Key << "backend" << YAML::Value << c.backend;
    if (c.exit_with) out << YAML::Key << "exit_with" << YAML::Value << true;
    if (!c.participant) out << YAML::Key << "participant" << YAML::Value << false;
    if (c.ok_exit != std::vector<int>{0}) {
      out << YAML::Key << "ok_exit" << YAML::Value << YAML::Flow << c.ok_exit;
    }
    if (!c.realtime.empty()) {
      out << YAML::Key << "realtime" << YAML::Value << YAML::Flow << YAML::BeginMap;
      if (c.realtime.sched_fifo) {
        out << YAML::Key << "sched_fifo" << YAML::Value << *c.realtime.sched_fifo;
      }
      if (!c.realtime.cpus.empty()) {
        out << YAML::Key << "cpus" << YAML::Value << YAML::Flow << c.realtime.cpus;
      }
      if (c.realtime.mlockall) out << YAML::Key << "mlockall" << YAML::Value << true;
      out << YAML::EndMap;
    }
    if (c.restart.mode == RestartPolicy::Mode::kOnFailure) {
      out << YAML::Key << "restart" << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "policy" << YAML::Value << "on-failure";
      out << YAML::Key << "max_tries" << YAML::Value << c.restart.max_tries;
      out << YAML::Key << "backoff_s" << YAML::Value << shortest(c.restart.backoff_s);
      out << YAML::Key << "max_backoff_s" << YAML::Value << shortest(c.restart.max_backoff_s);
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void group_processes(Deployment& d) {
  std::vector<ComponentSpec> out;
  std::map<std::string, std::size_t> at;  ///< process name → its index in `out`
  std::set<std::string> names;
  for (const auto& c : d.components) names.insert(c.name);
  const auto bad = [&](const std::string& process, const std::string& why) {
    return DeploymentError("process '" + process + "': " + why);
  };
  for (auto& c : d.components) {
    if (c.process.empty()) {
      out.push_back(std::move(c));
      continue;
    }
    std::string kind = std::filesystem::path(c.executable).filename().string();
    if (kind.rfind("wmr-", 0) == 0) kind.erase(0, 4);
    if (std::find(kComposable.begin(), kComposable.end(), kind) == kComposable.end()) {
      std::string list;
      for (const auto k : kComposable) list += (list.empty() ? "" : ", ") + std::string(k);
      throw bad(c.process, c.name + " (" + c.executable +
                               ") cannot share a process: wmr-compose hosts " + list);
    }
    if (c.process != c.name && names.count(c.process) != 0) {
      throw bad(c.process, "is also the name of a component");
    }
    auto it = at.find(c.process);
    if (it == at.end()) {
      ComponentSpec p;
      p.name = c.process;
      p.host = c.host;
      p.executable = "wmr-compose";
      p.backend = c.backend;
      p.restart = c.restart;
      p.realtime = c.realtime;
      p.ok_exit = c.ok_exit;
      it = at.emplace(c.process, out.size()).first;
      out.push_back(std::move(p));
    }
    ComponentSpec& p = out[it->second];
    const auto agree = [&](bool same, const std::string& what) {
      if (!same) throw bad(p.name, c.name + "'s " + what + " differs from its other components'");
    };
    agree(p.host == c.host, "host");
    agree(p.backend == c.backend, "backend");
    agree(p.restart == c.restart, "restart policy (a process restarts as a whole)");
    agree(p.realtime == c.realtime, "realtime settings (they are the process's)");
    agree(c.participant, "participant: false (every composable component has one)");
    if (!p.args.empty()) p.args.emplace_back("--");
    p.args.push_back(kind);
    p.args.insert(p.args.end(), c.args.begin(), c.args.end());
    for (const auto& [k, v] : c.env) {
      auto [e, inserted] = p.env.emplace(k, v);
      agree(inserted || e->second == v, "env " + k);
    }
    if (c.exit_with) p.args.insert(p.args.begin(), {"--exit-with", kind});
    p.exit_with = p.exit_with || c.exit_with;
    for (const int code : c.ok_exit) {
      if (std::find(p.ok_exit.begin(), p.ok_exit.end(), code) == p.ok_exit.end()) {
        p.ok_exit.push_back(code);
      }
    }
  }
  d.components = std::move(out);
}

void compose(Deployment& d, const std::vector<std::string>& specs) {
  for (const auto& s : specs) {
    const auto eq = s.find('=');
    const std::string group = eq == std::string::npos ? "" : s.substr(0, eq);
    if (group.empty() || eq + 1 >= s.size()) {
      throw std::invalid_argument("--compose '" + s + "': expected GROUP=COMPONENT,COMPONENT,...");
    }
    for (const auto& member : split_items(s.substr(eq + 1), ',')) {
      auto it = std::find_if(d.components.begin(), d.components.end(),
                             [&](const ComponentSpec& c) { return c.name == member; });
      if (it == d.components.end()) {
        std::string names;
        for (const auto& c : d.components) names += (names.empty() ? "" : ", ") + c.name;
        throw std::invalid_argument("--compose '" + s + "': no component '" + member +
                                    "'; expected some of: " + names);
      }
      it->process = group;
    }
  }
  try {
    group_processes(d);
  } catch (const DeploymentError& e) {
    throw std::invalid_argument(std::string("--compose: ") + e.what());
  }
}

void set_realtime(Deployment& d, const std::vector<std::string>& specs) {
  for (const auto& s : specs) {
    const auto colon = s.find(':');
    const std::string who = colon == std::string::npos ? "" : s.substr(0, colon);
    auto it = std::find_if(d.components.begin(), d.components.end(),
                           [&](const ComponentSpec& c) { return c.name == who; });
    const auto bad = [&](const std::string& why) {
      return std::invalid_argument("--realtime '" + s + "': " + why);
    };
    if (it == d.components.end()) {
      throw bad("expected NAME:sched_fifo=P,cpus=A+B,mlockall with NAME a component or process");
    }
    RealtimeSpec r;
    for (const auto& item : split_items(s.substr(colon + 1), ',')) {
      const auto eq = item.find('=');
      const std::string key = item.substr(0, eq);
      const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
      if (key == "mlockall" && eq == std::string::npos) {
        r.mlockall = true;
      } else if (key == "sched_fifo") {
        const auto p = parse_int(value);
        if (!p || *p < 1 || *p > 99) throw bad("sched_fifo '" + value + "': expected 1..99");
        r.sched_fifo = *p;
      } else if (key == "cpus") {
        for (const auto& cpu : split_items(value, '+')) {
          const auto n = parse_int(cpu);
          if (!n || *n < 0 || *n > 1023) throw bad("cpus '" + value + "': expected N or N+M");
          r.cpus.push_back(*n);
        }
      } else {
        throw bad("'" + item + "': expected sched_fifo=P, cpus=A+B or mlockall");
      }
    }
    it->realtime = r;
  }
}

double RestartPolicy::backoff_before(int n) const {
  double wait = backoff_s;
  for (int i = 1; i < n && wait < max_backoff_s; ++i) wait *= 2.0;
  return std::min(wait, max_backoff_s);
}

}  // namespace wmr::launch
