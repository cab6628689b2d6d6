#pragma once
/// @file A Foxglove WebSocket server (protocol `foxglove.websocket.v1`, the one Foxglove and
/// `@foxglove/ws-protocol` speak), independent of DDS: it advertises a fixed set of channels,
/// takes subscriptions, and streams the messages it is given to the clients subscribed to them
/// (docs/TELEMETRY.md, "Live: wmr-bridge").
///
/// One I/O thread (Boost.Beast) serves every client; publish() may be called from any thread
/// and only hands the message over. A client that does not keep up gets its message frames
/// dropped (counted) once its queue holds `max_queue_bytes`: a slow viewer never holds the bus
/// back. Control messages (serverInfo, advertise, status) are never dropped.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spdlog {
class logger;
}

namespace wmr::bridge {

struct Channel {
  std::uint32_t id = 0;
  std::string topic;            ///< "mario/pose"
  std::string encoding;         ///< "cdr"
  std::string schema_name;      ///< "wmr::msg::Pose"
  std::string schema;           ///< the IDL text
  std::string schema_encoding;  ///< "omgidl"
};

struct ServerOptions {
  std::string address = "127.0.0.1";  ///< loopback by default
  std::uint16_t port = 8765;          ///< 0: any free port (port() says which)
  std::size_t max_queue_bytes = 4U << 20;
  std::string name = "wmr-bridge";
};

/// Counters since the start; latencies of the message frames written, in µs: from the DDS
/// writer's source timestamp (`source`) and from the moment the bridge took the sample (`bridge`).
struct ServerStats {
  std::uint64_t clients_connected = 0, clients_now = 0, refused = 0;
  std::uint64_t frames_sent = 0, frames_dropped = 0, bytes_sent = 0, protocol_errors = 0;
  std::vector<double> source_to_frame_us, bridge_to_frame_us;  ///< the last ≤ 200 000
};

/// CLOCK_REALTIME in ns: the clock of DDS source timestamps and of the latencies above.
std::int64_t realtime_ns();

class FoxgloveServer {
 public:
  /// Binds and starts serving. @throws std::runtime_error naming the address and port (in use,
  /// not an address of this machine, not an IP address).
  FoxgloveServer(ServerOptions options, std::vector<Channel> channels,
                 std::shared_ptr<spdlog::logger> log);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  [[nodiscard]] std::uint16_t port() const;
  /// True when some client is subscribed to `channel` (so that the caller may skip encoding).
  [[nodiscard]] bool wanted(std::uint32_t channel) const;
  /// Sends `payload` on `channel` to its subscribers, with `source_ns` (CLOCK_REALTIME, the
  /// writer's stamp) as the message's timestamp; `taken_ns` (CLOCK_REALTIME) is when the bridge
  /// took it. Thread-safe.
  void publish(std::uint32_t channel, std::uint64_t source_ns, std::int64_t taken_ns,
               std::vector<std::uint8_t> payload);
  [[nodiscard]] ServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace wmr::bridge
