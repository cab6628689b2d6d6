#pragma once
/// @file Fleet files (deploy/fleets/*.yaml): the robots one set of processes serves, each with its
/// own task file (docs/FLEET.md). Every component of a fleet deployment is given the same file
/// (`--fleet FILE`): the robot process emulates its robots, the odometry, planner and controller
/// serve them, the supervisor runs their tasks and the recorder records them, all on the fleet's
/// topics `<fleet>/<suffix>`, one keyed instance per robot.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "wmr/task/plan.hpp"

namespace wmr::config {

/// A fleet file that cannot be used: the message starts with "file:line: ".
class FleetFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The most robots a fleet may have (the Fast DDS profiles' max_instances allow 1024).
inline constexpr std::size_t kMaxFleetRobots = 1000;

struct FleetRobot {
  std::string name;                 ///< the instance key (util::is_valid_robot_name)
  std::filesystem::path task_file;  ///< as resolved (relative paths: from the fleet file's folder)
  task::Plan plan;                  ///< its task; plan.initial_pose is the robot's start
  std::uint64_t seed_offset = 0;    ///< its index: the emulator's seed is the run's seed + this
};

struct Fleet {
  std::string name;  ///< the topic prefix: `<name>/<suffix>`
  std::vector<FleetRobot> robots;
  [[nodiscard]] std::vector<std::string> names() const;
};

/// Reads and validates a fleet file: a known key each, a valid and unique name per robot, a task
/// file each that loads (load_task_file), 1..kMaxFleetRobots robots.
/// @throws FleetFileError naming the file, the line and the reason (a task file's own error
///         follows it).
Fleet load_fleet_file(const std::filesystem::path& path);

/// The same from text; relative task paths are resolved from `base_dir`.
Fleet parse_fleet(const std::string& yaml_text, const std::string& origin,
                  const std::filesystem::path& base_dir);

/// Empty when `name` can be a robot or fleet name (util::is_valid_robot_name), else why not.
std::string check_robot_name(const std::string& name);

}  // namespace wmr::config
