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
}

ControlOutput MrfController::step(const VehicleState& self, std::span<const VehicleState> neighbours,
                                  const std::optional<VehicleState>& leader, double dt_s) const {
  const MrfParams& p = params_;
  const int n_c = static_cast<int>(candidates_.size());
  ControlOutput out;
  out.candidate_count = n_c;
  if (!finite(self) || !std::isfinite(dt_s) || dt_s <= 0.0) {
    out.valid = false;
    return out;
  }

  const double tp = p.horizon_s;
  const double half_tp2 = 0.5 * tp * tp;
  const double min_gap_m = 2.0 * p.collision_radius_m;
  const bool have_leader = leader.has_value() && finite(*leader);
  const Vec3 leader_velocity = have_leader ? leader->velocity_mps : Vec3::Zero();

  Eigen::MatrixX3d cand(n_c, 3);
  for (int c = 0; c < n_c; ++c) cand.row(c) = candidates_[c].transpose();
  const Col cand_norm = Eigen::Map<const Col>(candidate_norms_.data(), n_c);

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
    nd.allowed = (nd.speed_mps <= p.max_speed_mps + 1e-12).cast<double>();
    if (nd.allowed.sum() == 0.0) {
      Eigen::Index slowest = 0;
      nd.speed_mps.minCoeff(&slowest);
      nd.allowed(slowest) = 1.0;
      nd.braking = true;
    }
    // Unary: Ψ_acc(u, u_last) + Ψ_vel(v', v_l), then the leader pair (Q_leader = 1).
    nd.unary.resize(n_c);
    const Vec3 u_last = s.last_input_mps2;
    for (int c = 0; c < n_c; ++c) {
      nd.unary(c) = std::exp(cand_norm(c) / p.input_scale) +
                    std::exp(angle_between_rad(candidates_[c], u_last) / p.input_turn_scale_rad) +
                    std::exp((vel.row(c).transpose() - leader_velocity).norm() / p.velocity_scale_mps);
    }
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
      const Col theta = detail::fast_acos(cosang.max(-1.0).min(1.0));
      nd.unary += (d < min_gap_m).select(Col::Constant(n_c, p.collision_penalty), psi) +
                  (nd.speed_mps * (tp / p.alignment_scale) * theta).exp();
    }
    nd.q = nd.allowed / nd.allowed.sum();
  }

  // Pair energies, computed once per step: pair[a][b](x, y) is node a's energy for its label x
  // against node b's label y: Ψ_a(d) (or the collision penalty) + Ψ_align(v'_a(x), v'_b(y)).
  std::vector<std::vector<Arr>> pair(n_nodes, std::vector<Arr>(n_nodes));
  const Arr du_x = (half_tp2 * cand.col(0)).array().replicate(1, n_c) -
                   (half_tp2 * cand.col(0)).transpose().array().replicate(n_c, 1);
  const Arr du_y = (half_tp2 * cand.col(1)).array().replicate(1, n_c) -
                   (half_tp2 * cand.col(1)).transpose().array().replicate(n_c, 1);
  Arr du_z;
  if (p.dimension == 3)
    du_z = (half_tp2 * cand.col(2)).array().replicate(1, n_c) -
           (half_tp2 * cand.col(2)).transpose().array().replicate(n_c, 1);
  for (int a = 0; a < n_nodes; ++a) {
    for (int b = a + 1; b < n_nodes; ++b) {
      const Vec3 dc = nodes[a].position_m.row(0).transpose() - nodes[b].position_m.row(0).transpose();
      Arr d2 = (du_x + dc.x()).square() + (du_y + dc.y()).square();
      if (p.dimension == 3) d2 += (du_z + dc.z()).square();
      else d2 += dc.z() * dc.z();
      const Arr d = d2.sqrt();
      Arr psi = -p.attraction_gain * (-d / p.attraction_range_m).exp() +
                p.repulsion_gain * (-d / p.repulsion_range_m).exp();
      psi = (d < min_gap_m).select(p.collision_penalty, psi);
      Arr cosang = (nodes[a].heading * nodes[b].heading.transpose()).array();
      for (int c = 0; c < n_c; ++c) {
        if (nodes[a].speed_mps(c) < kTinyNorm) cosang.row(c).setOnes();
        if (nodes[b].speed_mps(c) < kTinyNorm) cosang.col(c).setOnes();
      }
      const Arr theta = detail::fast_acos(cosang.max(-1.0).min(1.0));
      const double k = tp / p.alignment_scale;
      pair[a][b] = psi + (theta.colwise() * (nodes[a].speed_mps * k)).exp();
      pair[b][a] = psi.transpose() + (theta.transpose().colwise() * (nodes[b].speed_mps * k)).exp();
    }
  }

  // Mean-field sweeps (sequential), log domain: subtract the minimum allowed energy before exp.
  Col energy(n_c);
  out.converged = false;
  for (int it = 1; it <= p.max_iterations; ++it) {
    double max_change = 0.0;
    for (int a = 0; a < n_nodes; ++a) {
      energy = nodes[a].unary;
      for (int b = 0; b < n_nodes; ++b)
        if (b != a) energy += (pair[a][b].matrix() * nodes[b].q.matrix()).array();
      double e_min = std::numeric_limits<double>::infinity();
      for (int c = 0; c < n_c; ++c)
        if (nodes[a].allowed(c) > 0.0) e_min = std::min(e_min, energy(c));
      Col q_new = nodes[a].allowed * (-(energy - e_min)).exp();
      q_new /= q_new.sum();
      max_change = std::max(max_change, (q_new - nodes[a].q).abs().maxCoeff());
      nodes[a].q = q_new;
    }
    out.iterations = it;
    if (max_change < p.convergence_epsilon) {
      out.converged = true;
      break;
    }
  }

  // Final energies of self for the diagnostics and the choice.
  energy = nodes[0].unary;
  for (int b = 1; b < n_nodes; ++b) energy += (pair[0][b].matrix() * nodes[b].q.matrix()).array();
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
  Vec3 v_cmd = self.velocity_mps + u_star * dt_s;
  const double v_norm = v_cmd.norm();
  if (v_norm > p.max_speed_mps) v_cmd *= p.max_speed_mps / v_norm;
  out.input_mps2 = u_star;
  out.velocity_cmd_mps = v_cmd;
  return out;
}

}  // namespace flock::core
