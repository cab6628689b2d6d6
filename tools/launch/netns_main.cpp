// wmr-netns: "several machines" on this one — network namespaces joined by a bridge, with
// private addresses inside them only (launch/netns.hpp, docs/DEPLOYMENT.md). Needs root.
//
//   wmr-netns up PREFIX HOST=ADDRESS... | --deployment FILE   [--rate HOST=RATE]...
//   wmr-netns down PREFIX          remove every namespace PREFIX-* (and so their links)
//   wmr-netns list PREFIX          print them; exit 1 if there is any (a leftover check)
//   wmr-netns link PREFIX HOST up|down
//
// Then: wmr-launch FILE --netns PREFIX runs each host's part in PREFIX-HOST.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "launch/deployment.hpp"
#include "launch/netns.hpp"

namespace {

using wmr::launch::NetnsHost;

std::pair<std::string, std::string> split_eq(const std::string& s, const std::string& what) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == s.size()) {
    throw std::invalid_argument(what + " '" + s + "': expected NAME=VALUE");
  }
  return {s.substr(0, eq), s.substr(eq + 1)};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmr-netns: network namespaces as hosts, for multi-host tests on one machine"};
  app.require_subcommand(1);
  std::string prefix;
  std::vector<std::string> hosts;
  std::string deployment;
  std::vector<std::string> rates;
  std::string host;
  std::string state;
  auto* up = app.add_subcommand("up", "make PREFIX-HOST for every host, bridged");
  up->add_option("prefix", prefix, "name prefix, 1-10 of [a-z0-9_]")->required();
  up->add_option("hosts", hosts, "HOST=ADDRESS (private IPv4, one /24)");
  up->add_option("--deployment", deployment, "the hosts of this deployment file");
  up->add_option("--rate", rates, "HOST=RATE: cap that host's link, e.g. robot=4800bit");
  auto* down = app.add_subcommand("down", "remove every namespace PREFIX-*");
  down->add_option("prefix", prefix)->required();
  auto* list = app.add_subcommand("list", "print the namespaces PREFIX-*; exit 1 if any");
  list->add_option("prefix", prefix)->required();
  auto* link = app.add_subcommand("link", "take a host's link up or down");
  link->add_option("prefix", prefix)->required();
  link->add_option("host", host)->required();
  link->add_option("state", state)->required()->check(CLI::IsMember({"up", "down"}));
  CLI11_PARSE(app, argc, argv);
  try {
    if (*down) {
      wmr::launch::remove_namespaces(prefix);
      const auto left = wmr::launch::namespaces_with_prefix(prefix);
      for (const auto& n : left) std::cerr << "wmr-netns: still there: " << n << "\n";
      return left.empty() ? 0 : 1;
    }
    if (*list) {
      const auto found = wmr::launch::namespaces_with_prefix(prefix);
      for (const auto& n : found) std::cout << n << "\n";
      return found.empty() ? 0 : 1;
    }
    std::vector<NetnsHost> set;
    if (!deployment.empty()) {
      for (const auto& h : wmr::launch::load_deployment(deployment).hosts) {
        set.push_back({h.name, h.address});
      }
    }
    for (const auto& h : hosts) {
      auto [name, address] = split_eq(h, "host");
      set.push_back({name, address});
    }
    if (*up) {
      if (set.empty()) throw std::invalid_argument("up: no hosts (HOST=ADDRESS or --deployment)");
      wmr::launch::NetnsSet ns(prefix, set);
      ns.up();
      for (const auto& r : rates) {
        auto [name, value] = split_eq(r, "--rate");
        ns.set_rate(name, {wmr::launch::parse_rate(value)});
      }
      ns.keep();
      for (const auto& h : set) std::cout << ns.namespace_of(h.name) << " " << h.address << "\n";
      return 0;
    }
    // link: the namespace PREFIX-HOST must exist.
    const auto found = wmr::launch::namespaces_with_prefix(prefix);
    if (std::find(found.begin(), found.end(), prefix + "-" + host) == found.end()) {
      throw std::invalid_argument("no namespace " + prefix + "-" + host + " (wmr-netns up first)");
    }
    return wmr::launch::run_command(
               {"ip", "-n", prefix + "-" + host, "link", "set", "eth0", state}) == 0
               ? 0
               : 1;
  } catch (const std::exception& e) {
    std::cerr << "wmr-netns: " << e.what() << "\n";
    return 2;
  }
}
