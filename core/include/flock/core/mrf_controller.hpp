#pragma once
// The paper's MRF predictive flocking controller (algorithm.md §3–§6).
// For follower i it builds the clique {i} ∪ N_i ∪ {leader}, predicts every follower node's
// candidate set from that node's own state, evaluates unary (input, velocity) and pair
// (attraction–repulsion with the hard 2·r_coll constraint, alignment) energies once, runs
// mean-field updates in the log domain until max |ΔQ| < ε or the cap, picks argmax Q_i (ties: the
// smaller |u|, then the lower index), smooths, clamps, and returns u* and v* = v + u*·Δt.
// Sign: the paper's eq. (criterion) prints +ΣQΨ_a, which rewards collisions and contradicts its
// eq. (probdst); we use −ΣQ(Ψ_a + Ψ_align) throughout.
// Every energy comes from the templates in potentials.hpp (the ones the unit tests check).
//
// Threading: step() is const and its result depends on its arguments only, but it reuses a
// scratch workspace held by the object (no thread-local or global state), so a step allocates
// nothing once warm. One MrfController serves one thread at a time: concurrent step() calls on
// the same object are a data race; give each thread its own copy (copies are independent).
//
// Instruction sets: the step is compiled once per x86-64 level the build holds (the library's own
// flags, and in a portable build also x86-64-v3 and x86-64-v4; core/CMakeLists.txt), and
// create() picks the best one this CPU runs, or the one FLOCK_MRF_ISA names. The variants differ
// in float rounding only (FMA, vector width); tests/unit/core/test_mrf_isa.cpp bounds it.

#include "flock/core/controller.hpp"
#include "flock/core/detail/mrf_isa.hpp"
#include "flock/core/mrf_params.hpp"

#include <Eigen/Core>

#include <expected>
#include <string_view>
#include <vector>

namespace flock::core {

class MrfController final : public Controller {
 public:
  static std::expected<MrfController, ParamError> create(const MrfParams& params);
  /// The same with the step compiled for one instruction-set level by name (one of isa_levels()).
  static std::expected<MrfController, ParamError> create(const MrfParams& params, std::string_view isa);
  /// The levels this binary holds that this CPU runs, best first ("x86-64-v4", "x86-64-v3",
  /// "default" = the library's own compiler flags). create() takes the first, or FLOCK_MRF_ISA.
  static std::vector<std::string_view> isa_levels();

  MrfController(const MrfController& other);
  MrfController(MrfController&& other) noexcept;
  MrfController& operator=(const MrfController& other);
  MrfController& operator=(MrfController&& other) noexcept;
  ~MrfController() override;

  ControlOutput step(const VehicleState& self, std::span<const VehicleState> neighbours,
                     const std::optional<VehicleState>& leader, double dt_s) const override;
  std::string_view name() const override { return "mrf"; }
  double max_speed_mps() const override { return params_.max_speed_mps; }

  const MrfParams& params() const { return params_; }
  const std::vector<Vec3>& candidates() const { return candidates_; }

  /// Diagnostics of the last step() on this object: the follower nodes of its clique (0 = self,
  /// then the finite neighbours other than self, in input order); 0 before any or after an
  /// invalid step.
  int belief_count() const;
  /// The final mean-field belief Q of follower node `node` (< belief_count()) over candidates(),
  /// the one the chosen energy was computed against.
  Eigen::ArrayXd belief(int node) const;
  /// The instruction-set level this object's step runs (one of isa_levels()).
  std::string_view isa() const;

 private:
  MrfController(const MrfParams& params, const flock_mrf_isa::Ops& ops);

  MrfParams params_;
  std::vector<Vec3> candidates_;
  const flock_mrf_isa::Ops* ops_ = nullptr;
  void* engine_ = nullptr;                                   // owned, made by ops_
  mutable std::vector<flock_mrf_isa::Vehicle> neighbours_;  // step()'s input buffer
};

}  // namespace flock::core
