#pragma once
// flock-view's network side: one HTTP page and WebSocket clients on one port (websocketpp on
// standalone Asio, Debian's libwebsocketpp-dev). A client that asks for the subprotocol
// foxglove.websocket.v1 speaks Foxglove's protocol (serverInfo, advertise, subscribe,
// unsubscribe, binary messageData frames with JSON payloads); any other gets the page's own JSON
// frames. Read-only: nothing a client sends reaches the swarm. Under load a client gets the
// newest frame when its socket drains; frames that piled up meanwhile are dropped, oldest first.
//
// Its own namespace, and standard types only: Asio includes <fcntl.h>, whose `struct flock`
// cannot share a translation unit with namespace flock; and websocketpp 0.8 builds as C++17 only.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace flock_ws {

struct Options {
  std::string bind_address = "127.0.0.1";
  int port = 8765;
  std::string page_html;   ///< served at / and /index.html
  std::string hello_json;  ///< sent to every plain client first
  std::size_t max_buffered_bytes = 256 * 1024;  ///< above this a client's newest frame waits
};

/// One update, already encoded: the page's frame and the Foxglove channels' payloads.
struct Update {
  std::string frame, scene, metrics, vehicles;
  std::uint64_t stamp_ns = 0;
};

struct Stats {
  std::uint64_t clients = 0, foxglove_clients = 0, frames_sent = 0, frames_dropped = 0;
};

class Server {
 public:
  /// Binds and serves on a thread of its own; nullptr with `error` naming the address and why.
  static std::unique_ptr<Server> start(Options options, std::string& error);
  ~Server();
  /// Hands the update to every client (thread-safe; returns at once).
  void publish(Update update);
  Stats stats() const;

  struct Impl;

 private:
  explicit Server(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace flock_ws
