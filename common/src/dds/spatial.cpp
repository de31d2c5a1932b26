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
      airframe_options_(options_),
      on_(spatial_partitions_on(cells, participant.options().naming())) {
  // The decimated copy offers a deadline it keeps: three of its periods, or the poses' own if longer.
  if (airframe_options_.deadline_s)
    airframe_options_.deadline_s = std::max(*airframe_options_.deadline_s, 3.0 * kAirframePosePeriodS);
}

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
    auto pub = participant_.make_publisher({pose_partition(participant_.options().naming(), pose.id())});
    if (!pub) return last_error_ = pub.error().message, false;
    auto w = participant_.make_writer<msg::MocapPose>(options_, *pub);
    if (!w) return last_error_ = w.error().message, false;
    it = by_id_.emplace(pose.id(), Vehicle{*w, std::nullopt, std::nullopt}).first;
  }
  Vehicle& v = it->second;
  bool ok = v.own.write(pose);
  const double x_m = pose.position_enu_m().x();
  const double y_m = pose.position_enu_m().y();
  const bool placed = pose.tracking_valid() && std::isfinite(x_m) && std::isfinite(y_m);
  if (!v.airframe) {
    if (!placed) return ok;  // no cell to put the copy in yet
    const auto first = core::next_cell(std::nullopt, x_m, y_m, cells_);
    if (!first) return ok;
    auto w = CellWriter<AirframePose>::create(participant_, cells_, airframe_options_, {}, *first);
    if (!w) return last_error_ = w.error().message, false;
    v.airframe.emplace(std::move(*w));
  }
  const std::int64_t stamp_ns = pose.stamp_ns();
  const auto period_ns = static_cast<std::int64_t>(kAirframePosePeriodS * 1e9);
  // Due by the stamps, with a tenth of the period to spare for their jitter (poses at 20 Hz give
  // copies at 10 Hz); a stamp that went back (a restarted source, a clock step) starts again.
  if (v.airframe_stamp_ns && stamp_ns >= *v.airframe_stamp_ns && stamp_ns - *v.airframe_stamp_ns < period_ns * 9 / 10)
    return ok;
  if (placed) {
    const auto moved = v.airframe->move_to(x_m, y_m);
    if (!moved) last_error_ = moved.error().message;
    else if (*moved) ++changes_;
  }
  v.airframe_stamp_ns = stamp_ns;
  AirframePose copy(pose);
  return v.airframe->write(copy) && ok;
}

}  // namespace flock::dds
