#pragma once
// flock-view's DDS side: joins the swarm like the monitor does and writes nothing to it. It reads
// `state` (every vehicle), `metrics` (the monitor's, when one runs) and `vehicle_status` (the Tello
// bridge's battery and link); snapshot() is what flock-view pushes to its clients at --rate-hz.

#include "flock/common/app/logging.hpp"
#include "flock/common/app/run_shell.hpp"
#include "flock/common/dds/participant.hpp"
#include "flock/common/dds/validation.hpp"
#include "flock/view/frames.hpp"

#include <flock/common/config.hpp>

#include <expected>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

namespace flock::view {

class ViewNode {
 public:
  static std::expected<std::unique_ptr<ViewNode>, dds::DdsError> create(const dds::ParticipantOptions& dds,
                                                                        const config::Preset& preset);
  ~ViewNode();
  /// The latest states as one snapshot (vehicles heard within 10 s, by id).
  Snapshot snapshot(double now_s, std::int64_t wall_ns, double t_s) const;

 private:
  struct Heard {
    msg::UavState state;
    double rx_s = 0.0;
  };
  explicit ViewNode(const config::Preset& preset);

  config::Preset preset_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<dds::RejectLog> rejects_;
  dds::ValidationLimits limits_;
  mutable std::mutex mutex_;
  std::map<std::uint32_t, Heard> states_;
  std::map<std::uint32_t, msg::VehicleStatus> status_;
  std::optional<std::pair<double, msg::SwarmMetrics>> monitor_metrics_;  ///< (rx_s, sample)
  std::unique_ptr<dds::Participant> participant_;
};

/// The page's hello: the preset's d_t and collision radius, and the leader's path as a polyline
/// (x, y pairs, starting at the origin of the path; the page anchors it at the leader).
common::Json hello_json(const config::Preset& preset);

}  // namespace flock::view
