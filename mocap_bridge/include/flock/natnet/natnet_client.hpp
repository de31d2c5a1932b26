#pragma once
// NatNet client over UDP (protocols.md B, "Transport"). Owns a command socket (CONNECT,
// KEEPALIVE, SERVERINFO replies; in unicast mode also the frames) and, in multicast mode, a
// data socket joined to the multicast group. It keeps sending CONNECT until a SERVERINFO
// arrives (that fixes the stream version unless an override is set), sends KEEPALIVE
// periodically in unicast mode, drops datagrams not from the server and hands back decoded
// frames. Time is an argument; it blocks only inside poll() for at most the given timeout.

#include "flock/natnet/parser.hpp"
#include "flock/udp/udp_socket.hpp"

#include <expected>
#include <optional>
#include <string>
#include <vector>

namespace flock::natnet {

struct NatNetClientConfig {
  std::string server_ip = "127.0.0.1";
  std::string local_ip = "0.0.0.0";  ///< interface for sockets and the multicast join
  std::string multicast_group = std::string(kDefaultMulticastGroup);
  std::uint16_t command_port = kDefaultCommandPort;
  std::uint16_t data_port = kDefaultDataPort;
  bool unicast = false;
  double connect_retry_s = 1.0;      ///< CONNECT again while no SERVERINFO has arrived
  double keepalive_period_s = 1.0;   ///< unicast only
  std::optional<Version> version_override;
  std::string client_name = "flock-mocap-bridge";
};

struct ClientStats {
  std::uint64_t datagrams = 0;
  std::uint64_t foreign_datagrams = 0;  ///< not from the server's address: dropped
  udp::Endpoint last_foreign_source;
  std::uint64_t oversized_datagrams = 0;
  std::uint64_t connects_sent = 0;
  std::uint64_t keepalives_sent = 0;
};

struct PollResult {
  std::vector<FrameOfData> frames;
  std::optional<ServerInfo> server_info;
  std::vector<ParseError> rejects;
};

class NatNetClient {
 public:
  [[nodiscard]] static std::expected<NatNetClient, udp::SocketError> create(const NatNetClientConfig& config);

  /// Sends what is due (CONNECT / KEEPALIVE) and receives for up to timeout_ms.
  [[nodiscard]] std::expected<PollResult, udp::SocketError> poll(double now_s, int timeout_ms);

  [[nodiscard]] const Decoder& decoder() const { return decoder_; }
  [[nodiscard]] const ClientStats& stats() const { return stats_; }
  [[nodiscard]] const std::optional<ServerInfo>& server_info() const { return server_info_; }
  [[nodiscard]] udp::Endpoint command_endpoint() const { return command_.local_endpoint(); }

 private:
  NatNetClient(NatNetClientConfig config, udp::Endpoint server, udp::UdpSocket command,
               std::optional<udp::UdpSocket> data);
  void handle(std::span<const std::byte> datagram, const udp::Received& from, PollResult& out);
  [[nodiscard]] std::expected<void, udp::SocketError> send_due(double now_s);

  NatNetClientConfig config_;
  udp::Endpoint server_;
  udp::UdpSocket command_;
  std::optional<udp::UdpSocket> data_;
  Decoder decoder_;
  ClientStats stats_;
  std::optional<ServerInfo> server_info_;
  std::optional<double> last_connect_s_;
  std::optional<double> last_keepalive_s_;
  std::vector<std::byte> buffer_;
};

}  // namespace flock::natnet
