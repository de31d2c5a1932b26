#include "flock/core/guidance.hpp"

#include "flock/core/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flock::core {
namespace {

class FollowerGuidance final : public Guidance {
 public:
  FollowerGuidance(std::unique_ptr<Controller> c, const FollowerGuidanceParams& p)
      : controller_(std::move(c)), params_(p) {}

  Role role() const override { return Role::kFollower; }

  std::optional<GuidanceOutput> hold(const VehicleState& self, std::span<const VehicleState> others,
                                     const std::optional<VehicleState>& last_known_leader, double now_s,
                                     double dt_s) override {
    held_.assign(others.begin(), others.end());
    bool have = false;
    for (auto& n : held_) {
      if (n.role != Role::kLeader) continue;
      n.velocity_mps.setZero();
      n.last_input_mps2.setZero();
      have = true;
    }
    if (!have && last_known_leader) {
      const auto obstacle = std::find_if(held_.begin(), held_.end(),
                                         [&](const VehicleState& n) { return n.id == last_known_leader->id; });
      if (obstacle != held_.end()) {
        obstacle->role = Role::kLeader;  // already in as a stationary obstacle, at its pose
      } else {
        VehicleState n = *last_known_leader;
        n.role = Role::kLeader;
        n.velocity_mps.setZero();
        n.last_input_mps2.setZero();
        held_.push_back(n);
      }
    }
    return step(self, held_, {}, now_s, dt_s);
  }

  GuidanceOutput step(const VehicleState& self, std::span<const VehicleState> others, std::span<const Vec3>,
                      double, double dt_s) override {
    const auto sel = select_neighbours(self, others, params_.k_neighbours, params_.sensing_radius_m,
                                       params_.leader_within_k);
    std::optional<VehicleState> leader;
    if (sel.has_leader) leader = sel.leader;
    const auto out = controller_->step(self, sel.followers, leader, dt_s);
    GuidanceOutput g;
    g.velocity_cmd_mps = out.velocity_cmd_mps;
    g.input_mps2 = out.input_mps2;
    g.valid = out.valid;
    g.braking = out.braking;
    g.neighbour_ids.reserve(sel.followers.size() + 1);
    for (const auto& n : sel.followers) g.neighbour_ids.push_back(n.id);
    if (sel.has_leader) g.neighbour_ids.push_back(sel.leader.id);
    return g;
  }

 private:
  std::unique_ptr<Controller> controller_;
  FollowerGuidanceParams params_;
  std::vector<VehicleState> held_;  ///< scratch: the others with the leader made stationary
};

class LeaderGuidance final : public Guidance {
 public:
  LeaderGuidance(std::unique_ptr<LeaderPath> path, const LeaderGuidanceParams& p) : path_(std::move(path)), p_(p) {}

  Role role() const override { return Role::kLeader; }

  void on_resume(const VehicleState& self, double now_s) override {
    last_s_ = now_s;
    if (!anchored_) {
      offset_m_ = self.position_m - path_->at(0.0).position_m;
      offset_m_.z() = 0.0;
      anchored_ = true;
    }
  }

  GuidanceOutput step(const VehicleState& self, std::span<const VehicleState> others,
                      std::span<const Vec3> passive_positions_m, double now_s, double dt_s) override {
    if (!anchored_) on_resume(self, now_s);
    // The path clock advances with the guided time, at most two periods per step (a stalled
    // process does not jump ahead on its path).
    path_time_s_ += std::clamp(now_s - last_s_, 0.0, 2.0 * dt_s);
    last_s_ = now_s;
    const auto ref = path_->at(path_time_s_);
    Vec3 target = ref.position_m + offset_m_;
    target.z() = self.position_m.z();
    Vec3 ref_velocity = ref.velocity_mps;
    ref_velocity.z() = 0.0;
    const double lead_s = p_.command_lead_s > 0.0 ? p_.command_lead_s : dt_s;
    // No potential steers the leader: it yields to whoever it would run into (a follower ahead
    // that cannot get out of the way in time), relative to that vehicle's motion.
    moving_.clear();
    for (const auto& o : others)
      if (o.id != self.id) moving_.push_back({o.position_m, o.velocity_mps});
    const auto c = track_leader_path({target, ref_velocity}, self.position_m, self.velocity_mps,
                                     p_.position_gain_per_s, p_.max_speed_mps, lead_s, passive_positions_m, p_.guard,
                                     moving_);
    GuidanceOutput g;
    g.velocity_cmd_mps = c.velocity_cmd_mps;
    g.input_mps2 = c.input_mps2;
    return g;
  }

 private:
  std::unique_ptr<LeaderPath> path_;
  LeaderGuidanceParams p_;
  bool anchored_ = false;
  Vec3 offset_m_ = Vec3::Zero();
  double path_time_s_ = 0.0;
  double last_s_ = 0.0;
  std::vector<Airframe> moving_;  ///< scratch: the others as the guard sees them
};

}  // namespace

VehicleState predict_neighbour(const VehicleState& neighbour, double lag_s, double dt_s) {
  const double t = std::max(lag_s, 0.0);
  VehicleState n = neighbour;
  n.position_m += n.velocity_mps * t + 0.5 * t * t * n.last_input_mps2;
  n.velocity_mps += n.last_input_mps2 * std::min(t, dt_s);
  return n;
}

std::unique_ptr<Guidance> make_follower_guidance(std::unique_ptr<Controller> controller,
                                                 const FollowerGuidanceParams& params) {
  if (!controller) throw std::invalid_argument("make_follower_guidance: null controller");
  return std::make_unique<FollowerGuidance>(std::move(controller), params);
}

std::expected<std::unique_ptr<Guidance>, std::string> make_leader_guidance(const PathParams& path,
                                                                           const LeaderGuidanceParams& params) {
  if (!(std::isfinite(params.position_gain_per_s) && params.position_gain_per_s >= 0.0))
    return std::unexpected("leader position_gain_per_s must be finite and >= 0");
  if (!(std::isfinite(params.max_speed_mps) && params.max_speed_mps > 0.0))
    return std::unexpected("leader max_speed_mps must be finite and > 0");
  if (!(std::isfinite(params.command_lead_s) && params.command_lead_s >= 0.0))
    return std::unexpected("leader command_lead_s must be finite and >= 0");
  auto p = make_path(path);
  if (!p) return std::unexpected("leader path: " + p.error());
  return std::make_unique<LeaderGuidance>(std::move(*p), params);
}

}  // namespace flock::core
