#pragma once
// Vásárhelyi et al. 2018 (Science Robotics) flocking as a velocity controller (algorithm.md §8):
// repulsion, friction-like alignment limited by the braking curve D(r, a, p), self-propulsion,
// and an optional cohesion term beyond r0_coh (SwarmLab's variant). Uses the same neighbours as
// the MRF controller (k-NN + leader). The desired velocity is cut to v_max and returned as v*;
// input_mps2 is the acceleration that command implies, (v* − v)/dt, for effort metrics.
// Sign: robotsim's (v_j − v_i) in the friction term; SwarmLab's code has it flipped.

#include "flock/core/controller.hpp"

#include <expected>

namespace flock::core {

struct VasarhelyiParams {
  double flock_speed_mps = 0.2;        ///< v_flock, self-propulsion speed
  double max_speed_mps = 0.35;         ///< v_max, the output is cut to this
  double repulsion_range_m = 0.5;      ///< r0_rep
  double repulsion_gain_per_s = 1.0;   ///< p_rep
  double friction_range_m = 0.6;       ///< r0_frict
  double friction_gain = 0.3;          ///< C_frict
  double friction_slack_mps = 0.03;    ///< v_frict
  double friction_slope_per_s = 2.0;   ///< p_frict
  double friction_accel_mps2 = 0.5;    ///< a_frict
  double cohesion_range_m = 0.6;       ///< r0_coh; cohesion acts beyond it
  double cohesion_gain_per_s = 0.3;    ///< p_coh; 0 disables cohesion
  double leader_gain = 1.0;            ///< weight of the leader among the neighbours
  std::expected<void, ParamError> validate() const;
};

/// Braking curve D(r, a, p): 0 if r ≤ 0; r·p if 0 < r·p < a/p; sqrt(2ar − a²/p²) otherwise.
double braking_curve(double r_m, double accel_mps2, double slope_per_s);

class VasarhelyiController final : public Controller {
 public:
  static std::expected<VasarhelyiController, ParamError> create(const VasarhelyiParams& params);
  ControlOutput step(const VehicleState& self, std::span<const VehicleState> neighbours,
                     const std::optional<VehicleState>& leader, double dt_s) const override;
  std::string_view name() const override { return "vasarhelyi"; }
  double max_speed_mps() const override { return params_.max_speed_mps; }
  const VasarhelyiParams& params() const { return params_; }

 private:
  explicit VasarhelyiController(const VasarhelyiParams& p) : params_(p) {}
  VasarhelyiParams params_;
};

}  // namespace flock::core
