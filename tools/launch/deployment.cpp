#include "launch/deployment.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "wmr/config/yaml_reader.hpp"

namespace wmr::launch {

namespace {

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

  ComponentSpec component(const YAML::Node& n, std::size_t index) const {
    const std::string what = "component " + std::to_string(index + 1);
    only_keys(n, {"name", "executable", "args", "env", "backend", "exit_with", "ok_exit"}, what);
    ComponentSpec c;
    if (!n["name"]) fail(n, what + ": 'name' is required");
    c.name = text(n["name"], what + ".name");
    if (c.name.empty() ||
        c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                 "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos) {
      fail(n["name"], what + ": name '" + c.name + "' must be letters, digits, '_' or '-'");
    }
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
    return c;
  }

  Deployment deployment(const YAML::Node& root, const std::string& default_name) const {
    if (!root.IsDefined() || root.IsNull()) fail(root, "empty deployment file");
    only_keys(root, {"name", "description", "domain", "backend", "grace_s", "env", "components"},
              "the deployment");
    Deployment d;
    d.name = root["name"] ? text(root["name"], "name") : default_name;
    if (root["domain"]) {
      d.domain = static_cast<unsigned>(integer(root["domain"], "domain (a DDS domain id)", 0, 232));
    }
    if (root["backend"]) d.backend = backend(root["backend"], "backend");
    if (root["grace_s"]) {
      double g = 0.0;
      if (!YAML::convert<double>::decode(root["grace_s"], g) || !std::isfinite(g) || g < 0.0 ||
          g > 60.0) {
        fail(root["grace_s"], "grace_s must be a number of seconds in [0, 60]");
      }
      d.grace_s = g;
    }
    if (root["env"]) d.env = env(root["env"], "env");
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
      d.components.push_back(std::move(c));
    }
    if (exit_with > 1) fail(list, "at most one component may have exit_with: true");
    return d;
  }
};

}  // namespace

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
  out << YAML::Key << "components" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : d.components) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << c.name;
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
    if (c.ok_exit != std::vector<int>{0}) {
      out << YAML::Key << "ok_exit" << YAML::Value << YAML::Flow << c.ok_exit;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace wmr::launch
