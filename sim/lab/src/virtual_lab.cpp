#include "flock/lab/virtual_lab.hpp"

#include "flock/udp/udp_socket.hpp"

namespace flock::lab {

std::expected<VirtualLab, std::string> VirtualLab::create(const VirtualLabConfig& config) {
  const auto base = udp::parse_ipv4(config.tello_base_ip);
  if (!base) return std::unexpected(base.error().message);
  auto server = natnet::NatNetServer::create(config.natnet);
  if (!server) return std::unexpected("NatNet server: " + server.error());
  std::map<int, tello::TelloEmulatorEndpoint> drones;
  for (const int id : config.vehicle_ids) {
    if (id < 1 || id > 254) return std::unexpected("vehicle id " + std::to_string(id) + " is outside 1..254");
    tello::TelloEmulatorEndpointConfig ec;
    ec.ip = udp::format_ipv4(*base + static_cast<std::uint32_t>(id));
    ec.port = config.tello_port;
    ec.state_port = config.state_port;
    ec.emulator = config.tello;
    auto endpoint = tello::TelloEmulatorEndpoint::create(ec);
    if (!endpoint) return std::unexpected("Tello " + std::to_string(id) + ": " + endpoint.error());
    drones.emplace(id, std::move(*endpoint));
  }
  return VirtualLab(config, std::move(*server), std::move(drones));
}

VirtualLab::VirtualLab(VirtualLabConfig config, natnet::NatNetServer server,
                       std::map<int, tello::TelloEmulatorEndpoint> drones)
    : config_(std::move(config)), server_(std::move(server)), drones_(std::move(drones)) {}

std::expected<void, std::string> VirtualLab::publish_poses(const std::vector<LabVehiclePose>& poses, double now_s,
                                                          std::optional<double> frame_time_s) {
  natnet::FrameOfData frame;
  frame.frame_number = ++frame_number_;
  frame.timestamp_s = frame_time_s.value_or(now_s);
  for (const auto& p : poses) {
    natnet::RigidBody rb;
    rb.id = p.vehicle_id;
    rb.position_m = natnet::position_from_enu(p.position_enu_m, config_.up_axis);
    rb.orientation = natnet::orientation_from_enu(p.orientation_enu, config_.up_axis);
    rb.tracking_valid = p.tracked;
    frame.rigid_bodies.push_back(rb);
  }
  last_frame_ = frame;
  return server_.send_frame(frame, now_s);
}

std::expected<void, std::string> VirtualLab::resend_last_frame(double now_s) {
  if (!last_frame_) return {};
  return server_.send_frame(*last_frame_, now_s);
}

std::expected<void, std::string> VirtualLab::poll(double now_s, int timeout_ms) {
  if (auto ok = server_.poll(now_s, timeout_ms); !ok) return std::unexpected(ok.error().message);
  for (auto& [id, drone] : drones_) {
    if (auto ok = drone.poll(now_s, 0); !ok) return std::unexpected(ok.error().message);
  }
  return {};
}

std::optional<tello::WorldVelocity> VirtualLab::commanded_velocity(int vehicle_id, double yaw_enu_rad) const {
  const auto it = drones_.find(vehicle_id);
  if (it == drones_.end()) return std::nullopt;
  return it->second.emulator().world_velocity(yaw_enu_rad);
}

std::optional<tello::EmulatedFlight> VirtualLab::flight(int vehicle_id) const {
  const auto it = drones_.find(vehicle_id);
  if (it == drones_.end()) return std::nullopt;
  return it->second.emulator().flight();
}

const tello::TelloEmulatorEndpoint* VirtualLab::drone(int vehicle_id) const {
  const auto it = drones_.find(vehicle_id);
  return it == drones_.end() ? nullptr : &it->second;
}

void VirtualLab::set_state(int vehicle_id, const tello::TelloState& state) {
  if (const auto it = drones_.find(vehicle_id); it != drones_.end()) it->second.set_state(state);
}

std::string VirtualLab::tello_ip(int vehicle_id) const {
  const auto it = drones_.find(vehicle_id);
  return it == drones_.end() ? std::string() : udp::format_ipv4(it->second.endpoint().address);
}

std::string VirtualLab::bridge_flags() const {
  const auto& n = config_.natnet;
  std::string mocap = "flock-mocap-bridge --server-ip " + n.local_ip + " --local-ip " + n.local_ip +
                      " --command-port " + std::to_string(server_.command_endpoint().port) + " --data-port " +
                      std::to_string(n.data_port) + " --multicast-group " + n.multicast_group +
                      (n.unicast ? " --unicast" : "") + " --up-axis " + (config_.up_axis == natnet::UpAxis::y ? "y" : "z");
  std::string tello = "flock-tello-bridge --tello-port " + std::to_string(config_.tello_port) + " --state-port " +
                      std::to_string(config_.state_port);
  for (const auto& [id, drone] : drones_) {
    mocap += " --body " + std::to_string(id) + ":" + std::to_string(id);
    tello += " --drone " + std::to_string(id) + "=" + tello_ip(id);
  }
  return mocap + "\n" + tello;
}

}  // namespace flock::lab
