#include "flock/tello/tello_driver.hpp"

#include <algorithm>
#include <array>
#include <set>
#include <utility>

namespace flock::tello {

std::expected<TelloDriver, std::string> TelloDriver::create(const TelloDriverConfig& config) {
  if (config.drones.empty()) return std::unexpected(std::string("no drones configured (--drone ID=IP)"));
  const auto local = udp::parse_ipv4(config.local_ip);
  if (!local) return std::unexpected(local.error().message);
  std::map<int, Drone> drones;
  std::set<std::uint32_t> addresses;
  for (const auto& d : config.drones) {
    const auto ip = udp::parse_ipv4(d.ip);
    if (!ip) return std::unexpected(ip.error().message);
    if (!addresses.insert(*ip).second) {
      return std::unexpected("two drones share " + d.ip + ": replies are told apart by source IP");
    }
    if (drones.contains(d.vehicle_id)) return std::unexpected("vehicle " + std::to_string(d.vehicle_id) + " twice");
    Drone drone{TelloLink(config.link), StateDecoder{}, DroneStatus{}};
    drone.status.vehicle_id = d.vehicle_id;
    drone.status.endpoint = udp::Endpoint{*ip, d.port.value_or(config.tello_port)};
    drones.emplace(d.vehicle_id, std::move(drone));
  }
  auto command = udp::UdpSocket::open(udp::Endpoint{*local, config.local_command_port});
  if (!command) return std::unexpected(command.error().message);
  // No SO_REUSEADDR: a second bridge on this host must fail here instead of sharing the state port.
  auto state = udp::UdpSocket::open(udp::Endpoint{*local, config.state_port});
  if (!state) return std::unexpected(state.error().message);
  const RcScale scale{std::clamp(config.link.speed_cm_s, kMinSpeedCmS, kMaxSpeedCmS), config.yaw_full_scale_deg_s};
  return TelloDriver(std::move(*command), std::move(*state), std::move(drones), scale);
}

TelloDriver::TelloDriver(udp::UdpSocket command, udp::UdpSocket state, std::map<int, Drone> drones, RcScale scale)
    : command_(std::move(command)), state_(std::move(state)), drones_(std::move(drones)), scale_(scale),
      buffer_(2048) {}

void TelloDriver::start(double now_s) {
  for (auto& [id, d] : drones_) d.link.start(now_s);
  flush(now_s);
}

bool TelloDriver::request(int vehicle_id, Mission mission, double now_s) {
  bool any = false;
  for (auto& [id, d] : drones_) {
    if (vehicle_id != 0 && id != vehicle_id) continue;
    d.link.request(mission, now_s);
    any = true;
  }
  flush(now_s);
  return any;
}

bool TelloDriver::set_rc(int vehicle_id, const RcCommand& rc, double now_s) {
  const auto it = drones_.find(vehicle_id);
  if (it == drones_.end()) return false;
  it->second.link.set_rc(rc, now_s);
  flush(now_s);
  return true;
}

bool TelloDriver::set_velocity(int vehicle_id, const WorldVelocity& velocity, double yaw_enu_rad, double now_s) {
  return set_rc(vehicle_id, map_world_velocity_to_rc(velocity, yaw_enu_rad, scale_), now_s);
}

TelloDriver::Drone* TelloDriver::find_by_address(std::uint32_t address) {
  for (auto& [id, d] : drones_) {
    if (d.status.endpoint.address == address) return &d;
  }
  return nullptr;
}

std::expected<void, udp::SocketError> TelloDriver::poll(double now_s, int timeout_ms) {
  const std::array<int, 2> fds{command_.fd(), state_.fd()};
  const auto ready = udp::wait_readable(fds, timeout_ms);
  if (!ready) return std::unexpected(ready.error());
  for (std::size_t i = 0; i < 2; ++i) {
    if (!(*ready)[i]) continue;
    udp::UdpSocket& sock = i == 0 ? command_ : state_;
    for (int drained = 0; drained < 256; ++drained) {
      auto got = sock.receive(buffer_, 0);
      if (!got) return std::unexpected(got.error());
      if (!*got) break;
      Drone* d = find_by_address((*got)->from.address);
      if (d == nullptr) {
        ++stats_.foreign_datagrams;
        continue;
      }
      const std::string_view text(reinterpret_cast<const char*>(buffer_.data()), (*got)->bytes);
      if (i == 0) {
        d->status.last_reply_s = now_s;
        d->link.on_reply(text, now_s);
      } else if (auto st = d->state.decode(text)) {
        d->status.last_state = std::move(*st);
        d->status.last_state_s = now_s;
      }
    }
  }
  for (auto& [id, d] : drones_) d.link.tick(now_s);
  flush(now_s);
  return {};
}

void TelloDriver::flush(double /*now_s*/) {
  for (auto& [id, d] : drones_) {
    for (const auto& text : d.link.take_outgoing()) {
      if (!command_.send_to(text, d.status.endpoint)) ++stats_.send_failures;
    }
    for (auto& e : d.link.take_events()) {
      if (e.kind == LinkEventKind::command_error || e.kind == LinkEventKind::command_timeout ||
          e.kind == LinkEventKind::handshake_failed) {
        d.status.last_error = e;
      }
      events_.push_back(DriverEvent{id, std::move(e)});
    }
    d.status.phase = d.link.phase();
    d.status.flight = d.link.flight();
    d.status.command_acknowledged = d.link.command_acknowledged();
    d.status.state_stats = d.state.stats();
  }
}

std::vector<DriverEvent> TelloDriver::take_events() { return std::exchange(events_, {}); }

const DroneStatus* TelloDriver::status(int vehicle_id) const {
  const auto it = drones_.find(vehicle_id);
  return it == drones_.end() ? nullptr : &it->second.status;
}

std::vector<int> TelloDriver::vehicle_ids() const {
  std::vector<int> ids;
  for (const auto& [id, d] : drones_) ids.push_back(id);
  return ids;
}

}  // namespace flock::tello
