#pragma once
// TelloDriver: several Tellos from one process over two UDP sockets. Commands leave one socket
// (bound to local_ip, any port) to each drone's ip:port; replies come back to it and are matched
// to a drone by source IP. The state stream arrives on a second socket bound to state_port and
// is demultiplexed the same way. Datagrams from unknown addresses are counted and dropped.
// Each drone has its own TelloLink; time is an argument of every call.

#include "flock/tello/drone_map.hpp"
#include "flock/tello/rc_mapping.hpp"
#include "flock/tello/state.hpp"
#include "flock/tello/tello_link.hpp"
#include "flock/udp/udp_socket.hpp"

#include <cstdint>
#include <expected>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace flock::tello {

struct TelloDriverConfig {
  std::vector<DroneAddress> drones;
  std::uint16_t tello_port = 8889;  ///< drones' command port (per-drone override in DroneAddress)
  std::uint16_t state_port = 8890;  ///< local port the state stream arrives on
  std::string local_ip = "0.0.0.0";
  std::uint16_t local_command_port = 0;  ///< 0: any
  TelloLinkParams link;
  double yaw_full_scale_deg_s = 100.0;
};

struct DroneStatus {
  int vehicle_id = 0;
  udp::Endpoint endpoint;
  LinkPhase phase = LinkPhase::failed;
  FlightState flight = FlightState::unknown;
  bool command_acknowledged = false;  ///< TelloLink::command_acknowledged: in SDK mode, heeds rc
  std::optional<TelloState> last_state;
  std::optional<double> last_state_s;
  std::optional<double> last_reply_s;
  StateStats state_stats;
  std::optional<LinkEvent> last_error;  ///< the last command_error / command_timeout
};

struct DriverEvent {
  int vehicle_id = 0;
  LinkEvent event;
};

struct DriverStats {
  std::uint64_t foreign_datagrams = 0;
  std::uint64_t send_failures = 0;
};

class TelloDriver {
 public:
  [[nodiscard]] static std::expected<TelloDriver, std::string> create(const TelloDriverConfig& config);

  void start(double now_s);
  /// vehicle_id 0 addresses every drone. Unknown ids are ignored (returns false).
  bool request(int vehicle_id, Mission mission, double now_s);
  /// World ENU velocity and the drone's ENU yaw (from mocap) -> rc with the configured speed.
  bool set_velocity(int vehicle_id, const WorldVelocity& velocity, double yaw_enu_rad, double now_s);
  bool set_rc(int vehicle_id, const RcCommand& rc, double now_s);

  /// Receives for up to timeout_ms, feeds replies and state to the drones, ticks every link and
  /// sends what they queued.
  [[nodiscard]] std::expected<void, udp::SocketError> poll(double now_s, int timeout_ms);

  [[nodiscard]] std::vector<DriverEvent> take_events();
  [[nodiscard]] const DroneStatus* status(int vehicle_id) const;
  [[nodiscard]] std::vector<int> vehicle_ids() const;
  [[nodiscard]] const DriverStats& stats() const { return stats_; }
  [[nodiscard]] udp::Endpoint command_endpoint() const { return command_.local_endpoint(); }
  [[nodiscard]] udp::Endpoint state_endpoint() const { return state_.local_endpoint(); }
  [[nodiscard]] RcScale rc_scale() const { return scale_; }

 private:
  struct Drone {
    TelloLink link;
    StateDecoder state;
    DroneStatus status;
  };
  TelloDriver(udp::UdpSocket command, udp::UdpSocket state, std::map<int, Drone> drones, RcScale scale);
  Drone* find_by_address(std::uint32_t address);
  void flush(double now_s);

  udp::UdpSocket command_;
  udp::UdpSocket state_;
  std::map<int, Drone> drones_;
  RcScale scale_;
  std::vector<DriverEvent> events_;
  DriverStats stats_;
  std::vector<std::byte> buffer_;
};

}  // namespace flock::tello
