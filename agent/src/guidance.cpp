#include "flock/agent/guidance.hpp"

#include <flock/core/neighbours.hpp>
#include <flock/experiment/experiment.hpp>

namespace flock::agent {
namespace {

class FollowerGuidance final : public Guidance {
 public:
  FollowerGuidance(std::unique_ptr<core::Controller> c, int k, double radius)
      : controller_(std::move(c)), k_(k), radius_(radius) {}

  GuidanceOutput step(const core::VehicleState& self, std::span<const core::VehicleState> others,
                      bool with_leader, double, double dt_s) override {
    const auto sel = core::select_neighbours(self, others, k_, radius_);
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
};

class LeaderGuidance final : public Guidance {
 public:
  LeaderGuidance(std::unique_ptr<core::LeaderPath> path, double gain, double v_max)
      : path_(std::move(path)), gain_(gain), v_max_(v_max) {}

  void on_resume(const core::VehicleState& self, double now_s) override {
    last_s_ = now_s;
    if (!anchored_) {
      offset_ = self.position_m - path_->at(0.0).position_m;
      offset_.z() = 0.0;
      anchored_ = true;
    }
  }

  GuidanceOutput step(const core::VehicleState& self, std::span<const core::VehicleState>, bool, double now_s,
                      double dt_s) override {
    if (!anchored_) on_resume(self, now_s);
    path_time_s_ += std::clamp(now_s - last_s_, 0.0, 2.0 * dt_s);
    last_s_ = now_s;
    const auto ref = path_->at(path_time_s_);
    core::Vec3 target = ref.position_m + offset_;
    target.z() = self.position_m.z();
    core::Vec3 v = ref.velocity_mps + gain_ * (target - self.position_m);
    v.z() = 0.0;
    if (v.norm() > v_max_) v *= v_max_ / v.norm();
    GuidanceOutput g;
    g.velocity_cmd_mps = v;
    g.input_mps2 = dt_s > 0 ? core::Vec3((v - self.velocity_mps) / dt_s) : core::Vec3::Zero();
    return g;
  }

 private:
  std::unique_ptr<core::LeaderPath> path_;
  double gain_, v_max_;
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
  return std::make_unique<FollowerGuidance>(std::move(*c), preset.mrf.k_neighbours, preset.mrf.sensing_radius_m);
}

std::expected<std::unique_ptr<Guidance>, std::string> make_leader_guidance(const config::Preset& preset,
                                                                           double gain) {
  auto path = core::make_path(preset.scenario.path);
  if (!path) return std::unexpected("leader path: " + path.error());
  return std::make_unique<LeaderGuidance>(std::move(*path), gain, preset.mrf.max_speed_mps);
}

}  // namespace flock::agent
