// wmr-sim: the in-process simulator of the paper's experiments (run through `tools/wmr sim`).
//
//   wmr-sim <scenario|all> [--law L]... [--profile ideal|supermario] [--seed N] [--json]
//           [--out DIR] [--param name=value]... [--set key=value]... [--config FILE]
//   wmr-sim --task deploy/tasks/FILE.yaml [--profile ...] [--json] [--out DIR]
//   wmr-sim laws | scenarios
//
// Exit code: 0 when every run succeeded, 1 when a run failed, 2 for bad input.

#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <functional>
#include <iostream>
#include <map>

#include "sim/report.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/config/run_settings.hpp"
#include "wmr/config/task_file.hpp"
#include "wmr/config/yaml_reader.hpp"
#include "wmr/control/registry.hpp"
#include "wmr/sim/runner.hpp"

namespace {

struct Options {
  std::string scenario;
  std::vector<std::string> laws;
  std::string profile = "ideal";
  std::uint64_t seed = 1;
  bool json = false;
  bool wheel_peaks = false;  ///< --wheel-peaks
  std::string out_dir;
  std::vector<std::string> params;
  std::vector<std::string> sets;
  std::string config_file;
  std::string task_file;
};

/// A YAML file with any of: profile, seed, laws: [..], params: {name: value}, set: {key: value}.
void load_config_file(Options& o, wmr::control::ParamMap& params,
                      std::vector<std::pair<std::string, double>>& sets) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(o.config_file);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(o.config_file + ": " + e.what());
  }
  // A key given twice (a gain in params, a setting in set) is refused with both lines.
  wmr::config::YamlReader<std::invalid_argument>(o.config_file).check_document(root);
  auto number = [&](const YAML::Node& n, const std::string& what) {
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(o.config_file + ":" + std::to_string(n.Mark().line + 1) + ": " +
                                  what + " must be a number");
    }
  };
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (key == "profile")
      o.profile = kv.second.as<std::string>();
    else if (key == "seed")
      o.seed = kv.second.as<std::uint64_t>();
    else if (key == "laws")
      o.laws = kv.second.as<std::vector<std::string>>();
    else if (key == "params")
      for (const auto& p : kv.second)
        params[p.first.as<std::string>()] = number(p.second, p.first.as<std::string>());
    else if (key == "set")
      for (const auto& p : kv.second)
        sets.emplace_back(p.first.as<std::string>(), number(p.second, p.first.as<std::string>()));
    else {
      throw std::invalid_argument(o.config_file + ":" + std::to_string(kv.first.Mark().line + 1) +
                                  ": unknown key '" + key +
                                  "'; expected profile, seed, laws, params or set");
    }
  }
}

int list_laws() {
  for (const auto& d : wmr::control::registered_laws()) {
    std::cout << d.name << "  (" << wmr::control::to_string(d.kind) << ")  " << d.title << "\n";
    for (const auto& p : d.params()) {
      std::cout << "    " << p.name << " = " << wmr::control::format_number(p.default_value) << " ["
                << p.unit << "]  " << p.doc << "\n";
    }
  }
  return 0;
}

int list_scenarios() {
  for (const auto& s : wmr::sim::scenarios()) {
    std::cout << s.name << "  " << s.description << "\n    laws:";
    for (const auto& l : s.laws) std::cout << " " << l;
    std::cout << "\n";
  }
  return 0;
}

/// The run's JSON; with --wheel-peaks also what the robot was commanded at most (the limiter's
/// view: its defaults must not act on the paper's experiments). Not in the shared report: a
/// distributed run does not have it, and run_equals_sim compares the two.
nlohmann::json json_of(const wmr::sim::RunResult& r, const Options& o) {
  nlohmann::json j = wmr::report::to_json(r);
  if (o.wheel_peaks) {
    j["wheel_peaks"] = {{"accel_radps2", r.wheel_peaks.accel_radps2},
                        {"jerk_radps3", r.wheel_peaks.jerk_radps3}};
  }
  return j;
}

int run(Options& o) {
  wmr::control::ParamMap params;
  std::vector<std::pair<std::string, double>> sets;
  if (!o.config_file.empty()) load_config_file(o, params, sets);
  for (const auto& p : o.params)
    params.insert_or_assign(wmr::config::parse_assignment(p, "--param").first,
                            wmr::config::parse_assignment(p, "--param").second);
  for (const auto& s : o.sets) sets.push_back(wmr::config::parse_assignment(s, "--set"));

  wmr::sim::RunConfig config = wmr::sim::make_run_config(o.profile, o.seed);
  for (const auto& [k, v] : sets) wmr::config::apply_run_setting(config, k, v);
  config.validate();

  std::vector<std::pair<std::string, std::string>> jobs;  // (scenario, law)
  if (!o.task_file.empty()) {
    if (!o.scenario.empty()) throw std::invalid_argument("give a scenario or --task, not both");
    const auto plan = wmr::config::load_task_file(o.task_file);
    const auto r = wmr::sim::run(plan, config);
    if (!o.out_dir.empty()) {
      std::filesystem::create_directories(o.out_dir);
      wmr::report::write_csv(r, std::filesystem::path(o.out_dir) / (plan.name + ".csv"));
    }
    std::cout << (o.json ? json_of(r, o).dump(2) + "\n" : wmr::report::table({r}));
    return r.ok ? 0 : 1;
  }
  if (o.scenario.empty())
    throw std::invalid_argument("expected a scenario (or 'all') or --task FILE");
  if (o.scenario == "all") {
    for (const auto& s : wmr::sim::scenarios()) {
      for (const auto& l : s.laws) jobs.emplace_back(s.name, l);
    }
  } else {
    const auto& s = wmr::sim::find_scenario(o.scenario);
    if (o.laws.empty()) {
      for (const auto& l : s.laws) jobs.emplace_back(s.name, l);
    } else {
      for (const auto& l : o.laws) jobs.emplace_back(s.name, l);
    }
  }

  std::vector<wmr::sim::RunResult> results;
  for (const auto& [scenario, law] : jobs) {
    // Parameter overrides apply to the laws that have them (a table over several laws).
    wmr::control::ParamMap own;
    const auto specs = wmr::control::find_law(law).params();
    for (const auto& [k, v] : params) {
      const bool known =
          std::any_of(specs.begin(), specs.end(), [&](const auto& sp) { return sp.name == k; });
      if (known || jobs.size() == 1) own[k] = v;
    }
    results.push_back(wmr::sim::run(wmr::sim::make_plan(scenario, law, own), config));
  }
  if (!o.out_dir.empty()) {
    std::filesystem::create_directories(o.out_dir);
    for (const auto& r : results) {
      wmr::report::write_csv(
          r, std::filesystem::path(o.out_dir) / (r.plan.name + "_" + r.plan.law + ".csv"));
    }
  }
  if (o.json) {
    if (results.size() == 1) {
      std::cout << json_of(results.front(), o).dump(2) << "\n";
    } else {
      nlohmann::json all = nlohmann::json::array();
      for (const auto& r : results) all.push_back(json_of(r, o));
      std::cout << all.dump(2) << "\n";
    }
  } else {
    std::cout << wmr::report::table(results);
  }
  const bool ok = std::all_of(results.begin(), results.end(), [](const auto& r) { return r.ok; });
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmr-sim: the paper's experiments in the in-process simulator"};
  Options o;
  app.add_option("scenario", o.scenario,
                 "scenario name, 'all' (every scenario x its paper laws), 'laws' or 'scenarios'");
  app.add_option("--task", o.task_file, "run a task file (deploy/tasks/*.yaml) instead");
  app.add_option("--law", o.laws, "law(s) to run (default: the paper's laws for the scenario)");
  app.add_option("--profile", o.profile, "robot profile: ideal | supermario");
  app.add_option("--seed", o.seed, "seed of the emulator and the radio")
      ->transform(wmr::config::cli::integer(0, UINT64_MAX));
  app.add_flag("--json", o.json, "print JSON (one object per run)");
  app.add_flag("--wheel-peaks", o.wheel_peaks,
               "with --json: also the largest wheel acceleration and jerk commanded "
               "(wheel_peaks; docs/SECURITY.md)");
  app.add_option("--out", o.out_dir, "write each run's time series to DIR/<scenario>_<law>.csv");
  app.add_option("--param", o.params, "law parameter override name=value (repeatable)");
  app.add_option("--set", o.sets, "run configuration override key=value (repeatable)");
  app.add_option("--config", o.config_file, "YAML file: profile, seed, laws, params, set");
  CLI11_PARSE(app, argc, argv);
  try {
    if (o.scenario == "laws") return list_laws();
    if (o.scenario == "scenarios") return list_scenarios();
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "wmr sim: " << e.what() << "\n";
    return 2;
  }
}
