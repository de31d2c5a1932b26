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
// at 10 Hz. Fault hook for tests: the NatNet stream stops stop_natnet_after_s after every vehicle
// first flies. Only loopback addresses (127.0.0.0/8) are accepted, so an emulated lab can never
// talk to a real network. The status file records every flight transition and, after the stream
// stop, when each vehicle started hovering (rc 0 0 0 0) and landing.

#include "flock/common/dds/logging.hpp"
#include "flock/common/dds/run_shell.hpp"
#include "flock/common/dds/status_file.hpp"

#include <flock/common/config.hpp>
#include <flock/lab/virtual_lab.hpp>
#include <flock/sim/vehicle_model.hpp>

#include <expected>
#include <memory>
#include <optional>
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
};

/// The --emulate-lab flags (all prefixed --lab- except --emulate-lab itself).
void add_lab_options(CLI::App& app, LabOptions& lab);

class LabNode {
 public:
  static std::expected<std::unique_ptr<LabNode>, std::string> create(const config::Preset& preset, int vehicles,
                                                                     unsigned seed, double physics_period_s,
                                                                     std::string status_file, LabOptions options);
  int run(dds::StopSignal& stop);

 private:
  struct Vehicle {
    int id = 0;
    std::unique_ptr<sim::VehicleModel> model;
    double yaw_enu_rad = 0.0;
    tello::EmulatedFlight flight = tello::EmulatedFlight::landed;
    double transition_start_s = 0.0;
    double transition_start_z_m = 0.0;
    std::optional<double> hover_after_stop_s;    ///< first rc 0 0 0 0 while flying after the stream stop
    std::optional<double> landing_after_stop_s;  ///< first landing after the stream stop
    std::optional<core::Vec3> position_at_stop_m;
    double drift_after_stop_m = 0.0;             ///< horizontal distance from where the stream stopped
    double speed_at_stop_mps = 0.0;
    tello::RcCommand rc;                          ///< the rc in force at the last step
    std::optional<double> rc_changed_t_s;         ///< wall time the rc in force last changed
    double max_speed_mps = 0.0;
  };

  LabNode(const config::Preset& preset, LabOptions options, double physics_period_s, std::string status_file,
          lab::VirtualLab lab);
  void step(double now_s, double dt_s);
  void on_flight_change(Vehicle& v, tello::EmulatedFlight to, double now_s);
  [[nodiscard]] std::expected<void, std::string> publish(double now_s);
  void publish_tello_state();
  void write_status(double now_s);

  config::Preset preset_;
  LabOptions options_;
  double physics_period_s_;
  std::shared_ptr<spdlog::logger> log_;
  dds::StatusFile status_;
  lab::VirtualLab lab_;
  std::vector<Vehicle> vehicles_;
  double t0_s_ = 0.0;
  std::optional<double> all_flying_s_;
  std::optional<double> natnet_stopped_s_;
  std::uint64_t frames_ = 0;
};

}  // namespace flock::simnode
