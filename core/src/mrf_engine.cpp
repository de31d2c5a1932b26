// The MRF step (see mrf_engine.hpp), and its entry in the variant table (mrf_isa.hpp).
#include "mrf_engine.hpp"

#include "flock/core/candidates.hpp"
#include "flock/core/detail/fast_math.hpp"
#include "flock/core/detail/mrf_isa.hpp"
#include "flock/core/potentials.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <type_traits>

#if !defined(FLOCK_MRF_OPS) || !defined(FLOCK_MRF_ISA_NAME)
#error "FLOCK_MRF_OPS and FLOCK_MRF_ISA_NAME name this variant (core/CMakeLists.txt)"
#endif

namespace flock::core::detail {
namespace {

bool finite(const VehicleState& s) {
  return s.position_m.allFinite() && s.velocity_mps.allFinite() && s.last_input_mps2.allFinite();
}

}  // namespace

MrfEngine::MrfEngine(const MrfParams& params, std::vector<Vec3> candidates)
    : params_(params), candidates_(std::move(candidates)) {
  // Every per-candidate array is padded to a multiple of kPad rows with zero inputs that are never
  // allowed, so Eigen's vector loops run without a scalar tail (the tail's scalar exp dominated).
  const auto n_real = static_cast<Eigen::Index>(candidates_.size());
  const Eigen::Index n_c = (n_real + kPad - 1) / kPad * kPad;
  padded_count_ = static_cast<int>(n_c);
  padded_candidates_ = Eigen::MatrixX3d::Zero(n_c, 3);
  padded_norms_ = Eigen::ArrayXd::Zero(n_c);
  real_mask_ = Eigen::ArrayXd::Zero(n_c);
  for (Eigen::Index c = 0; c < n_real; ++c) {
    padded_candidates_.row(c) = candidates_[c].transpose();
    padded_norms_(c) = candidates_[c].norm();
    real_mask_(c) = 1.0;
  }
  input_magnitude_cost_ = input_magnitude_cost(params, padded_norms_);
  // A label's predicted position is the vehicle's base p + v·t_p plus t_p²/2·u, the same offset
  // for every vehicle and step (pair_energies takes two positions' difference from these).
  const double half_tp2 = 0.5 * params.horizon_s * params.horizon_s;
  input_offset_m_ = half_tp2 * padded_candidates_.array();
  input_offset_f_m_ = input_offset_m_.cast<float>();
}

Eigen::ArrayXd MrfEngine::belief(int node) const {
  return ws_.nodes.at(static_cast<std::size_t>(node)).q.head(static_cast<Eigen::Index>(candidates_.size()));
}

ControlOutput MrfEngine::step(const VehicleState& self, std::span<const VehicleState> neighbours,
                                  const std::optional<VehicleState>& leader, double dt_s) const {
  ControlOutput out;
  out.candidate_count = static_cast<int>(candidates_.size());
  ws_.node_count = 0;
  if (!finite(self) || !std::isfinite(dt_s) || dt_s <= 0.0) {
    out.valid = false;
    return out;
  }
  const LeaderNode leader_node = predict_leader(leader);
  gather_clique(self, neighbours);
  for (int a = 0; a < ws_.node_count; ++a) {
    Node& nd = ws_.nodes[a];
    predict_candidates(*ws_.members[a], nd);
    unary_energies(*ws_.members[a], leader_node, nd);
    gather_live(nd);
  }
  pair_energies();
  mean_field(out);
  choose(self, dt_s, out);
  return out;
}

MrfEngine::LeaderNode MrfEngine::predict_leader(const std::optional<VehicleState>& leader) const {
  LeaderNode ln;
  if (!leader.has_value() || !finite(*leader)) return ln;
  const auto pr = predict(leader->position_m, leader->velocity_mps, leader->last_input_mps2, params_.horizon_s);
  ln.present = true;
  ln.velocity_mps = leader->velocity_mps;
  ln.predicted_position_m = pr.position_m;
  ln.predicted_velocity_mps = pr.velocity_mps;
  return ln;
}

void MrfEngine::gather_clique(const VehicleState& self, std::span<const VehicleState> neighbours) const {
  ws_.members.assign(1, &self);
  for (const auto& n : neighbours)
    if (finite(n) && n.id != self.id) ws_.members.push_back(&n);
  ws_.node_count = static_cast<int>(ws_.members.size());
  if (ws_.nodes.size() < ws_.members.size()) ws_.nodes.resize(ws_.members.size());
}

/// Predicted outcome of every candidate (p' = p + v·t_p + u·t_p²/2, v' = v + u·t_p) and the
/// feasibility rule |v'| ≤ v_max; with none feasible, the slowest candidate alone (braking).
void MrfEngine::predict_candidates(const VehicleState& s, Node& nd) const {
  const int n_c = padded_count_;
  const int n_real = static_cast<int>(candidates_.size());
  const double tp = params_.horizon_s;
  const double half_tp2 = 0.5 * tp * tp;
  const Vec3 base_p = s.position_m + tp * s.velocity_mps;
  nd.position_m = (half_tp2 * padded_candidates_).rowwise() + base_p.transpose();
  nd.velocity_mps = (tp * padded_candidates_).rowwise() + s.velocity_mps.transpose();
  nd.speed_mps = nd.velocity_mps.rowwise().norm().array();
  nd.heading = nd.velocity_mps;
  for (int c = 0; c < n_c; ++c) {
    if (nd.speed_mps(c) < kTinyNorm) nd.heading.row(c).setZero();
    else nd.heading.row(c) /= nd.speed_mps(c);
  }
  nd.allowed = (nd.speed_mps <= params_.max_speed_mps + 1e-12).cast<double>() * real_mask_;
  nd.braking = false;
  if (nd.allowed.sum() == 0.0) {
    Eigen::Index slowest = 0;
    nd.speed_mps.head(n_real).minCoeff(&slowest);
    nd.allowed(slowest) = 1.0;
    nd.braking = true;
  }
}

/// The node's allowed labels in order, padded with refused ones (Q = 0) to a multiple of 8:
/// the labels the pair tables and the mean-field sweeps work on. A refused label's Q is 0, so
/// it adds nothing to a neighbour's energy, and its own energy is never read: leaving them out
/// changes no allowed label's energy. In flight a fifth to a quarter of the candidates are
/// refused (|v'| > v_max; 22.5 of 31 allowed in the benchmark clique, 24.9 on average in the
/// batch runner), and the tables' cost is quadratic in the labels.
void MrfEngine::gather_live(Node& nd) const {
  nd.live.clear();
  for (int c = 0; c < padded_count_; ++c)
    if (nd.allowed(c) > 0.0) nd.live.push_back(c);
  const int m = static_cast<int>(nd.live.size());
  const int m_pad = (m + kLivePad - 1) / kLivePad * kLivePad;
  nd.live_unary.setZero(m_pad);
  nd.live_q.setZero(m_pad);
  for (int r = 0; r < m; ++r) {
    nd.live_unary(r) = nd.unary(nd.live[r]);
    nd.live_q(r) = 1.0 / m;
  }
}

/// Unary energy per candidate: Ψ_acc(u, u_last) + Ψ_vel(v', v_l), plus the leader pair
/// Ψ_a (or the collision penalty) + Ψ_align(v', v_l') against its single label (Q_leader = 1).
void MrfEngine::unary_energies(const VehicleState& s, const LeaderNode& leader, Node& nd) const {
  const MrfParams& p = params_;
  const int n_c = padded_count_;
  Workspace& w = ws_;
  const Vec3 u_last = s.last_input_mps2;
  const double u_last_norm = u_last.norm();
  w.turn_cos.setOnes(n_c);
  if (u_last_norm >= kTinyNorm) {
    w.turn_cos = (padded_candidates_ * (u_last / u_last_norm)).array() / padded_norms_.max(kTinyNorm);
    w.turn_cos = (padded_norms_ < kTinyNorm).select(1.0, w.turn_cos.max(-1.0).min(1.0));
  }
  w.speed_error_mps = (nd.velocity_mps.rowwise() - leader.velocity_mps.transpose()).rowwise().norm().array();
  w.turn_rad.resize(n_c);
  detail::fast_acos(w.turn_cos, w.turn_rad);
  nd.unary = input_magnitude_cost_ + input_turn_cost(p, w.turn_rad) + velocity_error_cost(p, w.speed_error_mps);
  if (!leader.present) return;
  const PairPotential<double> k(p);
  w.leader_distance_m =
      (nd.position_m.rowwise() - leader.predicted_position_m.transpose()).rowwise().norm().array();
  separation_energy(k, w.leader_distance_m, w.leader_separation);
  const double lv = leader.predicted_velocity_mps.norm();
  w.leader_cos.setOnes(n_c);
  if (lv >= kTinyNorm) {
    w.leader_cos = (nd.heading * (leader.predicted_velocity_mps / lv)).array();
    for (int c = 0; c < n_c; ++c)
      if (nd.speed_mps(c) < kTinyNorm) w.leader_cos(c) = 1.0;
  }
  w.leader_cos = w.leader_cos.max(-1.0).min(1.0);
  w.leader_angle_rad.resize(n_c);
  detail::fast_acos(w.leader_cos, w.leader_angle_rad);
  nd.unary += w.leader_separation + alignment_from_angle(w.leader_angle_rad, alignment_rate_per_rad(k, nd.speed_mps));
}

/// Pair energies of every follower pair, computed once per step into the workspace in one fused
/// pass per pair (pair_table): no n_c × n_c temporaries, and per-label inputs only (the lanes).
/// Single precision: |Ψ| is O(10) and label differences O(1e-2), far above float resolution, and
/// it doubles the vector width of the exp-heavy loop.
void MrfEngine::pair_energies() const {
  const int n_nodes = ws_.node_count;
  Workspace& w = ws_;
  const int n_pairs = n_nodes * (n_nodes - 1) / 2;
  if (static_cast<int>(w.fwd.size()) < n_pairs) {
    w.fwd.resize(n_pairs);
    w.bwd.resize(n_pairs);
  }
  if (static_cast<int>(w.lanes.size()) < n_nodes) {
    w.lanes.resize(n_nodes);
    w.q_f.resize(n_nodes);
  }
  const PairPotential<float> k(params_);
  float max_rate_per_rad = 0.0f;
  for (int a = 0; a < n_nodes; ++a) {
    const Node& nd = w.nodes[a];
    const auto m_pad = nd.live_q.size();
    Eigen::ArrayXXf& lanes = w.lanes[a];
    lanes.setZero(m_pad, kLaneCount);
    lanes.col(kCosFloor).setConstant(-2.0f);
    for (std::size_t r = 0; r < nd.live.size(); ++r) {
      const int c = nd.live[r];
      for (int i = 0; i < 3; ++i) {
        lanes(r, kHeadingX + i) = static_cast<float>(nd.heading(c, i));
        lanes(r, kOffsetX + i) = input_offset_f_m_(c, i);
      }
      lanes(r, kRate) = alignment_rate_per_rad(k, static_cast<float>(nd.speed_mps(c)));
      // A label at (nearly) zero speed has no heading: its angle to any other is 0 (cos ≥ 1).
      lanes(r, kCosFloor) = nd.speed_mps(c) < kTinyNorm ? 1.0f : -2.0f;
    }
    w.q_f[a] = nd.live_q.cast<float>().matrix();
    max_rate_per_rad = std::max(max_rate_per_rad, lanes.col(kRate).maxCoeff());
  }
  // Ψ_align's exponent is rate·Δθ with Δθ ≤ π: within SmallExp's range for every live label of
  // every node (at the paper's parameters always), the tables take the cheaper exp.
  const bool small_exponents = max_rate_per_rad * std::numbers::pi_v<float> <= 0.999f * detail::kSmallExpMax;
  for (int a = 0; a < n_nodes; ++a) {
    for (int b = a + 1; b < n_nodes; ++b) {
      const Vec3 base_offset_m = (w.nodes[a].position_m.row(0) - w.nodes[b].position_m.row(0)).transpose();
      Eigen::ArrayXXf& fwd = w.fwd[pair_index(a, b)];
      Eigen::ArrayXXf& bwd = w.bwd[pair_index(a, b)];
      fwd.resize(w.nodes[a].live_q.size(), w.nodes[b].live_q.size());
      bwd.resize(fwd.rows(), fwd.cols());
      const bool three_d = params_.dimension == 3;
      if (small_exponents) {
        if (three_d) pair_table<true, detail::SmallExp>(k, a, b, base_offset_m, fwd, bwd);
        else pair_table<false, detail::SmallExp>(k, a, b, base_offset_m, fwd, bwd);
      } else {
        if (three_d) pair_table<true, detail::AnyExp>(k, a, b, base_offset_m, fwd, bwd);
        else pair_table<false, detail::AnyExp>(k, a, b, base_offset_m, fwd, bwd);
      }
    }
  }
}

/// One block of W labels x of pair_table (inlined there, as is everything it calls).
template <int W, bool kThreeD, typename AlignExp>
__attribute__((always_inline)) inline void MrfEngine::pair_block(const PairPotential<float>& k, const float* lanes_a,
                                                                 int rows_a, int x, const LabelB& lb, float* fwd,
                                                                 float* bwd) {
  using Block = Eigen::Array<float, W, 1>;
  auto lane = [&](int l) { return Eigen::Map<const Block>(lanes_a + l * rows_a + x); };
  Block dist_m;
  if constexpr (kThreeD)
    dist_m = ((lane(kOffsetX) + lb.rest_m.x()).square() + (lane(kOffsetY) + lb.rest_m.y()).square() +
              (lane(kOffsetZ) + lb.rest_m.z()).square()).sqrt();
  else  // the candidates' z is 0
    dist_m = ((lane(kOffsetX) + lb.rest_m.x()).square() + (lane(kOffsetY) + lb.rest_m.y()).square() +
              lb.rest_m.z() * lb.rest_m.z()).sqrt();
  Block separation;
  separation_energy(k, dist_m, separation);
  Block cosang = lane(kHeadingX) * lb.heading.x() + lane(kHeadingY) * lb.heading.y() + lane(kHeadingZ) * lb.heading.z();
  cosang = cosang.max(lane(kCosFloor)).max(lb.cos_floor);
  Block angle_rad;
  detail::fast_acos(cosang, angle_rad);  // clamps |cos| ≤ 1 itself
  Eigen::Map<Block>(fwd + x) = separation + alignment_from_angle(angle_rad, lane(kRate), AlignExp{});
  Eigen::Map<Block>(bwd + x) = separation + alignment_from_angle(angle_rad, lb.rate_per_rad, AlignExp{});
}

/// The tables of one pair a < b over their live labels, column y (b's label) by column for b's
/// live labels only (its pads' columns zero), W of a's labels x at a time:
///   d = |p_a(x) − p_b(y)|,  fwd(x, y) = Ψ_sep(d) + Ψ_align(θ, rate_a(x)),
///   θ = ∠(v_a'(x), v_b'(y)),  bwd(x, y) = Ψ_sep(d) + Ψ_align(θ, rate_b(y)),
/// by the templates of potentials.hpp on fixed-size arrays of W floats (one vector register at
/// the ISA's packet width, 8 for the last block if that is narrower). p_a(x) − p_b(y) =
/// offset(x) + (base_a − base_b − offset(y)), the second term in double, so that two positions
/// far from the origin lose no float precision. Flattened: every template it calls inlined, so
/// the loop keeps its constants in registers.
template <bool kThreeD, typename AlignExp>
__attribute__((flatten)) void MrfEngine::pair_table(const PairPotential<float>& k_in, int a, int b,
                                                    const Vec3& base_offset_m, Eigen::ArrayXXf& fwd,
                                                    Eigen::ArrayXXf& bwd) const {
  const PairPotential<float> k = k_in;  // a local copy: the tables' stores cannot alias it
  constexpr int kPacket = Eigen::internal::packet_traits<float>::size;
  static_assert(kPacket % kLivePad == 0 || kLivePad % kPacket == 0, "label blocks tile the padded live labels");
  const Node& nb = ws_.nodes[b];
  const int rows_a = static_cast<int>(fwd.rows());
  const int live_b = static_cast<int>(nb.live.size());
  const float* lanes_a = ws_.lanes[a].data();
  const auto& lanes_b = ws_.lanes[b];
  // b's pads (Q = 0, energies never read): zero columns, so that the sweeps' products stay finite.
  fwd.rightCols(fwd.cols() - live_b).setZero();
  bwd.rightCols(bwd.cols() - live_b).setZero();
  for (int y = 0; y < live_b; ++y) {
    LabelB lb;
    lb.rest_m = (base_offset_m - input_offset_m_.row(nb.live[static_cast<std::size_t>(y)]).matrix().transpose())
                    .cast<float>();
    for (int i = 0; i < 3; ++i) lb.heading(i) = lanes_b(y, kHeadingX + i);
    lb.rate_per_rad = lanes_b(y, kRate);
    lb.cos_floor = lanes_b(y, kCosFloor);
    float* f = fwd.col(y).data();
    float* g = bwd.col(y).data();
    // Full registers, then one of 8 labels for the rest (a's rows are padded to 8): each block
    // costs the same vector operations whatever its width, so narrower tails would cost more.
    int x = 0;
    for (; x + kPacket <= rows_a; x += kPacket) pair_block<kPacket, kThreeD, AlignExp>(k, lanes_a, rows_a, x, lb, f, g);
    if constexpr (kPacket > kLivePad)
      if (x < rows_a) pair_block<kLivePad, kThreeD, AlignExp>(k, lanes_a, rows_a, x, lb, f, g);
  }
}

/// energy += Σ_{b≠a} Σ_y Q_b(y)·pair_ab(x, y) for every label x of node a.
void MrfEngine::add_pair_energies(int a, Eigen::ArrayXd& energy) const {
  Workspace& w = ws_;
  for (int b = 0; b < w.node_count; ++b) {
    if (b == a) continue;
    if (a < b) w.partial.noalias() = w.fwd[pair_index(a, b)].matrix() * w.q_f[b];
    else w.partial.noalias() = w.bwd[pair_index(b, a)].matrix().transpose() * w.q_f[b];
    energy += w.partial.array().cast<double>();
  }
}

/// Sequential mean-field sweeps in the log domain (the minimum energy subtracted before exp)
/// over the live labels (gather_live) until max |ΔQ| < ε or the iteration cap; then Q of every
/// label (0 where refused).
void MrfEngine::mean_field(ControlOutput& out) const {
  Workspace& w = ws_;
  out.converged = false;
  for (int it = 1; it <= params_.max_iterations; ++it) {
    double max_change = 0.0;
    for (int a = 0; a < w.node_count; ++a) {
      Node& nd = w.nodes[a];
      const auto m = static_cast<Eigen::Index>(nd.live.size());
      w.energy = nd.live_unary;
      add_pair_energies(a, w.energy);
      const double e_min = w.energy.head(m).minCoeff();
      w.q_new.setZero(nd.live_q.size());
      w.q_new.head(m) = (-(w.energy.head(m) - e_min)).exp();
      w.q_new /= w.q_new.sum();
      max_change = std::max(max_change, (w.q_new - nd.live_q).abs().maxCoeff());
      nd.live_q = w.q_new;
      w.q_f[a] = w.q_new.cast<float>().matrix();
    }
    out.iterations = it;
    if (max_change < params_.convergence_epsilon) {
      out.converged = true;
      break;
    }
  }
  for (int a = 0; a < w.node_count; ++a) {
    Node& nd = w.nodes[a];
    nd.q.setZero(padded_count_);
    for (std::size_t r = 0; r < nd.live.size(); ++r) nd.q(nd.live[r]) = nd.live_q(static_cast<Eigen::Index>(r));
  }
}

/// argmax Q_self; candidates are ordered by |u| (zero first), so the first label within a
/// relative 1e-12 of the best is the tie-break "smaller |u|, then lower index". Then the
/// low-pass filter, |u*| ≤ u_max, and v* = v + u*·lead clamped to v_max.
void MrfEngine::choose(const VehicleState& self, double dt_s, ControlOutput& out) const {
  const MrfParams& p = params_;
  Workspace& w = ws_;
  const Node& me = w.nodes[0];
  w.energy = me.live_unary;
  add_pair_energies(0, w.energy);
  const double q_best = me.live_q.maxCoeff();
  std::size_t chosen_live = 0;
  for (std::size_t r = 0; r < me.live.size(); ++r) {
    if (me.live_q(static_cast<Eigen::Index>(r)) >= q_best * (1.0 - 1e-12)) {
      chosen_live = r;
      break;
    }
  }
  const int chosen = me.live[chosen_live];
  out.chosen_index = chosen;
  out.chosen_energy = w.energy(static_cast<Eigen::Index>(chosen_live));
  out.braking = me.braking;
  out.feasible_count = static_cast<int>(me.allowed.sum());

  Vec3 u_star = (1.0 - p.smoothing) * self.last_input_mps2 + p.smoothing * candidates_[chosen];
  const double u_norm = u_star.norm();
  if (u_norm > p.max_input_mps2) u_star *= p.max_input_mps2 / u_norm;
  const double lead_s = p.command_lead_s > 0.0 ? p.command_lead_s : dt_s;
  Vec3 v_cmd = self.velocity_mps + u_star * lead_s;
  const double v_norm = v_cmd.norm();
  if (v_norm > p.max_speed_mps) v_cmd *= p.max_speed_mps / v_norm;
  out.input_mps2 = u_star;
  out.velocity_cmd_mps = v_cmd;
}

// This variant's entry in the table of mrf_isa.hpp: plain values in, plain values out.
namespace {

static_assert(std::is_trivially_copyable_v<MrfParams>, "MrfParams crosses to the variants by its bytes");

VehicleState to_state(const flock_mrf_isa::Vehicle& v) {
  VehicleState s;
  flock_mrf_isa::vehicle_fields(v, s, [](const auto& plain, auto& field) { field = plain; });
  return s;
}

/// The engine and its input buffers (reused: a warm step allocates nothing).
struct Handle {
  MrfEngine engine;
  std::vector<VehicleState> neighbours;
};

void* create(const void* params, std::size_t params_size, const double* candidates_xyz, int candidate_count) {
  if (params_size != sizeof(MrfParams)) return nullptr;
  MrfParams p;
  std::memcpy(static_cast<void*>(&p), params, sizeof p);
  std::vector<Vec3> candidates(static_cast<std::size_t>(candidate_count));
  for (int c = 0; c < candidate_count; ++c)
    candidates[static_cast<std::size_t>(c)] = Vec3(candidates_xyz[3 * c], candidates_xyz[3 * c + 1], candidates_xyz[3 * c + 2]);
  return new Handle{MrfEngine(p, std::move(candidates)), {}};
}

void* clone(const void* engine) { return new Handle(*static_cast<const Handle*>(engine)); }

void destroy(void* engine) { delete static_cast<Handle*>(engine); }

void step(void* engine, const flock_mrf_isa::Vehicle& self, const flock_mrf_isa::Vehicle* neighbours,
          int neighbour_count, const flock_mrf_isa::Vehicle* leader, double dt_s, flock_mrf_isa::Output& out) {
  auto& h = *static_cast<Handle*>(engine);
  h.neighbours.resize(static_cast<std::size_t>(neighbour_count));
  for (int i = 0; i < neighbour_count; ++i) h.neighbours[static_cast<std::size_t>(i)] = to_state(neighbours[i]);
  std::optional<VehicleState> l;
  if (leader != nullptr) l = to_state(*leader);
  const ControlOutput o = h.engine.step(to_state(self), h.neighbours, l, dt_s);
  flock_mrf_isa::output_fields(out, o, [](auto& plain, const auto& field) { plain = field; });
}

int belief_count(const void* engine) { return static_cast<const Handle*>(engine)->engine.belief_count(); }

void belief(const void* engine, int node, double* out) {
  const Eigen::ArrayXd q = static_cast<const Handle*>(engine)->engine.belief(node);
  for (Eigen::Index c = 0; c < q.size(); ++c) out[c] = q(c);
}

}  // namespace
}  // namespace flock::core::detail

const flock_mrf_isa::Ops& flock_mrf_isa::FLOCK_MRF_OPS() {
  namespace d = flock::core::detail;
  static const Ops ops{FLOCK_MRF_ISA_NAME, d::create, d::clone, d::destroy, d::step, d::belief_count, d::belief};
  return ops;
}
