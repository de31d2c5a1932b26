#pragma once
// flock-sim: stands in for the hardware of N vehicles. It integrates one vehicle model per id
// (sim/ "ideal" or "tello") in real time, publishes each vehicle's MocapPose at the pose rate (with
// spatial partitions in its pose partition, and a 10 Hz copy in its cell: dds::VehiclePoseWriters) and
// its VehicleStatus at 2 Hz, and applies the latest VelocityCommand of each id. A vehicle with no
// command for command_timeout_s hovers, and lands after land_after_no_command_s; a command in mode LANDING makes it descend and land; an
// EMERGENCY_STOP mission (or a command in mode EMERGENCY) stops it at once and drops it to the
// ground with the motors off. Missions pass MissionGate (EMERGENCY_STOP always; the rest per
// writer); after a TAKEOFF, EMERGENCY commands still in flight are ignored (ArmingGuard). A velocity
// command that fails validation (unknown mode, future stamp, NaN, ...) makes its vehicle hover. Vehicle 1 starts at the leader path's start point, the others like
// the experiment scenario (preset box, minimum spacing, --seed). Fault hook for tests:
// --drop-pose ID@T stops publishing the pose of ID T seconds after the START mission.

#include "flock/common/app/latency_histogram.hpp"
#include "flock/common/app/logging.hpp"
#include "flock/common/dds/mission_gate.hpp"
#include "flock/common/dds/participant.hpp"
#include "flock/common/dds/spatial.hpp"
#include "flock/common/app/run_shell.hpp"
#include "flock/common/app/status_file.hpp"
#include "flock/common/dds/validation.hpp"

#include <flock/common/config.hpp>
#include <flock/sim/vehicle_model.hpp>

#include <expected>
#include <map>
#include <memory>
#include <utility>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace flock::simnode {

struct SimOptions {
  int vehicles = 7;
  unsigned seed = 1;
  double pose_rate_hz = 0.0;         ///< 0: one pose per control period of the preset
  std::map<int, double> drop_pose_after_start_s;  ///< id -> seconds after START
  std::string status_file;
  double land_speed_mps = 0.5;
  double physics_period_s = 0.005;   ///< model integration period (commands take effect within it)
  double land_after_no_command_s = 5.0;  ///< commands stopped this long: land (a bridge does the same)
};

/// Parses a --drop-pose ID@SECONDS fault: a vehicle id (1..254) and a time after START (0..1e6 s).
std::expected<std::pair<int, double>, std::string> parse_drop_pose(const std::string& text);

class SimNode {
 public:
  static std::expected<std::unique_ptr<SimNode>, std::string> create(
      const dds::ParticipantOptions& dds, const config::Preset& preset, const SimOptions& options);
  ~SimNode();
  int run(app::StopSignal& stop);

 private:
  struct Vehicle {
    int id = 0;
    std::unique_ptr<sim::VehicleModel> model;
    msg::VelocityCommand last_command;
    std::optional<double> command_rx_s;
    bool landed = false;
    bool motors_off = false;
    bool pose_dropped = false;
    bool abandoned = false;
    std::uint64_t commands = 0;
    std::uint64_t emergency_ignored = 0;  ///< EMERGENCY commands in flight when a TAKEOFF came
    msg::Mode last_mode = msg::MODE_WAITING;
    dds::ArmingGuard arming;
  };

  SimNode(const config::Preset& preset, SimOptions options);
  void on_command(const msg::VelocityCommand& c);
  void on_mission(const msg::MissionCommand& m, const eprosima::fastdds::dds::SampleInfo& info);
  void step(double now_s, double dt_s);
  void write_status();
  double pose_rate_hz() const;

  config::Preset preset_;
  SimOptions options_;
  std::shared_ptr<spdlog::logger> log_;
  dds::RejectLog rejects_;
  dds::ValidationLimits limits_;
  app::StatusFile status_;
  dds::MissionGate mission_gate_;
  std::mutex mutex_;
  std::vector<Vehicle> vehicles_;
  std::optional<double> start_s_;
  double t0_s_ = 0.0;
  double estop_latency_ms_max_ = -1.0;
  int estops_ = 0;
  std::uint64_t deadline_misses_ = 0;
  /// The control cycle's last hops, over the whole run: a command's stamp (written) to its arrival
  /// here, and the stamp of the pose it was computed from to its arrival (end to end, with late
  /// and too-late counts at the control period).
  app::LatencyHistogram command_transport_us_;
  app::LatencyHistogram pose_to_command_us_;
  std::unique_ptr<dds::Participant> participant_;
  /// Two writers per vehicle, its pose partition and its cell (dds/spatial.hpp), or one for all with cells off.
  std::optional<dds::VehiclePoseWriters> pose_writers_;
  bool pose_error_logged_ = false;
  dds::Writer<msg::VehicleStatus> status_writer_;
};

}  // namespace flock::simnode
