#include "wmr/config/task_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "wmr/config/yaml_reader.hpp"
#include "wmr/util/format.hpp"

namespace wmr::config {

namespace {

class Reader : public YamlReader<TaskFileError> {
 public:
  using YamlReader::YamlReader;

  Pose2 pose(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, what + " must be [x_m, y_m, theta_rad]");
    return {number(n[0], what + " x"), number(n[1], what + " y"), number(n[2], what + " theta")};
  }

  std::map<std::string, double, std::less<>> numbers(const YAML::Node& n,
                                                     const std::string& what) const {
    if (!n.IsMap()) fail(n, what + " must be a mapping of name: number");
    std::map<std::string, double, std::less<>> out;
    for (const auto& kv : n) {
      const auto key = kv.first.as<std::string>();
      out[key] = number(kv.second, what + "." + key);
    }
    return out;
  }

  /// A step duration in seconds: > 0 and at most task::kMaxStepDurationS (with this line).
  double duration(const YAML::Node& n, const std::string& what) const {
    const double v = number(n, what);
    if (!(v > 0.0)) fail(n, what + " = " + n.Scalar() + ": expected > 0 s");
    if (v > task::kMaxStepDurationS) {
      fail(n, what + " = " + n.Scalar() + ": expected at most " +
                  format_number(task::kMaxStepDurationS) + " s (one day)");
    }
    return v;
  }

  trajectory::TrajectorySpec trajectory(const YAML::Node& n) const {
    only_keys(n, {"path", "timing", "params", "waypoints", "backward"}, "track");
    trajectory::TrajectorySpec spec;
    if (n["path"]) spec.path = text(n["path"], "track.path");
    if (n["timing"]) spec.timing = text(n["timing"], "track.timing");
    if (n["params"]) spec.params = numbers(n["params"], "track.params");
    if (n["backward"]) spec.backward = n["backward"].as<bool>();
    if (n["waypoints"]) {
      if (!n["waypoints"].IsSequence()) fail(n["waypoints"], "track.waypoints must be a list");
      for (const auto& p : n["waypoints"]) {
        if (!p.IsSequence() || p.size() != 2) fail(p, "a waypoint must be [x_m, y_m]");
        spec.waypoints.emplace_back(number(p[0], "waypoint x"), number(p[1], "waypoint y"));
      }
    }
    return spec;
  }

  task::PlanStep step(const YAML::Node& n, std::size_t index) const {
    only_keys(n,
              {"label", "track", "posture", "wait", "law", "params", "xi0", "until", "timeout_s",
               "duration_s", "on_failure"},
              "step " + std::to_string(index));
    task::PlanStep s;
    const int kinds = (n["track"] ? 1 : 0) + (n["posture"] ? 1 : 0) + (n["wait"] ? 1 : 0);
    if (kinds != 1)
      fail(n, "step " + std::to_string(index) + " needs exactly one of track, posture, wait");
    if (n["label"]) s.label = text(n["label"], "label");
    if (n["on_failure"]) {
      const auto a = text(n["on_failure"], "on_failure");
      if (a == "abort")
        s.on_failure = task::OnFailure::kAbort;
      else if (a == "continue")
        s.on_failure = task::OnFailure::kContinue;
      else
        fail(n["on_failure"], "on_failure '" + a + "': expected abort or continue");
    }
    if (n["wait"]) {
      s.kind = task::StepKind::kWait;
      s.end.max_duration_s = duration(n["wait"], "wait (s)");
      if (s.label.empty()) s.label = "wait";
      for (const char* k : {"law", "params", "xi0", "until", "timeout_s", "duration_s"}) {
        if (n[k]) fail(n[k], std::string("'") + k + "' does not apply to a wait step");
      }
      return s;
    }
    if (!n["law"]) fail(n, "step " + std::to_string(index) + " needs a law");
    s.task.law = text(n["law"], "law");
    if (n["params"]) s.task.params = numbers(n["params"], "params");
    if (n["xi0"]) s.task.xi0 = number(n["xi0"], "xi0");
    if (n["timeout_s"] && n["duration_s"]) fail(n, "give timeout_s or duration_s, not both");
    if (n["track"]) {
      s.kind = task::StepKind::kTrack;
      s.trajectory = trajectory(n["track"]);
      if (n["until"])
        fail(n["until"], "a track step ends with its trajectory; 'until' is for posture steps");
      try {
        s.end.max_duration_s = trajectory::make_trajectory(s.trajectory)->duration();
      } catch (const std::invalid_argument& e) {
        fail(n["track"], e.what());
      }
      if (n["duration_s"]) s.end.max_duration_s = duration(n["duration_s"], "duration_s");
      if (n["timeout_s"]) fail(n["timeout_s"], "a track step takes duration_s, not timeout_s");
      if (s.label.empty()) s.label = "track " + s.trajectory.path;
    } else {
      s.kind = task::StepKind::kPosture;
      s.goal = pose(n["posture"], "posture");
      if (n["until"]) {
        const auto& u = n["until"];
        only_keys(u, {"terminal_bounds", "distance_m"}, "until");
        if (u["terminal_bounds"]) s.end.terminal_bounds = u["terminal_bounds"].as<bool>();
        if (u["distance_m"]) {
          const double d = number(u["distance_m"], "until.distance_m");
          if (!(d > 0.0))
            fail(u["distance_m"], "until.distance_m = " + format_number(d) + ": expected > 0 m");
          s.end.within_distance_m = d;
        }
        if (!n["timeout_s"])
          fail(n, "a step with 'until' needs timeout_s (what if it never holds?)");
        s.end.max_duration_s = duration(n["timeout_s"], "timeout_s");
        s.end.timeout_fails = true;
      } else {
        if (!n["duration_s"])
          fail(n, "a posture step needs 'until' (with timeout_s) or duration_s");
        s.end.max_duration_s = duration(n["duration_s"], "duration_s");
      }
      if (s.label.empty()) s.label = "posture";
    }
    return s;
  }
};

}  // namespace

task::Plan parse_task(const std::string& yaml_text, const std::string& origin) {
  Reader r(origin);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw TaskFileError(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw TaskFileError(origin + ":1: a task file is a mapping with 'steps'");
  try {
    r.check_document(root);
    r.only_keys(root, {"name", "description", "initial_pose", "steps"}, "the task file");
    task::Plan plan;
    plan.name =
        root["name"] ? r.text(root["name"], "name") : std::filesystem::path(origin).stem().string();
    if (root["initial_pose"]) plan.initial_pose = r.pose(root["initial_pose"], "initial_pose");
    const auto& steps = root["steps"];
    if (!steps || !steps.IsSequence() || steps.size() == 0) {
      r.fail(steps ? steps : root, "'steps' must be a non-empty list");
    }
    std::size_t i = 0;
    for (const auto& s : steps) {
      plan.steps.push_back(r.step(s, ++i));
      try {
        task::Plan one{plan.name, "", plan.initial_pose, {plan.steps.back()}};
        task::validate(one);
      } catch (const std::invalid_argument& e) {
        std::string why = e.what();
        const auto pos = why.find("): ");  // drop the "plan 'x', step 1 ('label'): " prefix
        r.fail(s, "step " + std::to_string(i) + ": " +
                      (pos == std::string::npos ? why : why.substr(pos + 3)));
      }
    }
    for (const auto& s : plan.steps) {
      if (s.kind != task::StepKind::kWait) {
        plan.law = s.task.law;
        break;
      }
    }
    return plan;
  } catch (const YAML::Exception& e) {
    throw TaskFileError(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

task::Plan load_task_file(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw TaskFileError(path.string() + ":0: cannot open the task file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_task(ss.str(), path.string());
}

}  // namespace wmr::config
