#include "flock/view/view_node.hpp"

#include "flock/common/app/clock.hpp"
#include "flock/common/dds/convert.hpp"

#include <flock/common/config.hpp>
#include <flock/core/leader_path.hpp>

#include <algorithm>

namespace flock::view {
namespace {
/// Vehicles silent longer than this leave the view (a lost one shows its age until then).
constexpr double kForgetAfterS = 10.0;
/// The monitor's metrics are used while fresher than this; else flock-view computes its own.
constexpr double kMonitorMetricsFreshS = 1.0;
}  // namespace

ViewNode::ViewNode(const config::Preset& preset)
    : preset_(preset), log_(app::make_logger("view")), rejects_(std::make_unique<dds::RejectLog>(log_)) {}

ViewNode::~ViewNode() { dds::close_and_reset(participant_); }

std::expected<std::unique_ptr<ViewNode>, dds::DdsError> ViewNode::create(const dds::ParticipantOptions& dds,
                                                                         const config::Preset& preset) {
  std::unique_ptr<ViewNode> self(new ViewNode(preset));
  auto participant = dds::Participant::create(dds);
  if (!participant) return std::unexpected(participant.error());
  self->participant_ = std::move(*participant);
  ViewNode* raw = self.get();

  dds::ReaderCallbacks<msg::UavState> state_cb;
  state_cb.on_sample = [raw](const msg::UavState& s, const eprosima::fastdds::dds::SampleInfo&) {
    if (auto bad = dds::validate(s, raw->limits_)) return raw->rejects_->reject("state", s.id(), *bad);
    std::lock_guard lock(raw->mutex_);
    raw->states_[s.id()] = Heard{s, app::mono_now_s()};
  };
  if (auto r = self->participant_->make_reader<msg::UavState>(state_cb); !r) return std::unexpected(r.error());
  dds::ReaderCallbacks<msg::SwarmMetrics> metrics_cb;
  metrics_cb.on_sample = [raw](const msg::SwarmMetrics& m, const auto&) {
    std::lock_guard lock(raw->mutex_);
    raw->monitor_metrics_ = std::make_pair(app::mono_now_s(), m);
  };
  if (auto r = self->participant_->make_reader<msg::SwarmMetrics>(metrics_cb); !r) return std::unexpected(r.error());
  dds::ReaderCallbacks<msg::VehicleStatus> status_cb;
  status_cb.on_sample = [raw](const msg::VehicleStatus& v, const auto&) {
    if (v.id() < 1 || v.id() > 254) return;
    std::lock_guard lock(raw->mutex_);
    raw->status_[v.id()] = v;
  };
  if (auto r = self->participant_->make_reader<msg::VehicleStatus>(status_cb); !r) return std::unexpected(r.error());
  return self;
}

Snapshot ViewNode::snapshot(double now_s, std::int64_t wall_ns, double t_s) const {
  Snapshot snap;
  snap.stamp_ns = wall_ns;
  snap.t_s = t_s;
  std::lock_guard lock(mutex_);
  double effort_sum = 0.0;
  int followers = 0;
  for (const auto& [id, h] : states_) {
    const double age = now_s - h.rx_s;
    if (age > kForgetAfterS) continue;
    VehicleView v;
    v.id = static_cast<int>(id);
    v.leader = h.state.role() == msg::ROLE_LEADER;
    v.mode = std::string(failsafe::to_string(dds::from_msg(h.state.mode())));
    v.reason = std::string(failsafe::to_string(dds::from_msg(h.state.reason())));
    v.position_m = dds::to_vec(h.state.position_enu_m());
    v.velocity_mps = dds::to_vec(h.state.velocity_enu_mps());
    for (auto n : h.state.neighbour_ids()) v.neighbour_ids.push_back(static_cast<int>(n));
    v.deadline_misses = h.state.deadline_misses();
    v.samples_rejected = h.state.samples_rejected();
    v.age_s = age;
    if (auto st = status_.find(id); st != status_.end()) {
      v.battery_pct = st->second.battery_pct();
      v.link_ok = st->second.link_ok();
      v.bridge_state = st->second.bridge_state();
    }
    if (!v.leader) {
      effort_sum += dds::to_vec(h.state.last_input_enu_mps2()).norm();
      ++followers;
    }
    snap.vehicles.push_back(std::move(v));
  }
  snap.effort_mps2 = followers > 0 ? effort_sum / followers : 0.0;
  if (monitor_metrics_ && now_s - monitor_metrics_->first <= kMonitorMetricsFreshS) {
    const auto& m = monitor_metrics_->second;
    snap.metrics = core::InstantMetrics{m.order(), m.d_min_m(), m.d_avg_m(), m.d_max_m(), m.unsafe_count() > 0};
    snap.effort_mps2 = m.effort_mps2();
  } else {
    snap.metrics = metrics_of(snap.vehicles, preset_.mrf.collision_radius_m);
  }
  return snap;
}

common::Json hello_json(const config::Preset& preset) {
  common::Json path = common::Json::array();
  if (auto p = core::make_path(preset.scenario.path)) {
    const double span_s = std::max(preset.scenario.duration_s, 1.0);
    for (double t = 0.0; t <= span_s; t += 0.5) {
      const auto at = (*p)->at(t);
      path.push_back({common::json_number(at.position_m.x(), 3), common::json_number(at.position_m.y(), 3)});
    }
  }
  return {{"type", "hello"},
          {"preset", preset.name},
          {"scenario", preset.scenario.name},
          {"desired_distance_m", common::json_number(preset.mrf.desired_distance_m(), 4)},
          {"collision_radius_m", common::json_number(preset.mrf.collision_radius_m, 4)},
          {"leader_path_m", std::move(path)}};
}

}  // namespace flock::view
