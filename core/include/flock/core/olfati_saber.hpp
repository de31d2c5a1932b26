#pragma once
// Olfati-Saber 2006 (IEEE TAC), Algorithm 2: flocking with a navigational feedback. α-terms on the
// σ-norm with the bump function ρ_h and the action function φ_α (gradient + velocity consensus),
// over the same neighbours as the MRF controller (k-NN + leader, the leader counted as an
// α-neighbour so it is kept at distance too), and the leader as the γ-agent:
//   u_i = Σ φ_α(‖q_j − q_i‖_σ)·n_ij + Σ a_ij·(p_j − p_i) − c1·(q_i − q_r) − c2·(p_i − p_r).
// The acceleration is cut to max_input_mps2, then v* = v + u·dt is cut to v_max.

#include "flock/core/controller.hpp"

#include <expected>

namespace flock::core {

struct OlfatiSaberParams {
  double desired_distance_m = 0.5165;  ///< d (lattice spacing)
  double range_ratio = 1.2;            ///< r = ratio·d, interaction range of the α-terms
  double sigma_epsilon = 0.1;          ///< ε of the σ-norm
  double bump_h = 0.2;                 ///< h of the bump function ρ_h
  double phi_a = 5.0;                  ///< a of φ (0 < a ≤ b)
  double phi_b = 5.0;                  ///< b of φ
  double gradient_gain = 1.0;          ///< weight of the gradient term
  double consensus_gain = 1.0;         ///< weight of the velocity-consensus term
  double leader_position_gain = 0.1;   ///< c1 (1/s²)
  double leader_velocity_gain = 0.6;   ///< c2 (1/s)
  double max_input_mps2 = 2.0;
  double max_speed_mps = 0.35;
  std::expected<void, ParamError> validate() const;
};

/// σ-norm ‖z‖_σ = (sqrt(1 + ε‖z‖²) − 1)/ε.
double sigma_norm(const Vec3& z, double epsilon);
/// Bump ρ_h(z): 1 on [0, h), ½(1 + cos(π(z − h)/(1 − h))) on [h, 1], 0 beyond.
double bump(double z, double h);

class OlfatiSaberController final : public Controller {
 public:
  static std::expected<OlfatiSaberController, ParamError> create(const OlfatiSaberParams& params);
  ControlOutput step(const VehicleState& self, std::span<const VehicleState> neighbours,
                     const std::optional<VehicleState>& leader, double dt_s) const override;
  std::string_view name() const override { return "olfati-saber"; }
  double max_speed_mps() const override { return params_.max_speed_mps; }

 private:
  explicit OlfatiSaberController(const OlfatiSaberParams& p) : params_(p) {}
  OlfatiSaberParams params_;
};

}  // namespace flock::core
