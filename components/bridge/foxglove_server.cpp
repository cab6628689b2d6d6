// The Foxglove WebSocket server of wmr-bridge (foxglove_server.hpp), on Boost.Beast.
#include "foxglove_server.hpp"

#include <spdlog/spdlog.h>
#include <time.h>

#include <array>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

namespace wmr::bridge {

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::size_t kLatencyKept = 200000;
constexpr std::uint8_t kMessageData = 0x01;

void keep(std::vector<double>& v, std::uint64_t n, double x) {
  if (v.size() < kLatencyKept) {
    v.push_back(x);
  } else {
    v[n % kLatencyKept] = x;
  }
}

/// One frame waiting to be written: a text message, or a message-data header + shared payload.
struct Frame {
  bool text = false;
  std::string bytes;  ///< the text, or the 13-byte header
  std::shared_ptr<const std::vector<std::uint8_t>> payload;
  std::uint64_t source_ns = 0;
  std::int64_t taken_ns = 0;
  [[nodiscard]] std::size_t size() const { return bytes.size() + (payload ? payload->size() : 0); }
};

}  // namespace

std::int64_t realtime_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

class Session;

struct FoxgloveServer::Impl {
  ServerOptions opt;
  std::vector<Channel> channels;
  std::shared_ptr<spdlog::logger> log;
  std::vector<std::weak_ptr<Session>> sessions;  // I/O thread only
  std::unique_ptr<std::atomic<int>[]> subscribers;
  std::string server_info, advertise;
  mutable std::mutex stats_mutex;
  ServerStats stats;
  std::uint64_t latencies = 0;
  // Last, so destroyed first: the sessions its pending handlers hold end while the members
  // above, which they update, still exist.
  net::io_context ioc;
  tcp::acceptor acceptor{ioc};
  std::thread thread;

  void accept();
  void count(const std::function<void(ServerStats&)>& f) {
    const std::lock_guard lock(stats_mutex);
    f(stats);
  }
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, FoxgloveServer::Impl& server)
      : ws_(std::move(socket)), srv_(server) {}
  ~Session() { close(); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void start() {
    beast::error_code ec;
    // Small frames, sent as they come: without this, Nagle + delayed ACK hold one up to 40 ms.
    ws_.next_layer().socket().set_option(tcp::no_delay(true), ec);
    const auto peer = ws_.next_layer().socket().remote_endpoint(ec);
    peer_ = ec ? "?" : peer.address().to_string() + ":" + std::to_string(peer.port());
    ws_.next_layer().expires_after(std::chrono::seconds(10));
    http::async_read(
        ws_.next_layer(), in_, req_,
        [self = shared_from_this()](beast::error_code e, std::size_t) { self->on_request(e); });
  }

  /// A message of `channel` for each of this client's subscriptions to it.
  void deliver(std::uint32_t channel, const std::shared_ptr<const std::vector<std::uint8_t>>& p,
               std::uint64_t source_ns, std::int64_t taken_ns) {
    if (!open_) return;
    for (const auto& [sub, ch] : subs_) {
      if (ch != channel) continue;
      Frame f;
      f.bytes.resize(13);
      f.bytes[0] = static_cast<char>(kMessageData);
      std::memcpy(f.bytes.data() + 1, &sub, 4);
      std::memcpy(f.bytes.data() + 5, &source_ns, 8);
      f.payload = p;
      f.source_ns = source_ns;
      f.taken_ns = taken_ns;
      if (queued_ + f.size() > srv_.opt.max_queue_bytes) {
        srv_.count([](ServerStats& s) { ++s.frames_dropped; });
        continue;
      }
      enqueue(std::move(f));
    }
  }

 private:
  void on_request(beast::error_code ec) {
    if (ec) return;  // gone before it asked for anything
    if (!websocket::is_upgrade(req_)) {
      refuse(
          "wmr-bridge is a Foxglove WebSocket server (subprotocol foxglove.websocket.v1): "
          "open ws://<this address> in Foxglove, not an HTTP page");
      return;
    }
    const std::string protocols(req_[http::field::sec_websocket_protocol]);
    if (protocols.find(kSubprotocol) == std::string::npos) {
      refuse("expected the WebSocket subprotocol foxglove.websocket.v1, got '" + protocols + "'");
      return;
    }
    ws_.next_layer().expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& r) {
      r.set(http::field::sec_websocket_protocol, kSubprotocol);
      r.set(http::field::server, "wmr-bridge");
    }));
    ws_.async_accept(req_,
                     [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
  }

  void refuse(const std::string& why) {
    srv_.count([](ServerStats& s) { ++s.refused; });
    srv_.log->warn("client {} refused: {}", peer_, why);
    auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request,
                                                                   req_.version());
    res->set(http::field::server, "wmr-bridge");
    res->set(http::field::content_type, "text/plain");
    res->body() = why + "\n";
    res->keep_alive(false);
    res->prepare_payload();
    http::async_write(ws_.next_layer(), *res,
                      [self = shared_from_this(), res](beast::error_code, std::size_t) {
                        beast::error_code e;
                        self->ws_.next_layer().socket().shutdown(tcp::socket::shutdown_send, e);
                      });
  }

  void on_accept(beast::error_code ec) {
    if (ec) {
      srv_.log->warn("client {}: WebSocket handshake failed: {}", peer_, ec.message());
      return;
    }
    open_ = true;
    srv_.sessions.push_back(weak_from_this());
    srv_.count([](ServerStats& s) {
      ++s.clients_connected;
      ++s.clients_now;
    });
    srv_.log->info("client {} connected", peer_);
    send_text(srv_.server_info);
    send_text(srv_.advertise);
    read();
  }

  void read() {
    ws_.async_read(msg_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_read(ec);
    });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      if (ec != websocket::error::closed) srv_.log->info("client {}: {}", peer_, ec.message());
      srv_.log->info("client {} disconnected", peer_);
      close();
      return;
    }
    if (ws_.got_text()) {
      handle(beast::buffers_to_string(msg_.data()));
    } else {
      error("binary client messages (clientPublish) are not supported: wmr-bridge only reads");
    }
    msg_.consume(msg_.size());
    read();
  }

  void status(int level, const std::string& message) {
    if (level == 2) srv_.count([](ServerStats& s) { ++s.protocol_errors; });
    srv_.log->warn("client {}: {}", peer_, message);
    send_text(json{{"op", "status"}, {"level", level}, {"message", message}}.dump());
  }
  void error(const std::string& message) { status(2, message); }

  void handle(const std::string& text) {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {
      error("not JSON (" + std::string(e.what()) + "): expected {\"op\": ...}");
      return;
    }
    if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) {
      error("expected a JSON object with a string \"op\", got " + j.dump().substr(0, 80));
      return;
    }
    const std::string op = j["op"];
    if (op == "subscribe") {
      subscribe(j);
    } else if (op == "unsubscribe") {
      unsubscribe(j);
    } else {
      status(1, "op '" + op + "' is not supported by wmr-bridge (it advertises and streams only)");
    }
  }

  void subscribe(const json& j) {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) {
      error("subscribe: expected \"subscriptions\": [{\"id\": N, \"channelId\": N}, ...]");
      return;
    }
    for (const auto& s : j["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s["id"].is_number_unsigned() ||
          !s.contains("channelId") || !s["channelId"].is_number_unsigned()) {
        error("subscribe: expected {\"id\": N, \"channelId\": N} with unsigned integers, got " +
              s.dump().substr(0, 80));
        continue;
      }
      const auto id = s["id"].get<std::uint64_t>();
      const auto ch = s["channelId"].get<std::uint64_t>();
      if (id > 0xFFFFFFFFU) {
        error("subscribe: subscription id " + std::to_string(id) + " does not fit 32 bits");
        continue;
      }
      if (ch == 0 || ch > srv_.channels.size()) {
        error("subscribe: channel " + std::to_string(ch) + " is not advertised (channels 1.." +
              std::to_string(srv_.channels.size()) + ")");
        continue;
      }
      if (subs_.count(static_cast<std::uint32_t>(id)) != 0) {
        error("subscribe: subscription id " + std::to_string(id) + " is already in use");
        continue;
      }
      subs_[static_cast<std::uint32_t>(id)] = static_cast<std::uint32_t>(ch);
      ++srv_.subscribers[ch - 1];
      srv_.log->info("client {} subscribed to {} (subscription {})", peer_,
                     srv_.channels[ch - 1].topic, id);
    }
  }

  void unsubscribe(const json& j) {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) {
      error("unsubscribe: expected \"subscriptionIds\": [N, ...]");
      return;
    }
    for (const auto& s : j["subscriptionIds"]) {
      const auto it = s.is_number_unsigned() && s.get<std::uint64_t>() <= 0xFFFFFFFFU
                          ? subs_.find(s.get<std::uint32_t>())
                          : subs_.end();
      if (it == subs_.end()) {
        status(1, "unsubscribe: " + s.dump().substr(0, 40) + " is not a subscription of yours");
        continue;
      }
      --srv_.subscribers[it->second - 1];
      subs_.erase(it);
    }
  }

  void send_text(std::string text) {
    Frame f;
    f.text = true;
    f.bytes = std::move(text);
    enqueue(std::move(f));
  }

  void enqueue(Frame f) {
    queued_ += f.size();
    queue_.push_back(std::move(f));
    if (!writing_) write_next();
  }

  void write_next() {
    writing_ = true;
    const Frame& f = queue_.front();
    ws_.text(f.text);
    auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_write(ec);
    };
    if (f.payload) {
      const std::array<net::const_buffer, 2> b{net::buffer(f.bytes), net::buffer(*f.payload)};
      ws_.async_write(b, std::move(done));
    } else {
      ws_.async_write(net::buffer(f.bytes), std::move(done));
    }
  }

  void on_write(beast::error_code ec) {
    if (ec) {
      writing_ = false;
      close();
      return;
    }
    const Frame& f = queue_.front();
    queued_ -= f.size();
    if (f.payload) {
      const std::int64_t now = realtime_ns();
      srv_.count([&](ServerStats& s) {
        ++s.frames_sent;
        s.bytes_sent += f.size();
        const std::uint64_t n = srv_.latencies++;
        keep(s.source_to_frame_us, n,
             static_cast<double>(now - static_cast<std::int64_t>(f.source_ns)) / 1e3);
        keep(s.bridge_to_frame_us, n, static_cast<double>(now - f.taken_ns) / 1e3);
      });
    }
    queue_.pop_front();
    if (queue_.empty()) {
      writing_ = false;
    } else {
      write_next();
    }
  }

  /// Ends the client's subscriptions (once).
  void close() {
    if (!open_) return;
    open_ = false;
    for (const auto& [sub, ch] : subs_) --srv_.subscribers[ch - 1];
    subs_.clear();
    srv_.count([](ServerStats& s) { --s.clients_now; });
  }

  websocket::stream<beast::tcp_stream> ws_;
  FoxgloveServer::Impl& srv_;
  beast::flat_buffer in_, msg_;
  http::request<http::string_body> req_;
  std::string peer_;
  bool open_ = false;
  std::map<std::uint32_t, std::uint32_t> subs_;  ///< subscription id -> channel id
  std::deque<Frame> queue_;
  std::size_t queued_ = 0;
  bool writing_ = false;
};

void FoxgloveServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;
    if (!ec) std::make_shared<Session>(std::move(socket), *this)->start();
    accept();
  });
}

FoxgloveServer::FoxgloveServer(ServerOptions options, std::vector<Channel> channels,
                               std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.opt = std::move(options);
  s.channels = std::move(channels);
  s.log = std::move(log);
  for (std::size_t i = 0; i < s.channels.size(); ++i) {
    if (s.channels[i].id != i + 1) {
      throw std::invalid_argument("bridge channel '" + s.channels[i].topic + "': id " +
                                  std::to_string(s.channels[i].id) + ", expected " +
                                  std::to_string(i + 1) + " (ids count from 1, in order)");
    }
  }
  s.subscribers = std::make_unique<std::atomic<int>[]>(s.channels.size());
  json adv = json::array();
  for (const Channel& c : s.channels) {
    adv.push_back({{"id", c.id},
                   {"topic", c.topic},
                   {"encoding", c.encoding},
                   {"schemaName", c.schema_name},
                   {"schema", c.schema},
                   {"schemaEncoding", c.schema_encoding}});
  }
  s.advertise = json{{"op", "advertise"}, {"channels", adv}}.dump();
  s.server_info = json{{"op", "serverInfo"},
                       {"name", s.opt.name},
                       {"capabilities", json::array()},
                       {"supportedEncodings", json::array()},
                       {"metadata", json::object()},
                       {"sessionId", std::to_string(realtime_ns())}}
                      .dump();

  const std::string where = "ws://" + s.opt.address + ":" + std::to_string(s.opt.port);
  beast::error_code ec;
  const auto address = net::ip::make_address(s.opt.address, ec);
  if (ec) {
    throw std::runtime_error("--address '" + s.opt.address +
                             "': not an IP address (expected e.g. 127.0.0.1)");
  }
  const tcp::endpoint ep(address, s.opt.port);
  s.acceptor.open(ep.protocol(), ec);
  if (!ec) s.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(ep, ec);
  if (!ec) s.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error(where + ": cannot listen: " + ec.message() +
                             " (another bridge on that port? choose one with --port)");
  }
  s.accept();
  s.thread = std::thread([this] { impl_->ioc.run(); });
}

FoxgloveServer::~FoxgloveServer() {
  impl_->ioc.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint16_t FoxgloveServer::port() const {
  return impl_->acceptor.local_endpoint().port();
}

bool FoxgloveServer::wanted(std::uint32_t channel) const {
  return channel >= 1 && channel <= impl_->channels.size() &&
         impl_->subscribers[channel - 1].load(std::memory_order_relaxed) > 0;
}

void FoxgloveServer::publish(std::uint32_t channel, std::uint64_t source_ns, std::int64_t taken_ns,
                             std::vector<std::uint8_t> payload) {
  auto p = std::make_shared<const std::vector<std::uint8_t>>(std::move(payload));
  net::post(impl_->ioc, [s = impl_.get(), channel, source_ns, taken_ns, p] {
    auto& list = s->sessions;
    for (auto it = list.begin(); it != list.end();) {
      if (auto session = it->lock()) {
        session->deliver(channel, p, source_ns, taken_ns);
        ++it;
      } else {
        it = list.erase(it);
      }
    }
  });
}

ServerStats FoxgloveServer::stats() const {
  const std::lock_guard lock(impl_->stats_mutex);
  return impl_->stats;
}

}  // namespace wmr::bridge
