// The backend-neutral part of participant creation: backend choice, default files, the address
// guard's rules, and the factory that calls the backend compiled in.
#include "wmr/bus/participant.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "internal.hpp"

#ifndef WMR_BUS_DEPLOY_DIR
#error "WMR_BUS_DEPLOY_DIR must be defined by the build"
#endif

namespace wmr::bus {

std::string deploy_dir() {
  if (const char* env = std::getenv("WMR_DEPLOY_DIR"); env != nullptr && *env != '\0') return env;
  return WMR_BUS_DEPLOY_DIR;
}

std::string_view to_string(WriteResult r) noexcept {
  switch (r) {
    case WriteResult::kOk:
      return "ok";
    case WriteResult::kInvalid:
      return "invalid (a sequence exceeds its IDL bound)";
    case WriteResult::kTimeout:
      return "timeout";
    case WriteResult::kError:
      return "error";
  }
  return "?";
}

std::string_view to_string(EventKind k) noexcept {
  switch (k) {
    case EventKind::kMatched:
      return "matched";
    case EventKind::kDeadlineMissed:
      return "deadline_missed";
    case EventKind::kLivelinessChanged:
      return "liveliness_changed";
    case EventKind::kLivelinessLost:
      return "liveliness_lost";
    case EventKind::kIncompatibleQos:
      return "incompatible_qos";
    case EventKind::kSampleLost:
      return "sample_lost";
    case EventKind::kTypeMismatch:
      return "type_mismatch";
  }
  return "?";
}

std::string_view to_string(DiscoveredEndpoint::Kind k) noexcept {
  return k == DiscoveredEndpoint::Kind::kWriter ? "writer" : "reader";
}

namespace internal {

namespace {
void require_file(const std::string& path, std::string_view what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument(std::string(what) + " '" + path + "': no such file");
  }
}
}  // namespace

ResolvedOptions resolve_options(const ParticipantOptions& options, const std::string& backend) {
  if (options.domain_id > kMaxDomainId) {
    throw std::invalid_argument("DDS domain id " + std::to_string(options.domain_id) +
                                ": expected 0.." + std::to_string(kMaxDomainId) +
                                " (ports 7400 + 250 * id must fit in 16 bits)");
  }
  ResolvedOptions r;
  r.backend = backend;
  r.domain_id = options.domain_id;
  r.name = options.name.empty() ? std::string("wmr") : options.name;
  r.allowed_addresses = options.allowed_addresses;
  for (const auto& a : r.allowed_addresses) {
    in_addr parsed{};
    if (::inet_pton(AF_INET, a.c_str(), &parsed) != 1) {
      throw std::invalid_argument("allowed address '" + a +
                                  "': expected an IPv4 address in dotted decimal (a.b.c.d)");
    }
  }
  r.participant_profile = options.participant_profile;
  const std::string dir = deploy_dir();
  if (options.dds_profile_file.empty()) {
    r.dds_profile_file = dir + "/dds/" + backend + "_loopback.xml";
    r.default_dds_profile = true;
    if (backend == "fastdds" && r.participant_profile.empty()) r.participant_profile = "lo_shm_udp";
  } else {
    r.dds_profile_file = options.dds_profile_file;
    r.default_dds_profile = false;
  }
  if (backend == "cyclonedds" && !r.participant_profile.empty()) {
    throw std::invalid_argument("participant profile '" + r.participant_profile +
                                "': the cyclonedds backend has no participant profiles; give a "
                                "Cyclone XML file as the DDS profile file instead");
  }
  if (options.qos_file.empty()) {
    r.qos_file =
        dir + (backend == "fastdds" ? "/qos/fastdds_profiles.xml" : "/qos/cyclonedds_qos.yaml");
  } else {
    r.qos_file = options.qos_file;
  }
  require_file(r.dds_profile_file, "DDS profile file");
  require_file(r.qos_file, "QoS profile file");
  if (!options.secure_dir.empty()) {
    r.security = security_files(options.secure_dir, options.identity);
  } else if (!options.identity.empty()) {
    throw std::invalid_argument("DDS Security identity '" + options.identity +
                                "' given without a security folder (--secure DIR or $WMR_SECURE)");
  }
  return r;
}

std::string read_file(const std::string& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(std::string(what) + " '" + path + "': cannot read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void check_xml_well_formed(const std::string& text, const std::string& path,
                           std::string_view what) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw std::invalid_argument(std::string(what) + " '" + path + "': malformed XML at line " +
                                std::to_string(doc.ErrorLineNum()) + ": " + doc.ErrorStr());
  }
  if (doc.RootElement() == nullptr) {
    throw std::invalid_argument(std::string(what) + " '" + path + "': empty XML document");
  }
}

namespace {
void collect_elements(const tinyxml2::XMLElement* e, std::string_view name,
                      std::vector<std::string>& out) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    if (name == e->Name()) {
      if (const char* p = e->Attribute("profile_name")) out.emplace_back(p);
    }
    collect_elements(e->FirstChildElement(), name, out);
  }
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}
}  // namespace

std::vector<std::string> fastdds_endpoint_profile_names(const std::string& text,
                                                        std::string_view element) {
  tinyxml2::XMLDocument doc;
  std::vector<std::string> out;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) return out;
  collect_elements(doc.RootElement(), element, out);
  return out;
}

bool is_loopback(std::string_view a) noexcept {
  if (a == "lo" || a == "localhost" || a == "::1") return true;
  if (!starts_with(a, "127.")) return false;
  // 127.x.y.z with digits and dots only.
  int dots = 0;
  for (const char c : a) {
    if (c == '.') {
      ++dots;
    } else if (c < '0' || c > '9') {
      return false;
    }
  }
  return dots == 3;
}

namespace {
const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* e, const char* name) {
  return e != nullptr ? e->FirstChildElement(name) : nullptr;
}
std::string text_of(const tinyxml2::XMLElement* e) {
  const char* t = e != nullptr ? e->GetText() : nullptr;
  std::string s = t != nullptr ? t : "";
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto en = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, en - b + 1);
}
}  // namespace

namespace {

std::optional<in_addr> ipv4(std::string_view a) {
  in_addr out{};
  const std::string s(a);
  if (::inet_pton(AF_INET, s.c_str(), &out) != 1) return std::nullopt;
  return out;
}

/// Why `a` can never be used ("" if it may): a wildcard, multicast, not an IPv4 address.
std::string never_allowed(std::string_view a) {
  if (a.empty() || a == "0.0.0.0" || a == "::" || a == "*") {
    return "'" + std::string(a) + "' is a wildcard (it means every interface)";
  }
  if (is_loopback(a)) return "";
  const auto v4 = ipv4(a);
  if (!v4) {
    return "'" + std::string(a) +
           "' is not an IPv4 address (the guard resolves no names and allows IPv6 only as ::1)";
  }
  const auto first = ntohl(v4->s_addr) >> 24;
  if (first >= 224 && first <= 239) return "'" + std::string(a) + "' is a multicast address";
  if (first == 255) return "'" + std::string(a) + "' is a broadcast address";
  return "";
}

}  // namespace

std::vector<LocalAddress> local_addresses() {
  std::vector<LocalAddress> out;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return out;
  for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* sin = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
    if (::inet_ntop(AF_INET, &sin->sin_addr, text, sizeof text) == nullptr) continue;
    out.push_back({i->ifa_name, text});
  }
  ::freeifaddrs(list);
  return out;
}

AddressPolicy::AddressPolicy(std::vector<std::string> allowed, std::vector<LocalAddress> local)
    : allowed_(std::move(allowed)), local_(std::move(local)) {}

AddressPolicy AddressPolicy::for_this_machine(const std::vector<std::string>& allowed) {
  return {allowed, allowed.empty() ? std::vector<LocalAddress>{} : local_addresses()};
}

std::string AddressPolicy::allowed_text() const {
  if (allowed_.empty()) return "loopback only";
  return "loopback, " + join(allowed_);
}

std::string AddressPolicy::check_peer(std::string_view a) const {
  if (auto why = never_allowed(a); !why.empty()) return why;
  if (is_loopback(a)) return "";
  if (std::find(allowed_.begin(), allowed_.end(), a) != allowed_.end()) return "";
  return "'" + std::string(a) + "' is not allowed (allowed: " + allowed_text() + ")";
}

std::string AddressPolicy::check_bind(std::string_view a) const {
  if (auto why = check_peer(a); !why.empty()) return why;
  if (is_loopback(a)) return "";
  for (const auto& l : local_) {
    if (l.address == a) return "";
  }
  std::vector<std::string> mine;
  for (const auto& l : local_) mine.push_back(l.address + " (" + l.interface + ")");
  return "'" + std::string(a) + "' is not an address of this machine (it has " +
         (mine.empty() ? std::string("none") : join(mine)) + ")";
}

std::string AddressPolicy::check_interface(std::string_view name) const {
  if (name == "lo") return "";
  std::vector<std::string> found;
  for (const auto& l : local_) {
    if (l.interface == name) found.push_back(l.address);
  }
  if (found.empty()) {
    if (allowed_.empty()) return "interface '" + std::string(name) + "' is not loopback";
    return "no interface '" + std::string(name) + "' with an IPv4 address on this machine";
  }
  for (const auto& a : found) {
    if (auto why = check_bind(a); !why.empty()) {
      return "interface '" + std::string(name) + "' has " + a + ": " + why;
    }
  }
  return "";
}

std::vector<std::string> cyclonedds_address_violations(const std::string& xml_text,
                                                       const std::string& path,
                                                       const AddressPolicy& policy) {
  check_xml_well_formed(xml_text, path, "Cyclone DDS configuration");
  tinyxml2::XMLDocument doc;
  doc.Parse(xml_text.data(), xml_text.size());
  std::vector<std::string> v;
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (std::string_view(root->Name()) != "CycloneDDS") {
    v.push_back("root element is <" + std::string(root->Name()) + ">, expected <CycloneDDS>");
    return v;
  }
  const tinyxml2::XMLElement* domain = root->FirstChildElement("Domain");
  if (domain == nullptr) v.emplace_back("no <Domain> element: Cyclone would use its defaults");
  for (; domain != nullptr; domain = domain->NextSiblingElement("Domain")) {
    const char* id_attr = domain->Attribute("Id");
    const std::string id = id_attr != nullptr ? id_attr : "any";
    const auto* general = child(domain, "General");
    const auto* interfaces = child(general, "Interfaces");
    int count = 0;
    for (const auto* ni = child(interfaces, "NetworkInterface"); ni != nullptr;
         ni = ni->NextSiblingElement("NetworkInterface")) {
      ++count;
      const char* name = ni->Attribute("name");
      const char* address = ni->Attribute("address");
      const std::string why = name != nullptr ? policy.check_interface(name)
                                              : policy.check_bind(address ? address : "");
      if (!why.empty())
        v.push_back("Domain " + id + ": General/Interfaces/NetworkInterface: " + why);
    }
    if (const auto* legacy = child(general, "NetworkInterfaceAddress")) {
      ++count;
      const std::string a = text_of(legacy);
      const std::string why =
          ipv4(a) || a.empty() ? policy.check_bind(a) : policy.check_interface(a);
      if (!why.empty()) v.push_back("Domain " + id + ": General/NetworkInterfaceAddress: " + why);
    }
    if (count == 0) {
      v.push_back("Domain " + id +
                  ": no General/Interfaces/NetworkInterface: Cyclone would pick a network "
                  "interface itself");
    }
    const std::string multicast = text_of(child(general, "AllowMulticast"));
    if (multicast != "false") {
      v.push_back("Domain " + id + ": General/AllowMulticast is '" +
                  (multicast.empty() ? std::string("default") : multicast) + "', expected 'false'");
    }
    const auto* peers = child(child(domain, "Discovery"), "Peers");
    for (const auto* p = child(peers, "Peer"); p != nullptr; p = p->NextSiblingElement("Peer")) {
      const char* address = p->Attribute("address");
      std::string a = address != nullptr ? address : "";
      if (const auto colon = a.rfind(':'); colon != std::string::npos && a != "::1") {
        a = a.substr(0, colon);  // host:port
      }
      if (const auto why = policy.check_peer(a); !why.empty()) {
        v.push_back("Domain " + id + ": Discovery/Peers/Peer: " + why);
      }
    }
  }
  return v;
}

void enforce_addresses(const std::vector<std::string>& violations, const ResolvedOptions& o) {
  if (violations.empty()) return;
  const auto policy = AddressPolicy(o.allowed_addresses, {});
  throw std::invalid_argument(
      "DDS profile file '" + o.dds_profile_file + "'" +
      (o.participant_profile.empty() ? "" : " (profile '" + o.participant_profile + "')") +
      " breaks the address guard: " + join(violations, "; ") +
      ". Allowed: " + policy.allowed_text() +
      (o.allowed_addresses.empty()
           ? " (DDS stays on this machine unless a multi-host deployment names its hosts' "
             "addresses: allowed_addresses, --allow-address, WMR_DDS_ALLOW; docs/DEPLOYMENT.md)"
           : " (the addresses of the deployment's hosts)"));
}

std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out.append(sep);
    out.append(items[i]);
  }
  return out;
}

void throw_unknown_profile(const std::string& name, const std::string& file,
                           const std::vector<std::string>& known) {
  throw std::invalid_argument("unknown QoS profile '" + name + "' in '" + file +
                              "': known: " + join(known));
}

}  // namespace internal
}  // namespace wmr::bus
