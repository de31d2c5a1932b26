#include "flock/common/dds/spatial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flock::dds {

bool spatial_partitions_on(const core::CellParams& cells, const Naming& naming) {
  return cells.enabled() && !naming.ros2;
}

std::string cell_partition(const Naming& naming, const core::Cell& cell) {
  return cell_partition(naming, cell.ix, cell.iy);
}

std::string describe_spatial(const core::CellParams& cells, const Naming& naming) {
  if (!cells.enabled()) return "spatial partitions off (dds.cell_size_m = 0): every vehicle reads every vehicle";
  if (naming.ros2) return "spatial partitions off: ROS 2 names use no partitions (every vehicle reads every vehicle)";
  char text[200];
  std::snprintf(text, sizeof text,
                "spatial partitions: %g m cells, hysteresis %g m; vehicles read the 3 x 3 block around their "
                "cell, sensing radius capped at %g m",
                cells.cell_size_m, cells.hysteresis_m, cells.guaranteed_radius_m());
  return text;
}

double capped_sensing_radius_m(const core::CellParams& cells, const Naming& naming, double sensing_radius_m) {
  if (!spatial_partitions_on(cells, naming)) return sensing_radius_m;
  return std::min(sensing_radius_m, cells.guaranteed_radius_m());
}

std::vector<std::string> block_partitions(const Naming& naming, const core::Cell& cell) {
  std::vector<std::string> out;
  out.reserve(10);
  for (const auto& c : core::block_around(cell)) out.push_back(cell_partition(naming, c));
  out.push_back(leader_partition(naming));
  return out;
}

VehiclePoseWriters::VehiclePoseWriters(Participant& participant, const core::CellParams& cells,
                                       EndpointOptions options)
    : participant_(participant),
      cells_(cells),
      options_(std::move(options)),
      on_(spatial_partitions_on(cells, participant.options().naming())) {}

bool VehiclePoseWriters::write(msg::MocapPose& pose) {
  if (!on_) {
    if (!shared_) {
      auto w = participant_.make_writer<msg::MocapPose>(options_);
      if (!w) return last_error_ = w.error().message, false;
      shared_ = *w;
    }
    return shared_.write(pose);
  }
  auto it = by_id_.find(pose.id());
  if (it == by_id_.end()) {
    auto w = CellWriter<msg::MocapPose>::create(participant_, cells_, options_);
    if (!w) return last_error_ = w.error().message, false;
    it = by_id_.emplace(pose.id(), std::move(*w)).first;
  }
  if (pose.tracking_valid()) {
    const auto moved = it->second.move_to(pose.position_enu_m().x(), pose.position_enu_m().y());
    if (!moved) last_error_ = moved.error().message;
    else if (*moved) ++changes_;
  }
  return it->second.write(pose);
}

}  // namespace flock::dds
