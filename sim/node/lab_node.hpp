#pragma once
// LabNode (`flock-sim --emulate-lab`): the simulated vehicles behind emulated lab hardware, so the
// real bridges carry the whole flight path with no hardware:
//   sim -> NatNet (emulated Motive) -> flock-mocap-bridge -> agents -> flock-tello-bridge -> Tello UDP -> sim.
// It owns one flock::lab::VirtualLab (a NatNet server plus one emulated Tello per vehicle at
// tello_base_ip + id) and one vehicle model per id, and speaks no DDS at all: a vehicle moves only
// on what its emulated Tello was told. Landed vehicles sit on the ground at their start point;
// `takeoff` climbs to the preset's altitude in takeoff_s, `land` descends in land_s, `emergency`
// drops the vehicle; while flying, the model (ideal or the Tello lag + delay) integrates the
// velocity the rc in force implies, at physics_period_s. Poses stream at natnet_rate_hz, Tello state
// at 10 Hz. Measurement realism (seeded by --seed): white position noise per axis (pose_noise_m,
// 1 sigma), frames lost at random (drop_frames, the frame number still advances) and send jitter
// (each frame leaves up to jitter_s late, stamped with its nominal time). Fault hooks for tests,
// each counted from when every vehicle first flies: the NatNet stream stops (stop_natnet_after_s);
// a hung Motive re-sends its last frame (freeze_pose "0@T"); one body's pose freezes while frames
// advance (freeze_pose "ID@T"); one body's pose jumps jump_pose_m east (jump_pose "ID@T", for
// jump_pose_s, or for good if <= 0). Only loopback addresses (127.0.0.0/8) are accepted, so an
// emulated lab can never talk to a real network. The status file records every flight transition,
// the smallest distance between any two vehicles, and after a fault when each vehicle started
// hovering (rc 0 0 0 0) and landing and how far it drifted.
// Second hook: once mark_file exists (a test creates it as it kills a bridge), it records each
// vehicle's position, the first time its rc in force is `rc 0 0 0 0`, and the horizontal drift
// from the mark until the vehicle has settled (speed < 0.05 m/s) or its rc changes again.

#include "flock/common/app/logging.hpp"
#include "flock/common/app/run_shell.hpp"
#include "flock/common/app/status_file.hpp"

#include <flock/common/config.hpp>
#include <flock/lab/virtual_lab.hpp>
#include <flock/sim/vehicle_model.hpp>

#include <expected>
#include <memory>
#include <optional>
#include <random>
#include <string_view>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace flock::simnode {

struct LabOptions {
  bool enabled = false;
  std::string natnet_ip = "127.0.0.1";
  std::uint16_t natnet_command_port = 1510;
  std::uint16_t natnet_data_port = 1511;
  std::string multicast_group = "239.255.42.99";
  bool unicast = false;
  std::string natnet_version = "4.1";
  std::string up_axis = "y";
  double natnet_rate_hz = 120.0;       ///< Motive's frame rate in the paper's lab
  std::string tello_base_ip = "127.0.1.0";
  std::uint16_t tello_port = 8889;
  std::uint16_t state_port = 8890;
  double takeoff_s = 2.0;
  double land_s = 2.0;
  double yaw_step_deg = 0.0;           ///< vehicle N faces (N - 1) * yaw_step_deg (ENU, CCW from east)
  double stop_natnet_after_s = -1.0;   ///< < 0: never
  double pose_noise_m = 0.0;           ///< white noise on each position axis, 1 sigma
  double drop_frames = 0.0;            ///< fraction of frames lost, [0, 1)
  double jitter_s = 0.0;               ///< each frame is sent up to this late
  std::string freeze_pose;             ///< "ID@T": ID's pose freezes (0: the whole stream); empty: never
  std::string jump_pose;               ///< "ID@T": ID's pose jumps jump_pose_m east; empty: never
  double jump_pose_m = 1.0;
  double jump_pose_s = 0.0;            ///< how long the jump lasts; <= 0: for good
  std::string mark_file;               ///< empty: no mark
};

/// The --emulate-lab flags (all prefixed --lab- except --emulate-lab itself).
void add_lab_options(CLI::App& app, LabOptions& lab);

/// "ID@SECONDS" (a fault for vehicle ID 0..254, SECONDS after a reference time), the lab fault flags.
struct FaultAt {
  int id = 0;
  double after_s = 0.0;
};
[[nodiscard]] std::expected<FaultAt, std::string> parse_fault_at(std::string_view flag, const std::string& text);

class LabNode {
 public:
  static std::expected<std::unique_ptr<LabNode>, std::string> create(const config::Preset& preset, int vehicles,
                                                                     unsigned seed, double physics_period_s,
                                                                     std::string status_file, LabOptions options);
  int run(app::StopSignal& stop);

 private:
  struct Vehicle {
    int id = 0;
    std::unique_ptr<sim::VehicleModel> model;
    double yaw_enu_rad = 0.0;
    tello::EmulatedFlight flight = tello::EmulatedFlight::landed;
    double transition_start_s = 0.0;
    double transition_start_z_m = 0.0;
    std::optional<double> hover_after_fault_s;    ///< first rc 0 0 0 0 while flying after the fault
    std::optional<double> landing_after_fault_s;  ///< first landing after the fault
    std::optional<core::Vec3> position_at_fault_m;
    double drift_after_fault_m = 0.0;             ///< horizontal distance from where the fault began
    double speed_at_fault_mps = 0.0;
    core::Vec3 streamed_m = core::Vec3::Zero();   ///< the position in the last frame sent
    tello::RcCommand rc;                          ///< the rc in force at the last step
    std::optional<double> rc_changed_t_s;         ///< wall time the rc in force last changed
    double max_speed_mps = 0.0;
    std::optional<core::Vec3> position_at_mark_m;
    std::optional<double> hover_after_mark_t_s;  ///< wall time of the first rc 0 0 0 0 after the mark
    double drift_after_mark_m = 0.0;             ///< horizontal, from the mark until settled
    bool settled_after_mark = false;
  };

  LabNode(const config::Preset& preset, LabOptions options, double physics_period_s, std::string status_file,
          lab::VirtualLab lab);
  void step(double now_s, double dt_s);
  void on_flight_change(Vehicle& v, tello::EmulatedFlight to, double now_s);
  [[nodiscard]] std::expected<void, std::string> publish(double now_s);
  void publish_tello_state();
  void write_status(double now_s);
  void start_fault(double now_s, const std::string& what);
  void send_due_frames(double now_s);
  struct PendingFrame {
    double send_at_s = 0.0;
    double frame_time_s = 0.0;
    std::vector<lab::LabVehiclePose> poses;
  };

  config::Preset preset_;
  LabOptions options_;
  double physics_period_s_;
  std::shared_ptr<spdlog::logger> log_;
  app::StatusFile status_;
  lab::VirtualLab lab_;
  std::vector<Vehicle> vehicles_;
  double t0_s_ = 0.0;
  std::optional<double> all_flying_s_;
  std::optional<double> natnet_stopped_s_;
  std::optional<double> fault_s_;
  std::optional<FaultAt> freeze_;
  std::optional<FaultAt> jump_;
  std::optional<double> freeze_s_;
  std::optional<double> jump_s_;
  std::optional<std::pair<core::Vec3, double>> frozen_position_m_;  ///< position, yaw (rad) when frozen
  std::mt19937 rng_;
  std::vector<PendingFrame> pending_;
  std::optional<double> mark_t_s_;  ///< wall time mark_file was seen
  std::uint64_t frames_ = 0;
  std::uint64_t frames_dropped_ = 0;
  std::optional<double> min_separation_m_;             ///< any two vehicles, since every vehicle flew
  std::optional<double> min_separation_after_fault_m_;
};

}  // namespace flock::simnode
