// The Cyclone QoS profiles file (deploy/qos/cyclonedds_qos.yaml) and the vendor-neutral profile.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "internal.hpp"
#include "wmr/config/yaml_reader.hpp"

namespace wmr::bus::internal {

namespace {

[[noreturn]] void fail(const std::string& path, const YAML::Node& node, const std::string& what) {
  const YAML::Mark m = node.Mark();
  throw std::invalid_argument("QoS profile file '" + path + "':" + std::to_string(m.line + 1) +
                              ":" + std::to_string(m.column + 1) + ": " + what);
}

std::string scalar(const std::string& path, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(path, n, "'" + key + "': expected a value");
  return n.Scalar();
}

std::optional<std::chrono::nanoseconds> duration_ms(const std::string& path, const YAML::Node& n,
                                                    const std::string& key) {
  const std::string s = scalar(path, n, key);
  if (s == "infinite") return std::nullopt;
  double ms = 0.0;
  try {
    std::size_t used = 0;
    ms = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    fail(path, n, "'" + key + "' = '" + s + "': expected milliseconds > 0 or 'infinite'");
  }
  if (!std::isfinite(ms) || ms <= 0.0) {
    fail(path, n, "'" + key + "' = '" + s + "': expected milliseconds > 0 or 'infinite'");
  }
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(ms * 1e6)));
}

std::uint32_t positive_int(const std::string& path, const YAML::Node& n, const std::string& key) {
  const std::string s = scalar(path, n, key);
  try {
    std::size_t used = 0;
    const long v = std::stol(s, &used);
    if (used == s.size() && v > 0 && v <= 1'000'000'000) return static_cast<std::uint32_t>(v);
  } catch (const std::exception&) {
  }
  fail(path, n, "'" + key + "' = '" + s + "': expected an integer > 0");
}

template <class E>
E choice(const std::string& path, const YAML::Node& n, const std::string& key,
         std::initializer_list<std::pair<const char*, E>> options) {
  const std::string s = scalar(path, n, key);
  std::string names;
  for (const auto& [name, value] : options) {
    if (s == name) return value;
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  fail(path, n, "'" + key + "' = '" + s + "': expected one of " + names);
}

QosProfile parse_profile(const std::string& path, const std::string& name, const YAML::Node& n) {
  using P = QosProfile;
  if (!n.IsMap()) fail(path, n, "profile '" + name + "': expected a map of policies");
  P p;
  p.name = name;
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    if (key == "reliability") {
      p.reliability = choice<P::Reliability>(
          path, v, key,
          {{"best_effort", P::Reliability::kBestEffort}, {"reliable", P::Reliability::kReliable}});
    } else if (key == "history") {
      p.history = choice<P::History>(
          path, v, key, {{"keep_last", P::History::kKeepLast}, {"keep_all", P::History::kKeepAll}});
    } else if (key == "depth") {
      p.depth = static_cast<std::int32_t>(positive_int(path, v, key));
    } else if (key == "durability") {
      p.durability = choice<P::Durability>(path, v, key,
                                           {{"volatile", P::Durability::kVolatile},
                                            {"transient_local", P::Durability::kTransientLocal}});
    } else if (key == "deadline_ms") {
      p.deadline = duration_ms(path, v, key);
    } else if (key == "lifespan_ms") {
      p.lifespan = duration_ms(path, v, key);
    } else if (key == "liveliness") {
      p.liveliness =
          choice<P::Liveliness>(path, v, key,
                                {{"automatic", P::Liveliness::kAutomatic},
                                 {"manual_by_participant", P::Liveliness::kManualByParticipant},
                                 {"manual_by_topic", P::Liveliness::kManualByTopic}});
    } else if (key == "lease_ms") {
      p.lease = duration_ms(path, v, key);
    } else if (key == "flow_controller") {
      if (!v.IsMap()) fail(path, v, "'flow_controller': expected bytes_per_period and period_ms");
      P::Flow f;
      std::set<std::string> seen;
      for (const auto& fkv : v) {
        const std::string fk = fkv.first.as<std::string>();
        if (fk == "bytes_per_period") {
          f.bytes_per_period = positive_int(path, fkv.second, fk);
        } else if (fk == "period_ms") {
          f.period_ms = positive_int(path, fkv.second, fk);
        } else {
          fail(path, fkv.first,
               "unknown key 'flow_controller." + fk + "' (known: bytes_per_period, period_ms)");
        }
        seen.insert(fk);
      }
      if (seen.size() != 2) fail(path, v, "'flow_controller' needs bytes_per_period and period_ms");
      p.flow = f;
    } else {
      fail(path, kv.first,
           "profile '" + name + "': unknown key '" + key +
               "' (known: reliability, history, depth, durability, deadline_ms, lifespan_ms, "
               "liveliness, lease_ms, flow_controller)");
    }
  }
  return p;
}

std::string ms(const std::optional<std::chrono::nanoseconds>& d) {
  if (!d) return "infinite";
  std::ostringstream os;
  os << static_cast<double>(d->count()) / 1e6 << " ms";
  return os.str();
}

}  // namespace

std::vector<QosProfile> load_qos_yaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::invalid_argument("QoS profile file '" + path + "': cannot read");
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("QoS profile file '" + path + "': malformed YAML: " + e.what());
  }
  // Duplicate keys (a profile or a policy given twice) refused with both lines.
  config::YamlReader<std::invalid_argument>("QoS profile file '" + path + "'").check_document(root);
  if (!root.IsMap()) fail(path, root, "expected a map with 'version' and 'profiles'");
  std::vector<QosProfile> out;
  bool have_version = false;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "version") {
      if (scalar(path, kv.second, key) != "1") fail(path, kv.second, "'version': expected 1");
      have_version = true;
    } else if (key == "profiles") {
      if (!kv.second.IsMap()) fail(path, kv.second, "'profiles': expected a map name -> policies");
      for (const auto& pkv : kv.second) {
        out.push_back(parse_profile(path, pkv.first.as<std::string>(), pkv.second));
      }
    } else {
      fail(path, kv.first, "unknown key '" + key + "' (known: version, profiles)");
    }
  }
  if (!have_version) fail(path, root, "missing 'version: 1'");
  if (out.empty()) fail(path, root, "no profiles");
  return out;
}

std::string describe(const QosProfile& p) {
  using P = QosProfile;
  std::ostringstream os;
  os << p.name << ": reliability "
     << (p.reliability == P::Reliability::kReliable ? "reliable" : "best_effort") << ", history "
     << (p.history == P::History::kKeepAll ? "keep_all" : "keep_last " + std::to_string(p.depth))
     << ", durability "
     << (p.durability == P::Durability::kTransientLocal ? "transient_local" : "volatile")
     << ", deadline " << ms(p.deadline) << ", lifespan " << ms(p.lifespan) << ", liveliness "
     << (p.liveliness == P::Liveliness::kAutomatic
             ? "automatic"
             : (p.liveliness == P::Liveliness::kManualByTopic ? "manual_by_topic"
                                                              : "manual_by_participant"))
     << " lease " << ms(p.lease);
  if (p.flow) os << ", flow " << p.flow->bytes_per_period << " B / " << p.flow->period_ms << " ms";
  return os.str();
}

}  // namespace wmr::bus::internal
