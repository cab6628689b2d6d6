// wmr-launch: runs a deployment file (deploy/deployments/*.yaml) on the local host.
//
//   wmr-launch DEPLOYMENT.yaml [--domain N] [--backend fastdds|cyclonedds]
//              [--backend-of NAME=BACKEND]... [--check]
//
// Exit code: that of the component marked exit_with (the supervisor: 0 task succeeded, 1 failed),
// 2 for a bad deployment file, 3 when a component died, 130 when interrupted.

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "launch/deployment.hpp"
#include "launch/launcher.hpp"
#include "wmr/config/cli_checks.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wmr-launch: start, watch and stop the components of a deployment"};
  std::string file;
  std::optional<unsigned> domain;
  std::string backend;
  std::vector<std::string> backend_of;
  bool check = false;
  app.add_option("deployment", file, "deployment file (deploy/deployments/*.yaml)")->required();
  app.add_option("--domain", domain, "DDS domain id of every component (WMR_DOMAIN)")
      ->transform(wmr::config::cli::integer(0, 232));
  app.add_option("--backend", backend, "backend of every component (WMR_BACKEND)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--backend-of", backend_of, "NAME=BACKEND: one component's backend (repeatable)");
  app.add_flag("--check", check, "validate the file and the executables, print it, start nothing");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto d = wmr::launch::load_deployment(file);
    // ${WMR_DEPLOYMENT_DIR} in the file: its own folder, so that it can name task files beside it.
    const auto dir = std::filesystem::absolute(file).parent_path();
    ::setenv("WMR_DEPLOYMENT_DIR", dir.c_str(), 1);
    wmr::launch::LaunchOptions o;
    o.exe_dir = wmr::launch::self_dir();
    o.domain = domain;
    o.backend = backend;
    for (const auto& b : backend_of) {
      const auto eq = b.find('=');
      const std::string value = eq == std::string::npos ? "" : b.substr(eq + 1);
      if (eq == std::string::npos || (value != "fastdds" && value != "cyclonedds")) {
        throw wmr::launch::DeploymentError("--backend-of '" + b +
                                           "': expected NAME=fastdds or NAME=cyclonedds");
      }
      o.backend_of[b.substr(0, eq)] = value;
    }
    if (check) {
      for (const auto& c : d.components) (void)wmr::launch::find_executable(c, o.exe_dir);
      std::cout << wmr::launch::to_yaml(d);
      return 0;
    }
    return wmr::launch::run_deployment(d, o);
  } catch (const wmr::launch::DeploymentError& e) {
    std::cerr << "wmr launch: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "wmr launch: " << e.what() << "\n";
    return 2;
  }
}
