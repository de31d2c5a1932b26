#pragma once
// A minimal NatNet server over UDP that emulates Motive for the virtual lab and for tests. It
// answers CONNECT and DISCOVERY with SERVERINFO, REQUEST_MODELDEF with MODELDEF, and records
// KEEPALIVE. Frames go to the multicast group on the data port (multicast mode) or to every
// client whose CONNECT or KEEPALIVE is younger than client_timeout_s (unicast mode). Time is an
// argument; poll() blocks for at most its timeout.

#include "flock/natnet/encoder.hpp"
#include "flock/natnet/messages.hpp"
#include "flock/udp/udp_socket.hpp"

#include <expected>
#include <map>
#include <string>
#include <vector>

namespace flock::natnet {

struct NatNetServerConfig {
  std::string local_ip = "127.0.0.1";
  std::uint16_t command_port = kDefaultCommandPort;  ///< 0: any (read it back with command_endpoint())
  std::uint16_t data_port = kDefaultDataPort;
  std::string multicast_group = std::string(kDefaultMulticastGroup);
  bool unicast = false;
  Version version{4, 1, 0, 0};
  std::string app_name = "flock-sim";
  double client_timeout_s = 5.0;
  std::vector<RigidBodyDescription> rigid_bodies;  ///< for MODELDEF
};

class NatNetServer {
 public:
  [[nodiscard]] static std::expected<NatNetServer, std::string> create(const NatNetServerConfig& config);

  /// Answers pending commands for up to timeout_ms.
  [[nodiscard]] std::expected<void, udp::SocketError> poll(double now_s, int timeout_ms);
  /// Encodes and sends one frame with the configured version.
  [[nodiscard]] std::expected<void, std::string> send_frame(const FrameOfData& frame, double now_s);

  [[nodiscard]] std::size_t client_count(double now_s) const;
  [[nodiscard]] udp::Endpoint command_endpoint() const { return command_.local_endpoint(); }
  [[nodiscard]] const NatNetServerConfig& config() const { return config_; }

 private:
  NatNetServer(NatNetServerConfig config, udp::UdpSocket command, udp::UdpSocket data, udp::Endpoint group);

  NatNetServerConfig config_;
  udp::UdpSocket command_;
  udp::UdpSocket data_;
  udp::Endpoint group_;
  std::map<std::pair<std::uint32_t, std::uint16_t>, double> clients_;  ///< endpoint -> last heard
  std::vector<std::byte> buffer_;
};

}  // namespace flock::natnet
