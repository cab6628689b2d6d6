#pragma once
/// @file `wmr security init`: the DDS Security folder of a deployment (docs/SECURITY.md) — a CA,
/// one identity per component and per operator tool, a governance document and one permissions
/// document per identity, generated from the publishers column of bus::kTopicTable.
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "launch/deployment.hpp"

namespace wmr::security {

/// One identity: its name (the participant's, e.g. "controller" or a deployment component's
/// name) and its kind (bus::kinds::), which sets its permissions.
struct Identity {
  std::string name;
  std::string kind;
};

/// Without a deployment: one identity per kind, named after it. With one: an identity per
/// component that has a participant (kind = its executable without "wmr-"), plus the tools
/// (replay, estop, monitor) unless a component already bears the name.
/// @throws std::invalid_argument for a component whose executable is of no known kind.
std::vector<Identity> identities_of(const launch::Deployment* deployment);

/// The topic expressions (DDS Security fnmatch patterns, "*/<suffix>") `kind` may publish.
/// @throws std::invalid_argument for an unknown kind, listing the known ones.
std::vector<std::string> publish_topics(const std::string& kind);

/// The governance document (docs/SECURITY.md says what it protects, and why).
std::string governance_xml();

/// The permissions document of one identity, valid from `not_before` to `not_after` (UTC).
std::string permissions_xml(const Identity& id, std::time_t not_before, std::time_t not_after);

/// "CN=<name>,O=wmr": the identity's subject as RFC 2253 writes it (the permissions' subject_name).
std::string subject_of(const std::string& name);

struct InitOptions {
  std::filesystem::path dir;
  const launch::Deployment* deployment = nullptr;
  int days = 365;      ///< validity of the certificates and the permissions
  bool force = false;  ///< replace an existing folder's identities (the CA is kept)
};

/// Writes the folder: ca/ca.key.pem (keep it off the robots), ca.cert.pem, governance.{xml,p7s},
/// identities/<name>/{key.pem,cert.pem,permissions.xml,permissions.p7s}. Keys are 0600.
/// @throws std::runtime_error naming the openssl command that failed and its output.
std::vector<Identity> init(const InitOptions& o);

}  // namespace wmr::security
