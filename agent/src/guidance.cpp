#include "flock/agent/guidance.hpp"

#include <flock/core/neighbours.hpp>
#include <flock/experiment/experiment.hpp>

namespace flock::agent {
namespace {

class FollowerGuidance final : public Guidance {
 public:
  FollowerGuidance(std::unique_ptr<core::Controller> c, int k, double radius, bool leader_within_k)
      : controller_(std::move(c)), k_(k), radius_(radius), leader_within_k_(leader_within_k) {}

  GuidanceOutput step(const core::VehicleState& self, std::span<const core::VehicleState> others,
                      std::span<const core::Vec3>, bool with_leader, double, double dt_s) override {
    const auto sel = core::select_neighbours(self, others, k_, radius_, leader_within_k_);
    std::optional<core::VehicleState> leader;
    if (with_leader && sel.has_leader) leader = sel.leader;
    const auto out = controller_->step(self, sel.followers, leader, dt_s);
    GuidanceOutput g;
    g.velocity_cmd_mps = out.velocity_cmd_mps;
    g.input_mps2 = out.input_mps2;
    g.valid = out.valid;
    for (const auto& n : sel.followers) g.neighbour_ids.push_back(n.id);
    if (sel.has_leader) g.neighbour_ids.push_back(sel.leader.id);
    return g;
  }

 private:
  std::unique_ptr<core::Controller> controller_;
  int k_;
  double radius_;
  bool leader_within_k_;
};

class LeaderGuidance final : public Guidance {
 public:
  LeaderGuidance(std::unique_ptr<core::LeaderPath> path, double gain, double v_max, double lead_s,
                 core::SeparationGuard guard)
      : path_(std::move(path)), gain_(gain), v_max_(v_max), lead_s_(lead_s), guard_(guard) {}

  void on_resume(const core::VehicleState& self, double now_s) override {
    last_s_ = now_s;
    if (!anchored_) {
      offset_ = self.position_m - path_->at(0.0).position_m;
      offset_.z() = 0.0;
      anchored_ = true;
    }
  }

  GuidanceOutput step(const core::VehicleState& self, std::span<const core::VehicleState>,
                      std::span<const core::Vec3> passive_positions_m, bool, double now_s, double dt_s) override {
    if (!anchored_) on_resume(self, now_s);
    path_time_s_ += std::clamp(now_s - last_s_, 0.0, 2.0 * dt_s);
    last_s_ = now_s;
    const auto ref = path_->at(path_time_s_);
    core::Vec3 target = ref.position_m + offset_;
    target.z() = self.position_m.z();
    core::Vec3 ref_velocity = ref.velocity_mps;
    ref_velocity.z() = 0.0;
    const auto c = core::track_leader_path({target, ref_velocity}, self.position_m, self.velocity_mps, gain_,
                                           v_max_, lead_s_ > 0.0 ? lead_s_ : dt_s, passive_positions_m, guard_);
    GuidanceOutput g;
    g.velocity_cmd_mps = c.velocity_cmd_mps;
    g.input_mps2 = c.input_mps2;
    return g;
  }

 private:
  std::unique_ptr<core::LeaderPath> path_;
  double gain_, v_max_, lead_s_;
  core::SeparationGuard guard_;
  bool anchored_ = false;
  core::Vec3 offset_ = core::Vec3::Zero();
  double path_time_s_ = 0.0;
  double last_s_ = 0.0;
};

}  // namespace

std::expected<std::unique_ptr<Guidance>, std::string> make_follower_guidance(const config::Preset& preset,
                                                                             const std::string& controller) {
  auto c = experiment::make_controller(preset, controller.empty() ? preset.controller : controller);
  if (!c) return std::unexpected(c.error());
  return std::make_unique<FollowerGuidance>(std::move(*c), preset.mrf.k_neighbours, preset.mrf.sensing_radius_m,
                                            preset.mrf.leader_within_k);
}

std::expected<std::unique_ptr<Guidance>, std::string> make_leader_guidance(const config::Preset& preset,
                                                                           double gain) {
  auto path = core::make_path(preset.scenario.path);
  if (!path) return std::unexpected("leader path: " + path.error());
  // The leader stops closing in on a passive airframe 10 cm beyond the collision distance 2·r_coll,
  // and approaches it at most at (gap beyond that)/1 s: at 0.2 m/s that starts 0.2 m further out,
  // which covers the Tello model's 0.3 s delay + 0.35 s lag (about 0.13 m at 0.2 m/s).
  const core::SeparationGuard guard{2.0 * preset.mrf.collision_radius_m + 0.1, 1.0};
  return std::make_unique<LeaderGuidance>(std::move(*path), gain, preset.mrf.max_speed_mps,
                                          preset.mrf.command_lead_s, guard);
}

}  // namespace flock::agent
