#include "lab_node.hpp"

#include "flock/common/app/clock.hpp"
#include "flock/common/number_parse.hpp"

#include <flock/common/flight_setup.hpp>
#include <flock/natnet/frame_conversion.hpp>
#include <flock/udp/udp_socket.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

namespace flock::simnode {
namespace {

using app::mono_now_s;

double wall_s() { return static_cast<double>(app::wall_now_ns()) * 1e-9; }

std::string_view flight_name(tello::EmulatedFlight f) {
  switch (f) {
    case tello::EmulatedFlight::landed: return "landed";
    case tello::EmulatedFlight::taking_off: return "taking-off";
    case tello::EmulatedFlight::flying: return "flying";
    case tello::EmulatedFlight::landing: return "landing";
    case tello::EmulatedFlight::motors_off: return "motors-off";
  }
  return "?";
}

std::expected<void, std::string> require_loopback(const std::string& what, const std::string& ip) {
  const auto a = udp::parse_ipv4(ip);
  if (!a) return std::unexpected(what + " '" + ip + "': " + a.error().message);
  if ((*a >> 24) != 127U) return std::unexpected(what + " '" + ip + "' is not a loopback address (127.0.0.0/8)");
  return {};
}

natnet::Quatd yaw_quaternion(double yaw_rad) {
  return natnet::Quatd{0.0, 0.0, std::sin(yaw_rad / 2.0), std::cos(yaw_rad / 2.0)};
}

}  // namespace

void add_lab_options(CLI::App& app, LabOptions& lab) {
  app.add_flag("--emulate-lab", lab.enabled,
               "Virtual lab: stream poses as NatNet and fly on emulated Tellos (no DDS; run both bridges)");
  app.add_option("--lab-natnet-ip", lab.natnet_ip, "Emulated Motive address (loopback)")->capture_default_str();
  app.add_option("--lab-command-port", lab.natnet_command_port, "Emulated Motive command port")->capture_default_str();
  app.add_option("--lab-data-port", lab.natnet_data_port, "Emulated Motive data port (multicast)")->capture_default_str();
  app.add_option("--lab-multicast-group", lab.multicast_group, "NatNet multicast group")->capture_default_str();
  app.add_flag("--lab-unicast", lab.unicast, "Stream frames by unicast to connected clients");
  app.add_option("--lab-natnet-version", lab.natnet_version, "NatNet version streamed (2.x..4.x)")->capture_default_str();
  app.add_option("--lab-up-axis", lab.up_axis, "Up axis of the emulated Motive: y or z")->capture_default_str();
  app.add_option("--lab-natnet-rate-hz", lab.natnet_rate_hz, "NatNet frame rate")->capture_default_str();
  app.add_option("--lab-tello-base-ip", lab.tello_base_ip, "Vehicle N's Tello is at this address + N (loopback)")
      ->capture_default_str();
  app.add_option("--lab-tello-port", lab.tello_port, "Tello command port of every emulated drone")->capture_default_str();
  app.add_option("--lab-state-port", lab.state_port, "Port the emulated drones send their state to")
      ->capture_default_str();
  app.add_option("--lab-takeoff-s", lab.takeoff_s, "Emulated takeoff duration")->capture_default_str();
  app.add_option("--lab-land-s", lab.land_s, "Emulated landing duration")->capture_default_str();
  app.add_option("--lab-yaw-step-deg", lab.yaw_step_deg, "Vehicle N faces (N-1)*STEP degrees (ENU)")
      ->capture_default_str();
  app.add_option("--lab-stop-natnet-after-s", lab.stop_natnet_after_s,
                 "Fault injection: stop the NatNet stream this long after every vehicle flies");
  app.add_option("--lab-pose-noise-m", lab.pose_noise_m, "White noise on each streamed position axis (1 sigma)")
      ->capture_default_str();
  app.add_option("--lab-drop-frames", lab.drop_frames, "Fraction of NatNet frames lost at random, [0, 1)")
      ->capture_default_str();
  app.add_option("--lab-jitter-s", lab.jitter_s, "Each NatNet frame leaves up to this late (stamped on time)")
      ->capture_default_str();
  app.add_option("--lab-freeze-pose", lab.freeze_pose,
                 "Fault injection ID@T: T s after every vehicle flies, ID's pose freezes (0: Motive re-sends its last frame)");
  app.add_option("--lab-jump-pose", lab.jump_pose,
                 "Fault injection ID@T: T s after every vehicle flies, ID's pose jumps --lab-jump-pose-m east");
  app.add_option("--lab-jump-pose-m", lab.jump_pose_m, "Size of the pose jump")->capture_default_str();
  app.add_option("--lab-jump-pose-s", lab.jump_pose_s, "How long the pose jump lasts (<= 0: for good)")
      ->capture_default_str();
  app.add_option("--lab-mark-file", lab.mark_file,
                 "Test hook: once this file exists, record when each vehicle hovers and how far it drifted");
}

std::expected<FaultAt, std::string> parse_fault_at(std::string_view flag, const std::string& text) {
  const auto at = text.find('@');
  const auto where = std::string(flag) + " '" + text + "': ";
  if (at == std::string::npos) return std::unexpected(where + "expected ID@SECONDS");
  auto id = parse::integer_in(std::string_view(text).substr(0, at), "ID", 0, 254);
  if (!id) return std::unexpected(where + id.error());
  auto t_s = parse::double_in(std::string_view(text).substr(at + 1), "SECONDS", 0.0, 1e6);
  if (!t_s) return std::unexpected(where + t_s.error());
  return FaultAt{static_cast<int>(*id), *t_s};
}

LabNode::LabNode(const config::Preset& preset, LabOptions options, double physics_period_s, std::string status_file,
                 lab::VirtualLab lab)
    : preset_(preset),
      options_(std::move(options)),
      physics_period_s_(physics_period_s),
      log_(app::make_logger("sim")),
      status_(std::move(status_file)),
      lab_(std::move(lab)) {}

std::expected<std::unique_ptr<LabNode>, std::string> LabNode::create(const config::Preset& preset, int vehicles,
                                                                     unsigned seed, double physics_period_s,
                                                                     std::string status_file, LabOptions o) {
  if (vehicles < 1 || vehicles > 254) return std::unexpected(std::string("--vehicles must be within 1..254"));
  if (!(o.natnet_rate_hz > 0.0 && o.natnet_rate_hz <= 1000.0)) {
    return std::unexpected(std::string("--lab-natnet-rate-hz must be within (0, 1000]"));
  }
  if (!(o.takeoff_s > 0.0 && o.land_s > 0.0)) return std::unexpected(std::string("takeoff and land times must be > 0"));
  if (!(o.pose_noise_m >= 0.0 && o.pose_noise_m <= 0.1)) {
    return std::unexpected("--lab-pose-noise-m must be within [0, 0.1], got " + std::to_string(o.pose_noise_m));
  }
  if (!(o.drop_frames >= 0.0 && o.drop_frames < 1.0)) {
    return std::unexpected("--lab-drop-frames must be within [0, 1), got " + std::to_string(o.drop_frames));
  }
  if (!(o.jitter_s >= 0.0 && o.jitter_s <= 0.1)) {
    return std::unexpected("--lab-jitter-s must be within [0, 0.1], got " + std::to_string(o.jitter_s));
  }
  if (!(std::isfinite(o.jump_pose_m) && std::abs(o.jump_pose_m) <= 100.0 && std::isfinite(o.jump_pose_s))) {
    return std::unexpected("--lab-jump-pose-m must be within [-100, 100] and --lab-jump-pose-s finite, got " +
                           std::to_string(o.jump_pose_m) + " and " + std::to_string(o.jump_pose_s));
  }
  std::optional<FaultAt> freeze;
  std::optional<FaultAt> jump;
  if (!o.freeze_pose.empty()) {
    auto f = parse_fault_at("--lab-freeze-pose", o.freeze_pose);
    if (!f) return std::unexpected(f.error());
    if (f->id > vehicles) return std::unexpected("--lab-freeze-pose: no vehicle " + std::to_string(f->id));
    freeze = *f;
  }
  if (!o.jump_pose.empty()) {
    auto f = parse_fault_at("--lab-jump-pose", o.jump_pose);
    if (!f) return std::unexpected(f.error());
    if (f->id < 1 || f->id > vehicles) return std::unexpected("--lab-jump-pose: no vehicle " + std::to_string(f->id));
    jump = *f;
  }
  if (auto ok = require_loopback("--lab-natnet-ip", o.natnet_ip); !ok) return std::unexpected(ok.error());
  if (auto ok = require_loopback("--lab-tello-base-ip", o.tello_base_ip); !ok) return std::unexpected(ok.error());
  if (const auto base = udp::parse_ipv4(o.tello_base_ip);
      (((*base + static_cast<std::uint32_t>(vehicles)) >> 24) != 127U)) {
    return std::unexpected("--lab-tello-base-ip '" + o.tello_base_ip + "' + " + std::to_string(vehicles) +
                           " leaves 127.0.0.0/8");
  }
  const auto up = natnet::parse_up_axis(o.up_axis);
  if (!up) return std::unexpected(up.error());
  const auto version = natnet::parse_version(o.natnet_version);
  if (!version) return std::unexpected(version.error());

  config::Preset p = preset;
  p.scenario.vehicles = vehicles;
  auto starts = config::start_positions(p, seed);
  if (!starts) return std::unexpected(starts.error());

  lab::VirtualLabConfig lc;
  for (int id = 1; id <= vehicles; ++id) {
    lc.vehicle_ids.push_back(id);
    natnet::RigidBodyDescription rb;
    rb.name = "tello-" + std::to_string(id);
    rb.id = id;
    lc.natnet.rigid_bodies.push_back(rb);
  }
  lc.natnet.local_ip = o.natnet_ip;
  lc.natnet.command_port = o.natnet_command_port;
  lc.natnet.data_port = o.natnet_data_port;
  lc.natnet.multicast_group = o.multicast_group;
  lc.natnet.unicast = o.unicast;
  lc.natnet.version = *version;
  lc.up_axis = *up;
  lc.tello_base_ip = o.tello_base_ip;
  lc.tello_port = o.tello_port;
  lc.state_port = o.state_port;
  lc.tello.takeoff_s = o.takeoff_s;
  lc.tello.land_s = o.land_s;
  auto lab = lab::VirtualLab::create(lc);
  if (!lab) return std::unexpected("virtual lab: " + lab.error());

  std::unique_ptr<LabNode> self(new LabNode(p, o, physics_period_s, std::move(status_file), std::move(*lab)));
  self->rng_.seed(seed);
  self->freeze_ = freeze;
  self->jump_ = jump;
  for (int i = 0; i < vehicles; ++i) {
    auto model = sim::make_vehicle_model(p.vehicle, seed * 1000U + static_cast<unsigned>(i));
    if (!model) return std::unexpected("vehicle model: " + model.error().field + ": " + model.error().message);
    core::Vec3 ground = (*starts)[static_cast<std::size_t>(i)];
    ground.z() = 0.0;  // a lab starts with every drone on the floor
    (*model)->reset(ground, core::Vec3::Zero());
    Vehicle v;
    v.id = i + 1;
    v.model = std::move(*model);
    v.yaw_enu_rad = std::remainder(i * o.yaw_step_deg * std::numbers::pi / 180.0, 2.0 * std::numbers::pi);
    self->vehicles_.push_back(std::move(v));
  }
  self->log_->info("virtual lab: {} vehicles ({} model), NatNet {}.{} {} at {}:{} ({} Hz, {}-up), Tellos at {}+N:{}",
                   vehicles, p.vehicle.kind, version->major, version->minor, o.unicast ? "unicast" : "multicast",
                   o.natnet_ip, self->lab_.natnet_command_endpoint().port, o.natnet_rate_hz,
                   o.up_axis, o.tello_base_ip, o.tello_port);
  std::string flags = self->lab_.bridge_flags();  // "mocap line\ntello line"
  flags.insert(flags.find('\n'), " --mocap-rate-hz " + std::to_string(static_cast<int>(o.natnet_rate_hz)));
  if (o.pose_noise_m == 0.0) flags.insert(flags.find('\n'), " --frozen-body-s 0");  // noise-free poses repeat
  self->log_->info("pose noise {} m, {} % frames dropped, jitter up to {} s", o.pose_noise_m, 100.0 * o.drop_frames,
                   o.jitter_s);
  self->log_->info("bridges for this lab (add --domain/--swarm/--preset):\n{}", flags);
  return self;
}

void LabNode::on_flight_change(Vehicle& v, tello::EmulatedFlight to, double now_s) {
  log_->info("vehicle {}: {} -> {}", v.id, flight_name(v.flight), flight_name(to));
  status_.event(wall_s(), "vehicle " + std::to_string(v.id) + " " + std::string(flight_name(to)));
  if (fault_s_ && to == tello::EmulatedFlight::landing && !v.landing_after_fault_s) {
    v.landing_after_fault_s = wall_s();
  }
  v.flight = to;
  v.transition_start_s = now_s;
  v.transition_start_z_m = v.model->position_m().z();
  if (to == tello::EmulatedFlight::motors_off || to == tello::EmulatedFlight::landed) {
    core::Vec3 p = v.model->position_m();
    p.z() = 0.0;
    v.model->reset(p, core::Vec3::Zero());
  }
}

void LabNode::step(double now_s, double dt_s) {
  const double altitude_m = preset_.scenario.altitude_m;
  std::error_code ec;
  if (!mark_t_s_ && !options_.mark_file.empty() && std::filesystem::exists(options_.mark_file, ec)) {
    mark_t_s_ = wall_s();
    log_->info("mark file seen: recording hover and drift");
    status_.set("mark_t_s", *mark_t_s_);
    for (auto& v : vehicles_) v.position_at_mark_m = v.model->position_m();
  }
  for (auto& v : vehicles_) {
    const auto flight = lab_.flight(v.id).value_or(tello::EmulatedFlight::landed);
    if (flight != v.flight) on_flight_change(v, flight, now_s);
    core::Vec3 p = v.model->position_m();
    switch (v.flight) {
      case tello::EmulatedFlight::landed:
      case tello::EmulatedFlight::motors_off:
        break;
      case tello::EmulatedFlight::taking_off: {
        const double f = std::clamp((now_s - v.transition_start_s) / options_.takeoff_s, 0.0, 1.0);
        p.z() = v.transition_start_z_m + (altitude_m - v.transition_start_z_m) * f;
        v.model->reset(p, core::Vec3::Zero());
        break;
      }
      case tello::EmulatedFlight::landing: {
        const double f = std::clamp((now_s - v.transition_start_s) / options_.land_s, 0.0, 1.0);
        p.z() = v.transition_start_z_m * (1.0 - f);
        v.model->reset(p, core::Vec3::Zero());
        break;
      }
      case tello::EmulatedFlight::flying: {
        const auto cmd = lab_.commanded_velocity(v.id, v.yaw_enu_rad).value_or(tello::WorldVelocity{});
        const core::Vec3 c(cmd.vx_enu_mps, cmd.vy_enu_mps, cmd.vz_enu_mps);
        if (fault_s_ && !v.hover_after_fault_s && c.norm() == 0.0 && cmd.yaw_rate_enu_rad_s == 0.0) {
          v.hover_after_fault_s = wall_s();
        }
        v.model->set_velocity_command(c, now_s - t0_s_);
        v.model->advance(now_s - t0_s_, dt_s);
        v.yaw_enu_rad = std::remainder(v.yaw_enu_rad + cmd.yaw_rate_enu_rad_s * dt_s, 2.0 * std::numbers::pi);
        break;
      }
    }
    if (const auto* d = lab_.drone(v.id); d != nullptr && d->emulator().rc() != v.rc) {
      v.rc = d->emulator().rc();
      v.rc_changed_t_s = wall_s();
    }
    v.max_speed_mps = std::max(v.max_speed_mps, v.model->velocity_mps().head<2>().norm());
    if (v.position_at_mark_m && !v.settled_after_mark) {
      v.drift_after_mark_m =
          std::max(v.drift_after_mark_m, (v.model->position_m() - *v.position_at_mark_m).head<2>().norm());
      const bool hover = v.flight == tello::EmulatedFlight::flying && v.rc == tello::kRcHover;
      if (hover && !v.hover_after_mark_t_s) v.hover_after_mark_t_s = wall_s();
      v.settled_after_mark =
          v.hover_after_mark_t_s && (!hover || v.model->velocity_mps().head<2>().norm() < 0.05);
    }
    if (v.position_at_fault_m) {
      v.drift_after_fault_m = std::max(
          v.drift_after_fault_m, (v.model->position_m() - *v.position_at_fault_m).head<2>().norm());
    }
  }
  if (!all_flying_s_ && std::all_of(vehicles_.begin(), vehicles_.end(), [](const Vehicle& v) {
        return v.flight == tello::EmulatedFlight::flying;
      })) {
    all_flying_s_ = now_s;
    log_->info("every vehicle flies");
    status_.event(wall_s(), "every vehicle flies");
  }
  if (all_flying_s_ && !natnet_stopped_s_ && options_.stop_natnet_after_s >= 0.0 &&
      now_s - *all_flying_s_ >= options_.stop_natnet_after_s) {
    natnet_stopped_s_ = now_s;
    status_.set("natnet_stopped_t_s", wall_s());
    start_fault(now_s, "natnet stream stopped");
  }
  if (all_flying_s_ && freeze_ && !freeze_s_ && now_s - *all_flying_s_ >= freeze_->after_s) {
    freeze_s_ = now_s;
    start_fault(now_s, freeze_->id == 0 ? std::string("natnet stream frozen")
                                        : "vehicle " + std::to_string(freeze_->id) + " pose frozen");
  }
  if (all_flying_s_ && jump_ && !jump_s_ && now_s - *all_flying_s_ >= jump_->after_s) {
    jump_s_ = now_s;
    start_fault(now_s, "vehicle " + std::to_string(jump_->id) + " pose jumped");
  }
  if (all_flying_s_) {
    double closest_m = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      for (std::size_t j = i + 1; j < vehicles_.size(); ++j) {
        closest_m = std::min(closest_m, (vehicles_[i].model->position_m() - vehicles_[j].model->position_m()).norm());
      }
    }
    min_separation_m_ = std::min(min_separation_m_.value_or(closest_m), closest_m);
    if (fault_s_) min_separation_after_fault_m_ = std::min(min_separation_after_fault_m_.value_or(closest_m), closest_m);
  }
}

void LabNode::start_fault(double now_s, const std::string& what) {
  log_->warn("fault injection: {}", what);
  status_.event(wall_s(), what);
  if (fault_s_) return;
  fault_s_ = now_s;
  status_.set("fault_t_s", wall_s());
  for (auto& v : vehicles_) {
    v.position_at_fault_m = v.model->position_m();
    v.speed_at_fault_mps = v.model->velocity_mps().head<2>().norm();
  }
}

std::expected<void, std::string> LabNode::publish(double now_s) {
  if (natnet_stopped_s_) return {};
  if (freeze_s_ && freeze_->id == 0) return lab_.resend_last_frame(now_s - t0_s_);
  std::vector<lab::LabVehiclePose> poses;
  poses.reserve(vehicles_.size());
  std::normal_distribution<double> noise(0.0, options_.pose_noise_m);
  for (auto& v : vehicles_) {
    core::Vec3 p = v.model->position_m();
    if (options_.pose_noise_m > 0.0) p += core::Vec3(noise(rng_), noise(rng_), noise(rng_));
    if (jump_s_ && jump_->id == v.id && (options_.jump_pose_s <= 0.0 || now_s - *jump_s_ < options_.jump_pose_s)) {
      p.x() += options_.jump_pose_m;
    }
    if (freeze_s_ && freeze_->id == v.id) {
      if (!frozen_position_m_) frozen_position_m_ = std::make_pair(v.streamed_m, v.yaw_enu_rad);
      p = frozen_position_m_->first;
    }
    v.streamed_m = p;
    const double yaw = freeze_s_ && freeze_->id == v.id ? frozen_position_m_->second : v.yaw_enu_rad;
    poses.push_back(lab::LabVehiclePose{v.id, natnet::Vec3d{p.x(), p.y(), p.z()}, yaw_quaternion(yaw), true});
  }
  if (options_.drop_frames > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < options_.drop_frames) {
    lab_.skip_frame();
    ++frames_dropped_;
    return {};
  }
  ++frames_;
  const double frame_time_s = now_s - t0_s_;
  if (options_.jitter_s > 0.0) {
    const double delay_s = std::uniform_real_distribution<double>(0.0, options_.jitter_s)(rng_);
    pending_.push_back(PendingFrame{now_s + delay_s, frame_time_s, std::move(poses)});
    return {};
  }
  return lab_.publish_poses(poses, frame_time_s);
}

void LabNode::send_due_frames(double now_s) {
  // In order: a frame late by its jitter holds back the ones behind it, as one UDP socket would.
  std::size_t sent = 0;
  while (sent < pending_.size() && pending_[sent].send_at_s <= now_s) {
    const auto& f = pending_[sent];
    if (auto ok = lab_.publish_poses(f.poses, now_s - t0_s_, f.frame_time_s); !ok) {
      log_->error("NatNet frame: {}", ok.error());
    }
    ++sent;
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(sent));
}

void LabNode::publish_tello_state() {
  for (const auto& v : vehicles_) {
    tello::TelloState s;
    // The Tello's yaw is clockwise-positive from its own heading; report the ENU yaw negated.
    s.yaw_deg = static_cast<int>(std::lround(-v.yaw_enu_rad * 180.0 / std::numbers::pi));
    s.height_cm = static_cast<int>(std::lround(std::max(0.0, v.model->position_m().z()) * 100.0));
    s.tof_cm = s.height_cm;
    s.battery_pct = 87;
    lab_.set_state(v.id, s);
  }
}

void LabNode::write_status(double now_s) {
  status_.set("node", std::string("sim"));
  status_.set("mode", std::string("emulate-lab"));
  status_.set("vehicles", static_cast<double>(vehicles_.size()));
  status_.set("natnet_frames", static_cast<double>(frames_));
  status_.set("natnet_frames_dropped", static_cast<double>(frames_dropped_));
  if (min_separation_m_) status_.set("min_separation_m", *min_separation_m_);
  if (min_separation_after_fault_m_) status_.set("min_separation_after_fault_m", *min_separation_after_fault_m_);
  int landed = 0;
  int flying = 0;
  for (const auto& v : vehicles_) {
    const std::string k = "vehicle_" + std::to_string(v.id) + "_";
    landed += (v.flight == tello::EmulatedFlight::landed || v.flight == tello::EmulatedFlight::motors_off) ? 1 : 0;
    flying += v.flight == tello::EmulatedFlight::flying ? 1 : 0;
    status_.set(k + "flight", std::string(flight_name(v.flight)));
    status_.set(k + "landed", v.flight == tello::EmulatedFlight::landed ? 1.0 : 0.0);
    status_.set(k + "x_m", v.model->position_m().x());
    status_.set(k + "y_m", v.model->position_m().y());
    status_.set(k + "z_m", v.model->position_m().z());
    status_.set(k + "max_speed_mps", v.max_speed_mps);
    if (const auto* d = lab_.drone(v.id)) {
      const auto& e = d->emulator();
      status_.set(k + "tello_commands", static_cast<double>(d->commands_received()));
      status_.set(k + "auto_landings", static_cast<double>(e.auto_landings()));
      status_.set(k + "takeoffs_heard", static_cast<double>(e.takeoffs_heard()));
      if (e.last_command_s()) status_.set(k + "last_command_age_s", now_s - t0_s_ - *e.last_command_s());
      const auto rc = e.rc();
      status_.set(k + "rc", tello::format_rc(rc));
    }
    if (v.rc_changed_t_s) status_.set(k + "rc_changed_t_s", *v.rc_changed_t_s);
    if (v.position_at_mark_m) {
      if (v.hover_after_mark_t_s) status_.set(k + "hover_after_mark_t_s", *v.hover_after_mark_t_s);
      status_.set(k + "drift_after_mark_m", v.drift_after_mark_m);
      status_.set(k + "settled_after_mark", v.settled_after_mark ? 1.0 : 0.0);
    }
    // "after_stop" (the stream stop) and "after_fault" (any fault) name the same measurements.
    for (const std::string suffix : {"stop", "fault"}) {
      if (suffix == "stop" && !natnet_stopped_s_) continue;
      if (v.hover_after_fault_s) status_.set(k + "hover_after_" + suffix + "_t_s", *v.hover_after_fault_s);
      if (v.landing_after_fault_s) status_.set(k + "landing_after_" + suffix + "_t_s", *v.landing_after_fault_s);
      if (v.position_at_fault_m) {
        status_.set(k + "drift_after_" + suffix + "_m", v.drift_after_fault_m);
        status_.set(k + "speed_at_" + suffix + "_mps", v.speed_at_fault_mps);
      }
    }
  }
  status_.set("landed", landed);
  status_.set("flying", flying);
  status_.write();
}

int LabNode::run(app::StopSignal& stop) {
  const double frame_period_s = 1.0 / options_.natnet_rate_hz;
  t0_s_ = mono_now_s();
  double last = t0_s_;
  double next_step = t0_s_ + physics_period_s_;
  double next_frame = t0_s_;
  double next_status = t0_s_;
  app::RateLimiter limiter{std::chrono::milliseconds(2000)};
  while (!stop.stopped()) {
    double wake_s = std::min(next_step, next_frame);
    if (!pending_.empty()) wake_s = std::min(wake_s, pending_.front().send_at_s);
    const double wait_s = wake_s - mono_now_s();
    const int timeout_ms = wait_s > 0 ? static_cast<int>(std::ceil(wait_s * 1e3)) : 0;
    // The lab's clock is the scenario clock: seconds since the sim started.
    if (auto ok = lab_.poll(mono_now_s() - t0_s_, timeout_ms); !ok && limiter.allow("poll")) {
      log_->error("virtual lab: {}", ok.error());
    }
    const double now = mono_now_s();
    if (now >= next_step) {
      step(now, now - last);
      last = now;
      next_step += physics_period_s_;
      if (next_step < now) next_step = now + physics_period_s_;  // overran: skip instead of bursting
    }
    if (now >= next_frame) {
      publish_tello_state();
      if (auto ok = publish(now); !ok && limiter.allow("frame")) log_->error("NatNet frame: {}", ok.error());
      next_frame += frame_period_s;
      if (next_frame < now) next_frame = now + frame_period_s;
    }
    send_due_frames(now);
    if (now >= next_status) {
      write_status(now);
      next_status = now + 0.5;
    }
  }
  write_status(mono_now_s());
  log_->info("stopped after {} NatNet frames", frames_);
  return 0;
}

}  // namespace flock::simnode
