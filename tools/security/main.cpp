// wmr-security: DDS Security folders for wmr deployments (docs/SECURITY.md).
//   wmr-security init DIR [--deployment FILE] [--days N] [--force]
//   wmr-security check DIR    every identity's files verified as a participant verifies them
//   wmr-security show DIR     who may publish what (from each verified permissions document)
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "launch/deployment.hpp"
#include "security/security_init.hpp"
#include "wmr/bus/participant.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::string> identity_names(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "identities", ec)) {
    if (e.is_directory()) out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) {
    throw std::invalid_argument("'" + dir.string() +
                                "' holds no identities: make them with tools/wmr security init " +
                                dir.string());
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmr-security: DDS Security identities and permissions for wmr (docs/SECURITY.md)",
               "wmr-security"};
  app.require_subcommand(1);
  wmr::security::InitOptions io;
  std::string dir;
  std::string deployment;
  auto* init = app.add_subcommand(
      "init", "make DIR: a CA, an identity per component (and per tool), governance, permissions");
  init->add_option("dir", dir, "the folder to write")->required();
  init->add_option("--deployment", deployment,
                   "one identity per component of this deployment file (default: one per kind)");
  init->add_option("--days", io.days, "validity of certificates and permissions")
      ->capture_default_str();
  init->add_flag("--force", io.force, "make the identities again (the CA is kept)");
  auto* check = app.add_subcommand("check", "verify every identity in DIR as a participant does");
  check->add_option("dir", dir, "the folder")->required();
  auto* show = app.add_subcommand("show", "list DIR's identities and the topics each may publish");
  show->add_option("dir", dir, "the folder")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    if (init->parsed()) {
      std::optional<wmr::launch::Deployment> d;
      if (!deployment.empty()) d = wmr::launch::load_deployment(deployment);
      io.dir = dir;
      io.deployment = d ? &*d : nullptr;
      const auto ids = wmr::security::init(io);
      std::cout << "wmr-security: " << ids.size() << " identities in " << dir
                << " (copy ca.cert.pem, governance.p7s and identities/<name>/ to each host; "
                   "keep ca/ off the robots)\n";
      for (const auto& id : ids) std::cout << "  " << id.name << " (" << id.kind << ")\n";
      return 0;
    }
    int bad = 0;
    for (const auto& name : identity_names(dir)) {
      try {
        const auto f = wmr::bus::security_files(dir, name);  // verified, permissions read
        if (check->parsed()) {
          std::cout << name << ": ok\n";
        } else {
          std::cout << name << ":";
          for (const auto& t : f.publish) std::cout << " " << t;
          std::cout << "\n";
        }
      } catch (const std::exception& e) {
        std::cout << name << ": " << e.what() << "\n";
        ++bad;
      }
    }
    return bad == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmr-security: %s\n", e.what());
    return 2;
  }
}
