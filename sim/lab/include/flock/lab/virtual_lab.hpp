#pragma once
// VirtualLab: the hardware side of the flight path, for `flock-sim --emulate-lab`. It stands in
// for Motive (a NatNetServer streaming one rigid body per vehicle, rigid-body id = vehicle id,
// converted from ENU to the configured up axis) and for the drones (one TelloEmulatorEndpoint per
// vehicle at tello_base_ip + id, all on the same port). The simulator calls publish_poses() and
// poll() every step and flies each vehicle with commanded_velocity(). The real bridges connect to
// it with the flags bridge_flags() prints. Time is an argument; no threads.

#include "flock/natnet/natnet_server.hpp"
#include "flock/tello/tello_emulator_endpoint.hpp"

#include <expected>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace flock::lab {

struct VirtualLabConfig {
  std::vector<int> vehicle_ids;            ///< 1..254
  natnet::NatNetServerConfig natnet;       ///< version, unicast/multicast, ports
  natnet::UpAxis up_axis = natnet::UpAxis::y;
  std::string tello_base_ip = "127.0.1.0";  ///< vehicle N is at base + N (127.0.1.N)
  std::uint16_t tello_port = 8889;
  std::uint16_t state_port = 8890;          ///< where the emulated drones send their state
  tello::TelloEmulatorParams tello;
};

struct LabVehiclePose {
  int vehicle_id = 0;
  natnet::Vec3d position_enu_m;
  natnet::Quatd orientation_enu;
  bool tracked = true;  ///< false: streamed with the tracking-valid bit clear
};

class VirtualLab {
 public:
  [[nodiscard]] static std::expected<VirtualLab, std::string> create(const VirtualLabConfig& config);

  /// One NatNet frame holding every vehicle, stamped frame_time_s (default now_s); the frame
  /// number advances by one.
  [[nodiscard]] std::expected<void, std::string> publish_poses(const std::vector<LabVehiclePose>& poses,
                                                               double now_s,
                                                               std::optional<double> frame_time_s = std::nullopt);
  /// Fault emulation: a frame lost on the way (the frame number advances, nothing is sent).
  void skip_frame() { ++frame_number_; }
  /// Fault emulation: a hung Motive re-sending its last frame (same number, time and poses).
  [[nodiscard]] std::expected<void, std::string> resend_last_frame(double now_s);
  /// Serves NatNet commands and every Tello endpoint; waits at most timeout_ms in total.
  [[nodiscard]] std::expected<void, std::string> poll(double now_s, int timeout_ms);

  /// The velocity the vehicle's Tello is commanded to fly (zero unless flying); nullopt for an
  /// unknown vehicle.
  [[nodiscard]] std::optional<tello::WorldVelocity> commanded_velocity(int vehicle_id, double yaw_enu_rad) const;
  [[nodiscard]] std::optional<tello::EmulatedFlight> flight(int vehicle_id) const;
  /// The vehicle's emulated Tello (rc in force, last command time, counters); nullptr if unknown.
  [[nodiscard]] const tello::TelloEmulatorEndpoint* drone(int vehicle_id) const;
  void set_state(int vehicle_id, const tello::TelloState& state);
  [[nodiscard]] std::string tello_ip(int vehicle_id) const;
  [[nodiscard]] udp::Endpoint natnet_command_endpoint() const { return server_.command_endpoint(); }
  /// Flags for flock-mocap-bridge and flock-tello-bridge that match this lab.
  [[nodiscard]] std::string bridge_flags() const;

 private:
  VirtualLab(VirtualLabConfig config, natnet::NatNetServer server, std::map<int, tello::TelloEmulatorEndpoint> drones);

  VirtualLabConfig config_;
  natnet::NatNetServer server_;
  std::map<int, tello::TelloEmulatorEndpoint> drones_;
  std::int32_t frame_number_ = 0;
  std::optional<natnet::FrameOfData> last_frame_;
};

}  // namespace flock::lab
