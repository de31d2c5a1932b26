#pragma once
// The paper's MRF predictive flocking controller (algorithm.md §3–§6).
// For follower i it builds the clique {i} ∪ N_i ∪ {leader}, predicts every follower node's
// candidate set from that node's own state, evaluates unary (input, velocity) and pair
// (attraction–repulsion with the hard 2·r_coll constraint, alignment) energies once, runs
// mean-field updates in the log domain until max |ΔQ| < ε or the cap, picks argmax Q_i (ties: the
// smaller |u|, then the lower index), smooths, clamps, and returns u* and v* = v + u*·Δt.
// Sign: the paper's eq. (criterion) prints +ΣQΨ_a, which rewards collisions and contradicts its
// eq. (probdst); we use −ΣQ(Ψ_a + Ψ_align) throughout.
// Stateless and thread-compatible: step() is const; scratch buffers live per call.

#include "flock/core/controller.hpp"
#include "flock/core/mrf_params.hpp"

#include <Eigen/Core>

#include <expected>
#include <memory>
#include <vector>

namespace flock::core {

class MrfController final : public Controller {
 public:
  static std::expected<MrfController, ParamError> create(const MrfParams& params);

  ControlOutput step(const VehicleState& self, std::span<const VehicleState> neighbours,
                     const std::optional<VehicleState>& leader, double dt_s) const override;
  std::string_view name() const override { return "mrf"; }
  double max_speed_mps() const override { return params_.max_speed_mps; }

  const MrfParams& params() const { return params_; }
  const std::vector<Vec3>& candidates() const { return candidates_; }

 private:
  explicit MrfController(const MrfParams& params);
  MrfParams params_;
  std::vector<Vec3> candidates_;
  std::vector<double> candidate_norms_;
  int padded_count_ = 0;                                  // candidates rounded up to 8
  Eigen::MatrixX3d padded_candidates_;                    // padded_count_ × 3, pads are zero
  Eigen::ArrayXd padded_norms_;                           // |u| per padded candidate
  Eigen::ArrayXd real_mask_;                              // 1 for real candidates, 0 for pads
  Eigen::ArrayXd input_magnitude_cost_;                   // exp(|u|/k_c) per candidate
  Eigen::ArrayXXf offset_x_m_, offset_y_m_, offset_z_m_;  // t_p²/2·(u_x − u_y) per axis
};

}  // namespace flock::core
