#include "ws_server.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <mutex>
#include <thread>

namespace flock_ws {
namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using Json = nlohmann::json;

constexpr const char* kFoxglove = "foxglove.websocket.v1";
// Foxglove channels: the scene, the metrics, the vehicle table.
constexpr int kSceneChannel = 1, kMetricsChannel = 2, kVehiclesChannel = 3;

struct Client {
  bool foxglove = false;
  std::map<std::uint32_t, int> subscriptions;  ///< subscription id -> channel id
  std::string pending;                         ///< the newest plain frame not yet sent
  std::map<std::uint32_t, std::string> pending_fox;  ///< per subscription: the newest message
};

Json advertise() {
  auto channel = [](int id, const char* topic, const char* schema_name, Json schema) {
    return Json{{"id", id}, {"topic", topic}, {"encoding", "json"}, {"schemaName", schema_name},
                {"schema", schema.dump()}};
  };
  const Json object{{"type", "object"}};
  return {{"op", "advertise"},
          {"channels", Json::array({channel(kSceneChannel, "/flock/scene", "foxglove.SceneUpdate", object),
                                    channel(kMetricsChannel, "/flock/metrics", "flock.SwarmMetrics", object),
                                    channel(kVehiclesChannel, "/flock/vehicles", "flock.Vehicles", object)})}};
}

/// Foxglove's messageData: opcode 0x01, subscription id (u32 LE), timestamp ns (u64 LE), payload.
std::string message_data(std::uint32_t subscription, std::uint64_t stamp_ns, const std::string& payload) {
  std::string out(1 + 4 + 8, '\0');
  out[0] = '\x01';
  for (int i = 0; i < 4; ++i) out[1 + i] = static_cast<char>((subscription >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) out[5 + i] = static_cast<char>((stamp_ns >> (8 * i)) & 0xff);
  return out + payload;
}

}  // namespace

struct Server::Impl {
  Options options;
  WsServer server;
  std::thread thread;
  mutable std::mutex mutex;  // clients and stats (handlers run on the server thread)
  std::map<Hdl, Client, std::owner_less<Hdl>> clients;
  Stats stats;

  void on_http(Hdl hdl) {
    auto con = server.get_con_from_hdl(hdl);
    const std::string resource = con->get_resource();
    if (resource == "/" || resource == "/index.html") {
      con->set_status(websocketpp::http::status_code::ok);
      con->append_header("Content-Type", "text/html; charset=utf-8");
      con->append_header("Cache-Control", "no-store");
      con->set_body(options.page_html);
    } else {
      con->set_status(websocketpp::http::status_code::not_found);
      con->set_body("not found: " + resource + "\n");
    }
  }

  bool on_validate(Hdl hdl) {
    auto con = server.get_con_from_hdl(hdl);
    const auto& wanted = con->get_requested_subprotocols();
    if (std::find(wanted.begin(), wanted.end(), kFoxglove) != wanted.end()) con->select_subprotocol(kFoxglove);
    return true;
  }

  void on_open(Hdl hdl) {
    auto con = server.get_con_from_hdl(hdl);
    const bool fox = con->get_subprotocol() == kFoxglove;
    {
      std::lock_guard<std::mutex> lock(mutex);
      clients[hdl].foxglove = fox;
      ++stats.clients;
      if (fox) ++stats.foxglove_clients;
    }
    websocketpp::lib::error_code ec;
    if (fox) {
      const Json info{{"op", "serverInfo"},
                      {"name", "flock-view"},
                      {"capabilities", Json::array()},
                      {"supportedEncodings", Json::array({"json"})},
                      {"metadata", Json::object()}};
      server.send(hdl, info.dump(), websocketpp::frame::opcode::text, ec);
      if (!ec) server.send(hdl, advertise().dump(), websocketpp::frame::opcode::text, ec);
    } else {
      server.send(hdl, options.hello_json, websocketpp::frame::opcode::text, ec);
    }
  }

  void on_close(Hdl hdl) {
    std::lock_guard<std::mutex> lock(mutex);
    clients.erase(hdl);
  }

  void on_message(Hdl hdl, WsServer::message_ptr msg) {
    // Plain clients have nothing to say (read-only); Foxglove clients subscribe and unsubscribe.
    Json j = Json::parse(msg->get_payload(), nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) return;
    std::lock_guard<std::mutex> lock(mutex);
    auto it = clients.find(hdl);
    if (it == clients.end() || !it->second.foxglove) return;
    const std::string op = j["op"].get<std::string>();
    if (op == "subscribe" && j["subscriptions"].is_array()) {
      for (const auto& s : j["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId")) continue;
        const Json& id = s.at("id");
        const Json& channel_id = s.at("channelId");
        if (!id.is_number_unsigned() || id.get<std::uint64_t>() > 0xffffffffu || !channel_id.is_number_integer()) continue;
        const auto channel = channel_id.get<std::int64_t>();
        if (channel < kSceneChannel || channel > kVehiclesChannel) continue;
        it->second.subscriptions[id.get<std::uint32_t>()] = static_cast<int>(channel);
      }
    } else if (op == "unsubscribe" && j["subscriptionIds"].is_array()) {
      for (const auto& id : j["subscriptionIds"]) {
        if (!id.is_number_unsigned() || id.get<std::uint64_t>() > 0xffffffffu) continue;
        it->second.subscriptions.erase(id.get<std::uint32_t>());
        it->second.pending_fox.erase(id.get<std::uint32_t>());
      }
    }
  }

  /// On the server thread: queue the newest frame per client, then send what each socket can take.
  void deliver(const Update& u) {
    const std::string& frame = u.frame;
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& [hdl, c] : clients) {
      websocketpp::lib::error_code ec;
      auto con = server.get_con_from_hdl(hdl, ec);
      if (ec || !con) continue;
      if (!c.foxglove) {
        if (!c.pending.empty()) ++stats.frames_dropped;  // an older frame still waiting: the newest replaces it
        c.pending = frame;
      } else {
        for (const auto& [sub, channel] : c.subscriptions) {
          const std::string& payload = channel == kSceneChannel ? u.scene : channel == kMetricsChannel ? u.metrics : u.vehicles;
          if (c.pending_fox.count(sub) != 0) ++stats.frames_dropped;
          c.pending_fox[sub] = message_data(sub, u.stamp_ns, payload);
        }
      }
      if (con->get_buffered_amount() > options.max_buffered_bytes) continue;
      if (!c.pending.empty()) {
        server.send(hdl, c.pending, websocketpp::frame::opcode::text, ec);
        if (!ec) ++stats.frames_sent;
        c.pending.clear();
      }
      for (auto& [sub, bytes] : c.pending_fox) {
        server.send(hdl, bytes, websocketpp::frame::opcode::binary, ec);
        if (!ec) ++stats.frames_sent;
      }
      c.pending_fox.clear();
    }
  }
};

std::unique_ptr<Server> Server::start(Options options, std::string& error) {
  auto impl = std::make_unique<Impl>();
  impl->options = std::move(options);
  Impl* raw = impl.get();
  auto& s = impl->server;
  s.clear_access_channels(websocketpp::log::alevel::all);
  s.clear_error_channels(websocketpp::log::elevel::all);
  websocketpp::lib::error_code ec;
  s.init_asio(ec);
  if (ec) return error = "websocket server: " + ec.message(), nullptr;
  s.set_reuse_addr(true);
  // The kernel holds no more for a client than the server does (--client-buffer-kib): a slow
  // client then gets the newest frame, not a backlog of old ones queued in its socket.
  // (After accept: the socket of socket_init is not open yet.)
  s.set_tcp_post_init_handler([raw](Hdl h) {
    websocketpp::lib::error_code ec;
    auto con = raw->server.get_con_from_hdl(h, ec);
    if (ec || !con) return;
    asio::error_code e;
    auto& socket = con->get_raw_socket();
    socket.set_option(asio::socket_base::send_buffer_size(static_cast<int>(raw->options.max_buffered_bytes)), e);
    socket.set_option(asio::ip::tcp::no_delay(true), e);
  });
  s.set_http_handler([raw](Hdl h) { raw->on_http(h); });
  s.set_validate_handler([raw](Hdl h) { return raw->on_validate(h); });
  s.set_open_handler([raw](Hdl h) { raw->on_open(h); });
  s.set_close_handler([raw](Hdl h) { raw->on_close(h); });
  s.set_fail_handler([raw](Hdl h) { raw->on_close(h); });
  s.set_message_handler([raw](Hdl h, WsServer::message_ptr m) {
    try {
      raw->on_message(h, std::move(m));
    } catch (const std::exception&) {
      // A client's malformed message: ignored (an exception here would end the server thread).
    }
  });
  asio::error_code aec;
  const auto address = asio::ip::make_address(raw->options.bind_address, aec);
  if (aec) return error = "--bind '" + raw->options.bind_address + "' is not an IP address: " + aec.message(), nullptr;
  s.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(raw->options.port)), ec);
  if (ec) {
    error = "cannot listen on " + raw->options.bind_address + ":" + std::to_string(raw->options.port) + ": " + ec.message();
    return nullptr;
  }
  s.start_accept(ec);
  if (ec) return error = "websocket server: " + ec.message(), nullptr;
  impl->thread = std::thread([raw] { raw->server.run(); });
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Server::~Server() {
  websocketpp::lib::error_code ec;
  impl_->server.stop_listening(ec);
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

void Server::publish(Update update) {
  auto u = std::make_shared<Update>(std::move(update));
  impl_->server.get_io_service().post([raw = impl_.get(), u] { raw->deliver(*u); });
}

Stats Server::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stats;
}

}  // namespace flock_ws
