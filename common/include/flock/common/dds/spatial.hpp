#pragma once
// Spatial DDS partitions (docs/swarm.md "Spatial partitions"): every vehicle's `state`, and a 10 Hz
// copy of its pose on `airframe_pose`, are also published in the partition of the vehicle's cell,
// "<swarm>.c.<ix>.<iy>" (its full-rate `pose` in its pose partition "<swarm>.p.<id>"; the cell
// arithmetic, with its hysteresis, is core/spatial_cells.hpp), and the vehicles read only the 3 × 3
// block of cells around their own plus "<swarm>.leader", where the leader's state also goes. Every
// writer keeps publishing in the swarm's partition too, so the tools that read the swarm (flock-ctl,
// flock-swarm's monitor, flock-view, other vendors) see everything as without cells. Off with
// cell_size_m = 0 and with ROS 2 names (no partitions at all).

#include <flock/core/spatial_cells.hpp>

#include "flock/common/dds/participant.hpp"

#include <cstdint>
#include <expected>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace flock::dds {

/// Cells configured (cell_size_m > 0) and plain names.
bool spatial_partitions_on(const core::CellParams& cells, const Naming& naming);
std::string cell_partition(const Naming& naming, const core::Cell& cell);
/// What a process logs at start: the cells and the guaranteed radius, or why partitions are off.
std::string describe_spatial(const core::CellParams& cells, const Naming& naming);
/// The sensing radius a vehicle flies with: with spatial partitions on, `sensing_radius_m` capped
/// at the guaranteed radius (cell_size_m − 2·hysteresis_m), so that what a vehicle senses never
/// depends on where the cell borders fall; otherwise `sensing_radius_m`.
double capped_sensing_radius_m(const core::CellParams& cells, const Naming& naming, double sensing_radius_m);
/// The nine partitions of the 3 × 3 block around `cell`, then the leader's.
std::vector<std::string> block_partitions(const Naming& naming, const core::Cell& cell);

/// One writer of `Msg` on a publisher of its own that follows one vehicle from cell to cell: its
/// partitions are the participant's plus that vehicle's cell (plus `fixed` ones, e.g. the leader's).
/// move_to applies the hysteresis rule to a new position and moves the publisher when the cell
/// changes; with cells off it stays in the participant's partitions. With `initial`, a writer in
/// `fixed` and that cell alone (not the participant's partitions), from the start.
template <class Msg>
class CellWriter {
 public:
  static std::expected<CellWriter, DdsError> create(Participant& participant, const core::CellParams& cells,
                                                    const EndpointOptions& options,
                                                    std::vector<std::string> fixed = {},
                                                    std::optional<core::Cell> initial = {}) {
    CellWriter w;
    w.naming_ = participant.options().naming();
    w.cells_ = cells;
    w.on_ = spatial_partitions_on(cells, w.naming_);
    w.fixed_ = std::move(fixed);
    std::vector<std::string> first = w.fixed_;
    if (initial && w.on_) {
      first.push_back(cell_partition(w.naming_, *initial));
      w.cell_ = initial;
    }
    auto pub = participant.make_publisher(first, /*only_extra=*/initial && w.on_);
    if (!pub) return std::unexpected(pub.error());
    w.publisher_ = *pub;
    auto writer = participant.make_writer<Msg>(options, w.publisher_);
    if (!writer) return std::unexpected(writer.error());
    w.writer_ = *writer;
    return w;
  }
  /// The hysteresis rule for the vehicle now at (x, y); true when its cell changed (the first cell
  /// counts as no change). A failed move keeps the old cell and is retried at the next position.
  std::expected<bool, DdsError> move_to(double x_m, double y_m) {
    if (!on_) return false;
    const auto next = core::next_cell(cell_, x_m, y_m, cells_);
    if (!next) return false;
    return set_cell(*next);
  }
  /// Moves the publisher to `cell` (a cell the caller tracks itself); true when it changed.
  std::expected<bool, DdsError> set_cell(const core::Cell& cell) {
    if (!on_ || cell_ == cell) return false;
    std::vector<std::string> extra = fixed_;
    extra.push_back(cell_partition(naming_, cell));
    if (auto moved = publisher_->set_partitions(extra); !moved) return std::unexpected(moved.error());
    const bool changed = cell_.has_value();
    cell_ = cell;
    if (changed) ++changes_;
    return changed;
  }
  bool write(Msg& sample) { return writer_.write(sample); }
  const Writer<Msg>& writer() const { return writer_; }
  const std::optional<core::Cell>& cell() const { return cell_; }
  std::uint64_t changes() const { return changes_; }

 private:
  CellWriter() = default;
  Naming naming_;
  core::CellParams cells_;
  bool on_ = false;
  std::vector<std::string> fixed_;
  PartitionedPublisher* publisher_ = nullptr;
  Writer<Msg> writer_;
  std::optional<core::Cell> cell_;
  std::uint64_t changes_ = 0;
};

/// The decimated copy of every vehicle's pose in its cell (VehiclePoseWriters): at most one per
/// this period and vehicle, by the poses' stamps. What the other agents read of a vehicle's pose:
/// where its airframe is, should its state stop (10 Hz, two control periods at Δt = 0.05 s).
inline constexpr double kAirframePosePeriodS = 0.1;

/// The poses of many vehicles (flock-sim, flock-mocap-bridge). With spatial partitions, two writers
/// per vehicle, made at its first pose: every pose through one of "pose" in the participant's
/// partitions (the swarm's: the tools and other vendors) and the vehicle's pose partition
/// "<swarm>.p.<id>", which only that vehicle's agent reads; and one pose in kAirframePosePeriodS
/// through a CellWriter of "airframe_pose" (AirframePose, topics.hpp: a topic of its own, so that its
/// longer deadline never meets the readers of "pose") in the cell of the vehicle's position alone,
/// made at its first tracked, finite pose and moving with it, which the agents of the 3 × 3 blocks
/// around read for the airframe. Without spatial partitions, one writer of "pose" on the
/// participant's publisher for all (as before cells). Not thread-safe.
class VehiclePoseWriters {
 public:
  VehiclePoseWriters(Participant& participant, const core::CellParams& cells, EndpointOptions options);
  /// Writes `pose` through its vehicle's writer, then, when its airframe copy is due, through its
  /// cell writer, first moving that to the cell of the pose's position (an untracked or non-finite
  /// pose does not move it). False if a write failed or a writer could not be made (the error is
  /// in last_error()).
  bool write(msg::MocapPose& pose);
  bool spatial() const { return on_; }
  /// Cell changes of all vehicles so far.
  std::uint64_t cell_changes() const { return changes_; }
  const std::string& last_error() const { return last_error_; }

 private:
  struct Vehicle {
    Writer<msg::MocapPose> own;                      ///< every pose: "<swarm>", "<swarm>.p.<id>"
    std::optional<CellWriter<AirframePose>> airframe;  ///< the decimated copy, in its cell alone
    std::optional<std::int64_t> airframe_stamp_ns;     ///< the stamp of the latest copy
  };
  Participant& participant_;
  core::CellParams cells_;
  EndpointOptions options_;
  EndpointOptions airframe_options_;
  bool on_;
  Writer<msg::MocapPose> shared_;
  std::map<std::uint32_t, Vehicle> by_id_;
  std::uint64_t changes_ = 0;
  std::string last_error_;
};

}  // namespace flock::dds
