#pragma once
/// @file "Several machines" on this one (docs/DEPLOYMENT.md): a network namespace per host, each
/// with `lo` and one veth `eth0` carrying its private address, the other ends joined by a bridge
/// in a namespace of its own. Nothing is created in the namespace of the caller: no address of
/// ours is ever on this machine's own interfaces. Needs root (ip netns). Made with iproute2's
/// `ip` and `tc` (run directly, no shell).
///
/// Names: PREFIX-HOST for a host, PREFIX-br for the bridge; inside the bridge namespace host i's
/// end is `v<i>`. Addresses: the hosts' own, all in one private /24 (10/8, 172.16/12,
/// 192.168/16).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace wmr::launch {

struct NetnsHost {
  std::string name;     ///< the deployment's host name
  std::string address;  ///< its IPv4 address inside its namespace
};

/// A rate cap on a host's link, both ways (tc tbf on its eth0 and on its bridge port).
struct LinkRate {
  double bits_per_s = 0.0;
};

/// "4800bit", "64kbit", "1mbit", "9600" (bit/s) → bit/s. @throws std::invalid_argument.
double parse_rate(const std::string& text);

/// The namespaces of PREFIX: made by up(), removed by down() and by the destructor, so that
/// every exit path that unwinds tears them down (a SIGKILLed owner leaves them: `down` of the
/// same prefix, or `wmr-netns down PREFIX`, removes whatever is left).
class NetnsSet {
 public:
  /// @throws std::invalid_argument for a bad prefix (1-10 of [a-z0-9]), host name or address.
  NetnsSet(std::string prefix, std::vector<NetnsHost> hosts);
  ~NetnsSet();
  NetnsSet(const NetnsSet&) = delete;
  NetnsSet& operator=(const NetnsSet&) = delete;

  /// Removes what an earlier run of this prefix left, then makes the namespaces.
  /// @throws std::runtime_error naming the command that failed (after removing what it made).
  void up();
  /// Removes every namespace of the prefix (also those not made by this object). Never throws.
  void down() noexcept;
  /// Caps `host`'s link at `rate` both ways. @throws std::runtime_error.
  void set_rate(const std::string& host, const LinkRate& rate);
  /// Takes `host`'s link down (false) or up (true). @throws std::runtime_error.
  void set_link(const std::string& host, bool up);

  /// Bytes sent and received so far on `host`'s link (its eth0). @throws std::runtime_error.
  struct LinkBytes {
    std::uint64_t tx = 0;
    std::uint64_t rx = 0;
  };
  [[nodiscard]] LinkBytes link_bytes(const std::string& host) const;

  /// The destructor leaves the namespaces (wmr-netns up: they outlive the command).
  void keep() noexcept { made_ = false; }

  [[nodiscard]] std::string namespace_of(const std::string& host) const;
  /// host → namespace, for LaunchOptions::netns_of.
  [[nodiscard]] std::map<std::string, std::string> namespaces() const;
  [[nodiscard]] const std::string& prefix() const { return prefix_; }

 private:
  [[nodiscard]] std::size_t index_of(const std::string& host) const;
  std::string prefix_;
  std::vector<NetnsHost> hosts_;
  bool made_ = false;
};

/// Deletes every network namespace PREFIX-* (and with them their veths and qdiscs). Never throws.
void remove_namespaces(const std::string& prefix) noexcept;

/// The network namespaces whose name starts with PREFIX- (`ip netns list`).
std::vector<std::string> namespaces_with_prefix(const std::string& prefix);

/// Runs argv (no shell); returns its exit code, its output in `output`.
int run_command(const std::vector<std::string>& argv, std::string* output = nullptr);

}  // namespace wmr::launch
