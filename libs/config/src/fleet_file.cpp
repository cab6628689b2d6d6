#include "wmr/config/fleet_file.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <sstream>

#include "wmr/config/task_file.hpp"
#include "wmr/config/yaml_reader.hpp"
#include "wmr/util/names.hpp"

namespace wmr::config {

std::vector<std::string> Fleet::names() const {
  std::vector<std::string> out;
  out.reserve(robots.size());
  for (const auto& r : robots) out.push_back(r.name);
  return out;
}

std::string check_robot_name(const std::string& name) {
  if (util::is_valid_robot_name(name)) return {};
  return "'" + name + "': expected " + std::string(util::kRobotNameRule);
}

Fleet parse_fleet(const std::string& yaml_text, const std::string& origin,
                  const std::filesystem::path& base_dir) {
  YamlReader<FleetFileError> r(origin);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw FleetFileError(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) {
    throw FleetFileError(origin + ":1: a fleet file is a mapping with 'fleet' and 'robots'");
  }
  r.check_document(root);
  r.only_keys(root, {"fleet", "description", "robots"}, "the fleet file");
  if (!root["fleet"]) r.fail(root, "'fleet' (the fleet's name, its topic prefix) is missing");
  Fleet fleet;
  fleet.name = r.text(root["fleet"], "fleet");
  if (const std::string why = check_robot_name(fleet.name); !why.empty()) {
    r.fail(root["fleet"], "fleet " + why);
  }
  const YAML::Node robots = root["robots"];
  if (!robots || !robots.IsSequence() || robots.size() == 0) {
    r.fail(robots ? robots : root, "'robots' must be a non-empty list");
  }
  if (robots.size() > kMaxFleetRobots) {
    r.fail(robots, std::to_string(robots.size()) + " robots: expected at most " +
                       std::to_string(kMaxFleetRobots));
  }
  std::map<std::string, int> lines;  // name -> line
  // One task file is often shared by many robots: load each once.
  std::map<std::filesystem::path, task::Plan> plans;
  for (const auto& item : robots) {
    r.only_keys(item, {"name", "task", "initial_pose"}, "a robot of the fleet");
    if (!item["name"]) r.fail(item, "a robot needs a 'name'");
    if (!item["task"]) r.fail(item, "a robot needs a 'task' (a task file)");
    FleetRobot robot;
    robot.name = r.text(item["name"], "name");
    if (const std::string why = check_robot_name(robot.name); !why.empty()) {
      r.fail(item["name"], "robot name " + why);
    }
    const int line = item["name"].Mark().line + 1;
    if (const auto [it, fresh] = lines.emplace(robot.name, line); !fresh) {
      r.fail(item["name"],
             "robot '" + robot.name + "' twice (first at line " + std::to_string(it->second) + ")");
    }
    std::filesystem::path task = r.text(item["task"], "task");
    if (task.is_relative()) task = base_dir / task;
    robot.task_file = task.lexically_normal();
    auto found = plans.find(robot.task_file);
    if (found == plans.end()) {
      try {
        found = plans.emplace(robot.task_file, load_task_file(robot.task_file)).first;
      } catch (const TaskFileError& e) {
        r.fail(item["task"], "robot '" + robot.name + "': " + e.what());
      }
    }
    robot.plan = found->second;
    if (const YAML::Node p = item["initial_pose"]) {
      if (!p.IsSequence() || p.size() != 3) r.fail(p, "initial_pose must be [x_m, y_m, theta_rad]");
      robot.plan.initial_pose = {r.number(p[0], "initial_pose x"), r.number(p[1], "initial_pose y"),
                                 r.number(p[2], "initial_pose theta")};
    }
    robot.seed_offset = fleet.robots.size();
    fleet.robots.push_back(std::move(robot));
  }
  return fleet;
}

Fleet load_fleet_file(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw FleetFileError(path.string() + ":0: cannot open the fleet file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_fleet(ss.str(), path.string(), path.parent_path());
}

}  // namespace wmr::config
