#include "flock/core/mrf_controller.hpp"

#include "flock/core/candidates.hpp"
#include "flock/core/detail/fast_math.hpp"
#include "flock/core/potentials.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flock::core {
namespace {

using Arr = Eigen::ArrayXXd;
using Col = Eigen::ArrayXd;

bool finite(const VehicleState& s) {
  return s.position_m.allFinite() && s.velocity_mps.allFinite() && s.last_input_mps2.allFinite();
}

/// One follower node of the local clique: its predicted candidate outcomes and its belief Q.
struct Node {
  Eigen::MatrixX3d position_m;  // C×3 predicted positions
  Eigen::MatrixX3d heading;     // C×3 unit predicted velocities (0 rows where |v'| ≈ 0)
  Col speed_mps;                // |v'| per candidate
  Col allowed;                  // 1 feasible, 0 refused
  Col unary;                    // Ψ_acc + Ψ_vel + leader pair
  Col q;
  bool braking = false;
};

}  // namespace

std::expected<MrfController, ParamError> MrfController::create(const MrfParams& params) {
  if (auto ok = params.validate(); !ok) return std::unexpected(ok.error());
  return MrfController(params);
}

MrfController::MrfController(const MrfParams& params)
    : params_(params), candidates_(make_candidates(params)) {
  candidate_norms_.reserve(candidates_.size());
  for (const auto& c : candidates_) candidate_norms_.push_back(c.norm());
  // Every per-candidate array is padded to a multiple of kPad rows with zero inputs that are never
  // allowed, so Eigen's vector loops run without a scalar tail (the tail's scalar exp dominated).
  constexpr Eigen::Index kPad = 8;
  const auto n_real = static_cast<Eigen::Index>(candidates_.size());
  const Eigen::Index n_c = (n_real + kPad - 1) / kPad * kPad;
  padded_count_ = static_cast<int>(n_c);
  padded_candidates_ = Eigen::MatrixX3d::Zero(n_c, 3);
  padded_norms_ = Eigen::ArrayXd::Zero(n_c);
  real_mask_ = Eigen::ArrayXd::Zero(n_c);
  for (Eigen::Index c = 0; c < n_real; ++c) {
    padded_candidates_.row(c) = candidates_[c].transpose();
    padded_norms_(c) = candidate_norms_[c];
    real_mask_(c) = 1.0;
  }
  input_magnitude_cost_ = (padded_norms_ / params.input_scale).exp();
  // Offsets between two vehicles' predicted positions that come from the inputs alone:
  // offset(x, y) = t_p²/2 · (u_x − u_y), per axis. They are the same for every pair and step.
  const double half_tp2 = 0.5 * params.horizon_s * params.horizon_s;
  const Eigen::ArrayXd ux = half_tp2 * padded_candidates_.col(0).array();
  const Eigen::ArrayXd uy = half_tp2 * padded_candidates_.col(1).array();
  const Eigen::ArrayXd uz = half_tp2 * padded_candidates_.col(2).array();
  offset_x_m_ = (ux.replicate(1, n_c) - ux.transpose().replicate(n_c, 1)).cast<float>();
  offset_y_m_ = (uy.replicate(1, n_c) - uy.transpose().replicate(n_c, 1)).cast<float>();
  offset_z_m_ = (uz.replicate(1, n_c) - uz.transpose().replicate(n_c, 1)).cast<float>();
}

ControlOutput MrfController::step(const VehicleState& self, std::span<const VehicleState> neighbours,
                                  const std::optional<VehicleState>& leader, double dt_s) const {
  const MrfParams& p = params_;
  const int n_c = padded_count_;
  const int n_real = static_cast<int>(candidates_.size());
  ControlOutput out;
  out.candidate_count = n_real;
  if (!finite(self) || !std::isfinite(dt_s) || dt_s <= 0.0) {
    out.valid = false;
    return out;
  }

  const double tp = p.horizon_s;
  const double half_tp2 = 0.5 * tp * tp;
  const double min_gap_m = 2.0 * p.collision_radius_m;
  const bool have_leader = leader.has_value() && finite(*leader);
  const Vec3 leader_velocity = have_leader ? leader->velocity_mps : Vec3::Zero();

  const Eigen::MatrixX3d& cand = padded_candidates_;
  const Col& cand_norm = padded_norms_;

  std::vector<const VehicleState*> members{&self};
  for (const auto& n : neighbours)
    if (finite(n) && n.id != self.id) members.push_back(&n);
  const int n_nodes = static_cast<int>(members.size());

  Vec3 leader_pos_pred = Vec3::Zero(), leader_vel_pred = Vec3::Zero();
  if (have_leader) {
    const auto pr = predict(leader->position_m, leader->velocity_mps, leader->last_input_mps2, tp);
    leader_pos_pred = pr.position_m;
    leader_vel_pred = pr.velocity_mps;
  }

  std::vector<Node> nodes(n_nodes);
  for (int a = 0; a < n_nodes; ++a) {
    const VehicleState& s = *members[a];
    Node& nd = nodes[a];
    const Vec3 base_p = s.position_m + tp * s.velocity_mps;
    nd.position_m = (half_tp2 * cand).rowwise() + base_p.transpose();
    Eigen::MatrixX3d vel = (tp * cand).rowwise() + s.velocity_mps.transpose();
    nd.speed_mps = vel.rowwise().norm().array();
    nd.heading = vel;
    for (int c = 0; c < n_c; ++c) {
      if (nd.speed_mps(c) < kTinyNorm) nd.heading.row(c).setZero();
      else nd.heading.row(c) /= nd.speed_mps(c);
    }
    nd.allowed = (nd.speed_mps <= p.max_speed_mps + 1e-12).cast<double>() * real_mask_;
    if (nd.allowed.sum() == 0.0) {
      Eigen::Index slowest = 0;
      nd.speed_mps.head(n_real).minCoeff(&slowest);
      nd.allowed(slowest) = 1.0;
      nd.braking = true;
    }
    // Unary: Ψ_acc(u, u_last) + Ψ_vel(v', v_l), then the leader pair (Q_leader = 1).
    const Vec3 u_last = s.last_input_mps2;
    const double u_last_norm = u_last.norm();
    Col turn_cos = Col::Ones(n_c);
    if (u_last_norm >= kTinyNorm) {
      turn_cos = (cand * (u_last / u_last_norm)).array() / cand_norm.max(kTinyNorm);
      turn_cos = (cand_norm < kTinyNorm).select(1.0, turn_cos.max(-1.0).min(1.0));
    }
    const Col speed_error = (vel.rowwise() - leader_velocity.transpose()).rowwise().norm().array();
    Col turn_rad(n_c);
    detail::fast_acos(turn_cos, turn_rad);
    nd.unary = input_magnitude_cost_ + (turn_rad / p.input_turn_scale_rad).exp() +
               (speed_error / p.velocity_scale_mps).exp();
    if (have_leader) {
      const Col d = (nd.position_m.rowwise() - leader_pos_pred.transpose()).rowwise().norm().array();
      const Col psi = -p.attraction_gain * (-d / p.attraction_range_m).exp() +
                      p.repulsion_gain * (-d / p.repulsion_range_m).exp();
      const double lv = leader_vel_pred.norm();
      Col cosang = Col::Ones(n_c);
      if (lv >= kTinyNorm) {
        cosang = (nd.heading * (leader_vel_pred / lv)).array();
        for (int c = 0; c < n_c; ++c)
          if (nd.speed_mps(c) < kTinyNorm) cosang(c) = 1.0;
      }
      cosang = cosang.max(-1.0).min(1.0);
      Col theta(n_c);
      detail::fast_acos(cosang, theta);
      nd.unary += (d < min_gap_m).select(Col::Constant(n_c, p.collision_penalty), psi) +
                  (nd.speed_mps * (tp / p.alignment_scale) * theta).exp();
    }
    nd.q = nd.allowed / nd.allowed.sum();
  }

  // Pair energies, computed once per step. For a < b, fwd(x, y) is node a's energy for its label
  // x against node b's label y, Ψ_a(d) (or the collision penalty) + Ψ_align(v'_a(x), v'_b(y));
  // bwd(x, y) is node b's energy for y against x (the same Ψ_a, alignment scaled by |v'_b(y)|).
  // Built column by column into per-thread buffers, so a step allocates nothing once warm.
  // Pair energies are kept in single precision: |Ψ| is O(10) and label differences O(1e-2), far
  // above float resolution, and it doubles the vector width of the exp-heavy loop.
  using ArrF = Eigen::ArrayXXf;
  using ColF = Eigen::ArrayXf;
  thread_local std::vector<ArrF> fwd, bwd;
  const int n_pairs = n_nodes * (n_nodes - 1) / 2;
  if (static_cast<int>(fwd.size()) < n_pairs) {
    fwd.resize(n_pairs);
    bwd.resize(n_pairs);
  }
  auto pair_index = [n_nodes](int a, int b) { return a * n_nodes - a * (a + 1) / 2 + (b - a - 1); };
  const float align_k = static_cast<float>(tp / p.alignment_scale);
  const float gain_a = static_cast<float>(p.attraction_gain), gain_r = static_cast<float>(p.repulsion_gain);
  const float inv_range_a = static_cast<float>(1.0 / p.attraction_range_m);
  const float inv_range_r = static_cast<float>(1.0 / p.repulsion_range_m);
  const float gap = static_cast<float>(min_gap_m), penalty = static_cast<float>(p.collision_penalty);
  thread_local std::vector<Eigen::MatrixX3f> heading_f;
  thread_local std::vector<ArrF> row_scale, col_scale;  // |v'|·t_p/k_l along rows / columns
  thread_local std::vector<Eigen::ArrayX<bool>> still;
  heading_f.resize(n_nodes);
  row_scale.resize(n_nodes);
  col_scale.resize(n_nodes);
  still.resize(n_nodes);
  for (int a = 0; a < n_nodes; ++a) {
    heading_f[a] = nodes[a].heading.cast<float>();
    const ColF scale = nodes[a].speed_mps.cast<float>() * align_k;
    // Column by column: a dynamic replicate() indexes with a modulo per element (idiv), which
    // once cost more than every exp of the step.
    row_scale[a].resize(n_c, n_c);
    col_scale[a].resize(n_c, n_c);
    for (int y = 0; y < n_c; ++y) {
      row_scale[a].col(y) = scale;
      col_scale[a].col(y).setConstant(scale(y));
    }
    still[a] = nodes[a].speed_mps < kTinyNorm;
  }
  thread_local ArrF dist, psi, cosang, theta;
  for (int a = 0; a < n_nodes; ++a) {
    for (int b = a + 1; b < n_nodes; ++b) {
      ArrF& F = fwd[pair_index(a, b)];
      ArrF& B = bwd[pair_index(a, b)];
      const Eigen::Vector3f dc =
          (nodes[a].position_m.row(0) - nodes[b].position_m.row(0)).transpose().cast<float>();
      if (p.dimension == 3)
        dist = ((offset_x_m_ + dc.x()).square() + (offset_y_m_ + dc.y()).square() +
                (offset_z_m_ + dc.z()).square()).sqrt();
      else
        dist = ((offset_x_m_ + dc.x()).square() + (offset_y_m_ + dc.y()).square() + dc.z() * dc.z()).sqrt();
      psi = gain_r * (-dist * inv_range_r).exp() - gain_a * (-dist * inv_range_a).exp();
      psi += detail::step_below(dist, gap) * (penalty - psi);
      cosang.matrix().noalias() = heading_f[a].lazyProduct(heading_f[b].transpose());
      for (int c = 0; c < n_c; ++c) {
        if (still[a](c)) cosang.row(c).setOnes();
        if (still[b](c)) cosang.col(c).setOnes();
      }
      detail::fast_acos(cosang, theta);  // clamps |cos| ≤ 1 itself
      F = psi + (theta * row_scale[a]).exp();
      B = psi + (theta * col_scale[b]).exp();
    }
  }
  std::vector<Eigen::VectorXf> q_f(n_nodes);
  for (int a = 0; a < n_nodes; ++a) q_f[a] = nodes[a].q.cast<float>().matrix();
  Eigen::VectorXf partial(n_c);
  auto add_pair_energies = [&](int a, Col& energy) {
    for (int b = 0; b < n_nodes; ++b) {
      if (b == a) continue;
      if (a < b) partial.noalias() = fwd[pair_index(a, b)].matrix() * q_f[b];
      else partial.noalias() = bwd[pair_index(b, a)].matrix().transpose() * q_f[b];
      energy += partial.array().cast<double>();
    }
  };

  // Mean-field sweeps (sequential), log domain: subtract the minimum allowed energy before exp.
  Col energy(n_c);
  out.converged = false;
  for (int it = 1; it <= p.max_iterations; ++it) {
    double max_change = 0.0;
    for (int a = 0; a < n_nodes; ++a) {
      energy = nodes[a].unary;
      add_pair_energies(a, energy);
      double e_min = std::numeric_limits<double>::infinity();
      for (int c = 0; c < n_c; ++c)
        if (nodes[a].allowed(c) > 0.0) e_min = std::min(e_min, energy(c));
      Col q_new = nodes[a].allowed * (-(energy - e_min)).exp();
      q_new /= q_new.sum();
      max_change = std::max(max_change, (q_new - nodes[a].q).abs().maxCoeff());
      nodes[a].q = q_new;
      q_f[a] = q_new.cast<float>().matrix();
    }
    out.iterations = it;
    if (max_change < p.convergence_epsilon) {
      out.converged = true;
      break;
    }
  }

  // Final energies of self for the diagnostics and the choice.
  energy = nodes[0].unary;
  add_pair_energies(0, energy);
  // argmax Q_self; candidates are ordered by |u| (zero first), so the first label within a
  // relative 1e-12 of the best is the tie-break "smaller |u|, then lower index".
  const Col& q0 = nodes[0].q;
  const double q_best = q0.maxCoeff();
  int chosen = 0;
  for (int c = 0; c < n_c; ++c) {
    if (nodes[0].allowed(c) > 0.0 && q0(c) >= q_best * (1.0 - 1e-12)) {
      chosen = c;
      break;
    }
  }
  out.chosen_index = chosen;
  out.chosen_energy = energy(chosen);
  out.braking = nodes[0].braking;
  out.feasible_count = static_cast<int>(nodes[0].allowed.sum());

  Vec3 u_star = (1.0 - p.smoothing) * self.last_input_mps2 + p.smoothing * candidates_[chosen];
  const double u_norm = u_star.norm();
  if (u_norm > p.max_input_mps2) u_star *= p.max_input_mps2 / u_norm;
  const double lead_s = p.command_lead_s > 0.0 ? p.command_lead_s : dt_s;
  Vec3 v_cmd = self.velocity_mps + u_star * lead_s;
  const double v_norm = v_cmd.norm();
  if (v_norm > p.max_speed_mps) v_cmd *= p.max_speed_mps / v_norm;
  out.input_mps2 = u_star;
  out.velocity_cmd_mps = v_cmd;
  return out;
}

}  // namespace flock::core
