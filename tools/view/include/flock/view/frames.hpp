#pragma once
// What flock-view shows, as JSON: one snapshot of the swarm (every vehicle's latest state, the
// metrics of that instant) turned into the page's frame and into a Foxglove foxglove.SceneUpdate.
// Pure functions of the snapshot: no DDS, no sockets (tests/unit/view).

#include "flock/common/json.hpp"

#include <flock/core/metrics.hpp>
#include <flock/core/types.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace flock::view {

struct VehicleView {
  int id = 0;
  bool leader = false;
  std::string mode;    ///< WAITING, FLOCKING, HOLD, LANDING, LANDED, EMERGENCY
  std::string reason;  ///< none, operator, leader-lost, pose-lost, emergency-stop, link-degraded
  core::Vec3 position_m = core::Vec3::Zero();
  core::Vec3 velocity_mps = core::Vec3::Zero();
  std::vector<int> neighbour_ids;
  std::uint32_t deadline_misses = 0;
  std::uint32_t samples_rejected = 0;
  double age_s = 0.0;  ///< since its latest state arrived
  // From the Tello bridge's vehicle_status, when one publishes it.
  std::optional<double> battery_pct;
  std::optional<bool> link_ok;
  std::string bridge_state;
};

struct Snapshot {
  std::int64_t stamp_ns = 0;  ///< wall clock of the snapshot
  double t_s = 0.0;           ///< since flock-view started
  std::vector<VehicleView> vehicles;
  std::optional<core::InstantMetrics> metrics;  ///< none with fewer than two vehicles
  double effort_mps2 = 0.0;                     ///< mean |u| of the followers' latest inputs
};

/// The metrics of the snapshot's vehicles (core::compute_instant_metrics, the monitor's own).
std::optional<core::InstantMetrics> metrics_of(const std::vector<VehicleView>& vehicles, double collision_radius_m);

/// The page's frame: {"type": "frame", "t_s", "vehicles": [...], "metrics": {...} | null}.
common::Json frame_json(const Snapshot& s);

/// A foxglove.SceneUpdate (JSON encoding): per vehicle one entity "vehicle-N" with a sphere
/// coloured by mode, a velocity arrow, a text label and lines to its neighbours.
common::Json scene_update_json(const Snapshot& s);

/// The metrics as a plain JSON message ({"t_s", "vehicles", "order", "d_min_m", ...}).
common::Json metrics_json(const Snapshot& s);

/// The colour of a mode (r, g, b in 0..1), the same on the page and in Foxglove.
struct Rgb {
  double r, g, b;
};
Rgb mode_colour(const std::string& mode);

}  // namespace flock::view
