#pragma once
// One emulated Tello on UDP: a TelloEmulator behind a socket bound to ip:port (e.g. 127.0.0.2:8889
// in the virtual lab, one loopback address per vehicle). Replies go back to the sender; once SDK
// mode is on, the state string goes to the sender's IP on state_port every state_period_s.
// Time is an argument; poll() blocks for at most its timeout.

#include "flock/tello/tello_emulator.hpp"
#include "flock/udp/udp_socket.hpp"

#include <expected>
#include <optional>
#include <string>
#include <vector>

namespace flock::tello {

struct TelloEmulatorEndpointConfig {
  std::string ip = "127.0.0.2";
  std::uint16_t port = 8889;
  std::uint16_t state_port = 8890;
  double state_period_s = 0.1;
  TelloEmulatorParams emulator;
};

class TelloEmulatorEndpoint {
 public:
  [[nodiscard]] static std::expected<TelloEmulatorEndpoint, std::string> create(const TelloEmulatorEndpointConfig& c);

  [[nodiscard]] std::expected<void, udp::SocketError> poll(double now_s, int timeout_ms);
  /// The state sent from now on (height, attitude, battery from the simulated vehicle).
  void set_state(const TelloState& state) { state_ = state; }

  [[nodiscard]] const TelloEmulator& emulator() const { return emulator_; }
  [[nodiscard]] udp::Endpoint endpoint() const { return sock_.local_endpoint(); }
  [[nodiscard]] std::size_t commands_received() const { return commands_; }

 private:
  TelloEmulatorEndpoint(TelloEmulatorEndpointConfig config, udp::UdpSocket sock);

  TelloEmulatorEndpointConfig config_;
  udp::UdpSocket sock_;
  TelloEmulator emulator_;
  TelloState state_;
  std::optional<udp::Endpoint> commander_;
  std::vector<std::pair<EmulatorReply, udp::Endpoint>> due_;
  std::optional<double> last_state_s_;
  std::size_t commands_ = 0;
  std::vector<std::byte> buffer_;
};

}  // namespace flock::tello
