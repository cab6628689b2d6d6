// wmr-launch: runs a deployment file (deploy/deployments/*.yaml): on this host, or one host's
// part of a multi-host deployment (--host), or every host's part in its network namespace
// (--netns PREFIX, namespaces made by wmr-netns up PREFIX --deployment FILE).
//
//   wmr-launch DEPLOYMENT.yaml [--host NAME | --netns PREFIX] [--domain N]
//              [--backend fastdds|cyclonedds] [--backend-of NAME=BACKEND]... [--check]
//              [--print-dds fastdds|cyclonedds|discovery_server --host NAME]
//
// Exit code: that of the component marked exit_with (the supervisor: 0 task succeeded, 1 failed),
// 2 for a bad deployment file, 3 when a component died, 130 when interrupted.

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "launch/dds_config.hpp"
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
  std::string host;
  std::string netns;
  std::string print_dds;
  bool print_firewall = false;
  std::string secure;
  app.add_option("deployment", file, "deployment file (deploy/deployments/*.yaml)")->required();
  app.add_option("--domain", domain, "DDS domain id of every component (WMR_DOMAIN)")
      ->transform(wmr::config::cli::integer(0, 232));
  app.add_option("--backend", backend, "backend of every component (WMR_BACKEND)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--backend-of", backend_of, "NAME=BACKEND: one component's backend (repeatable)");
  auto* host_opt =
      app.add_option("--host", host, "a multi-host deployment: start this host's part only");
  app.add_option("--netns", netns,
                 "a multi-host deployment: start every host's part, host H in network namespace "
                 "PREFIX-H (wmr-netns up PREFIX --deployment FILE)")
      ->excludes(host_opt);
  app.add_option("--print-dds", print_dds,
                 "print the generated DDS file of --host (fastdds, cyclonedds) or the discovery "
                 "server's profile, start nothing")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "discovery_server"}));
  app.add_flag("--print-firewall", print_firewall,
               "print the nftables ruleset of --host (DDS ports of the domain open to the hosts "
               "only: nft -f), start nothing");
  app.add_option("--secure", secure,
                 "DDS Security for every component: a folder of tools/wmr security init "
                 "(default: the deployment's 'security')");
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
    o.host = host;
    o.secure_dir = secure;
    o.deployment_dir = dir;
    if (!netns.empty()) {
      for (const auto& h : d.hosts) o.netns_of[h.name] = netns + "-" + h.name;
    }
    if (print_firewall) {
      if (host.empty()) throw wmr::launch::DeploymentError("--print-firewall: give --host NAME");
      const unsigned dom = domain ? *domain : d.domain.value_or(0);
      std::cout << wmr::launch::firewall_nft(d, d.host(host), dom);
      return 0;
    }
    if (!print_dds.empty()) {
      if (print_dds == "discovery_server") {
        if (!d.discovery_server) {
          throw wmr::launch::DeploymentError("deployment " + d.name + " has no discovery_server");
        }
        std::cout << wmr::launch::discovery_server_xml(d);
        return 0;
      }
      if (host.empty()) throw wmr::launch::DeploymentError("--print-dds: give --host NAME");
      const auto& h = d.host(host);
      std::cout << (print_dds == "fastdds" ? wmr::launch::fastdds_profile_xml(d, h)
                                           : wmr::launch::cyclonedds_config_xml(d, h));
      return 0;
    }
    if (check) {
      const bool whole = d.multi_host() && host.empty() && netns.empty();
      for (const auto& c : whole ? d.components : wmr::launch::components_to_run(d, o)) {
        (void)wmr::launch::find_executable(c, o.exe_dir);
      }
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
