#pragma once
// The MRF step itself (algorithm.md §3–§6), behind MrfController (see mrf_controller.hpp for the
// algorithm and the threading contract). This file and mrf_engine.cpp are compiled once per
// instruction-set level with the names `flock` and `Eigen` defined to per-level names, so each
// level holds its own copy of every inline function and template it uses (core/CMakeLists.txt).

#include "flock/core/controller.hpp"
#include "flock/core/mrf_params.hpp"
#include "flock/core/potentials.hpp"

#include <Eigen/Core>

#include <optional>
#include <span>
#include <vector>

namespace flock::core::detail {

class MrfEngine {
 public:
  MrfEngine(const MrfParams& params, std::vector<Vec3> candidates);

  ControlOutput step(const VehicleState& self, std::span<const VehicleState> neighbours,
                     const std::optional<VehicleState>& leader, double dt_s) const;
  int belief_count() const { return ws_.node_count; }
  Eigen::ArrayXd belief(int node) const;

 private:
  /// One follower node of the local clique: its predicted candidate outcomes and its belief Q.
  struct Node {
    Eigen::MatrixX3d position_m;  // C×3 predicted positions
    Eigen::MatrixX3d velocity_mps;  // C×3 predicted velocities
    Eigen::MatrixX3d heading;     // C×3 unit predicted velocities (0 rows where |v'| ≈ 0)
    Eigen::ArrayXd speed_mps;     // |v'| per candidate
    Eigen::ArrayXd allowed;       // 1 feasible, 0 refused
    Eigen::ArrayXd unary;         // Ψ_acc + Ψ_vel + leader pair
    Eigen::ArrayXd q;             // Q per candidate (0 where refused), from live_q
    std::vector<int> live;        // the allowed candidates, in order (gather_live)
    Eigen::ArrayXd live_unary;    // unary per live label, padded to a multiple of kLivePad
    Eigen::ArrayXd live_q;        // Q per live label, 0 on the pads
    bool braking = false;
  };
  /// The leader's node: its single label, its own prediction (Q = 1).
  struct LeaderNode {
    bool present = false;
    Vec3 velocity_mps = Vec3::Zero();  // current: v_l of Ψ_vel
    Vec3 predicted_position_m = Vec3::Zero();
    Vec3 predicted_velocity_mps = Vec3::Zero();
  };
  /// Scratch memory of one step, sized to the largest clique seen (padded candidate count C).
  struct Workspace {
    std::vector<const VehicleState*> members;
    std::vector<Node> nodes;
    int node_count = 0;
    Eigen::ArrayXd turn_cos, turn_rad, speed_error_mps, leader_distance_m, leader_separation,
        leader_cos, leader_angle_rad;
    // Pair tables, single precision (see pair_energies), over live labels (Node::live, padded):
    // for a < b, fwd is node a's energy for its label x against b's label y, bwd is node b's
    // energy for y against x.
    std::vector<Eigen::ArrayXXf> fwd, bwd;
    std::vector<Eigen::ArrayXXf> lanes;  // per node, live labels × kLaneCount: what pair_table reads
    std::vector<Eigen::VectorXf> q_f;  // live_q in float, per node
    Eigen::VectorXf partial;
    Eigen::ArrayXd energy, q_new;
  };

  // The stages of step(), in order; each reads and writes ws_.
  LeaderNode predict_leader(const std::optional<VehicleState>& leader) const;
  void gather_clique(const VehicleState& self, std::span<const VehicleState> neighbours) const;
  void predict_candidates(const VehicleState& s, Node& nd) const;  // prediction + feasibility
  void unary_energies(const VehicleState& s, const LeaderNode& leader, Node& nd) const;
  void gather_live(Node& nd) const;
  void pair_energies() const;
  void add_pair_energies(int a, Eigen::ArrayXd& energy) const;
  void mean_field(ControlOutput& out) const;
  void choose(const VehicleState& self, double dt_s, ControlOutput& out) const;

  // pair_energies' kernel. The lanes of a node (Workspace::lanes), one column each:
  enum Lane : int {
    kOffsetX, kOffsetY, kOffsetZ,     // t_p²/2·u
    kHeadingX, kHeadingY, kHeadingZ,  // unit v'
    kRate,                            // |v'|·t_p/k_l
    kCosFloor,                        // 1 where |v'| ≈ 0 (no heading: angle 0), else −2
    kLaneCount
  };
  /// Node b's label y as one block of node a's labels meets it.
  struct LabelB {
    Eigen::Vector3f rest_m;   // base_a − base_b − offset(y)
    Eigen::Vector3f heading;  // unit v_b'(y)
    float rate_per_rad = 0.0f;
    float cos_floor = -2.0f;
  };
  template <bool kThreeD, typename AlignExp>
  void pair_table(const PairPotential<float>& k, int a, int b, const Vec3& base_offset_m, Eigen::ArrayXXf& fwd,
                  Eigen::ArrayXXf& bwd) const;
  template <int W, bool kThreeD, typename AlignExp>
  static void pair_block(const PairPotential<float>& k, const float* lanes_a, int rows_a, int x, const LabelB& lb,
                         float* fwd, float* bwd);

  int pair_index(int a, int b) const { return a * ws_.node_count - a * (a + 1) / 2 + (b - a - 1); }

  MrfParams params_;
  std::vector<Vec3> candidates_;
  static constexpr int kPad = 8;      // candidates (and the double per-candidate arrays)
  static constexpr int kLivePad = 8;  // live labels (gather_live): the pair tables' smallest block
  int padded_count_ = 0;                                  // candidates rounded up to kPad
  Eigen::MatrixX3d padded_candidates_;                    // padded_count_ × 3, pads are zero
  Eigen::ArrayXd padded_norms_;                           // |u| per padded candidate
  Eigen::ArrayXd real_mask_;                              // 1 for real candidates, 0 for pads
  Eigen::ArrayXd input_magnitude_cost_;                   // exp(|u|/k_c) per candidate
  Eigen::ArrayX3d input_offset_m_;                        // t_p²/2·u per padded candidate
  Eigen::ArrayX3f input_offset_f_m_;                      // the same in float
  mutable Workspace ws_;                                  // see MrfController's threading contract
};

}  // namespace flock::core::detail
