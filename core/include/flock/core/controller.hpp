#pragma once
// The one interface every flocking controller implements (MRF, Vásárhelyi, Olfati-Saber).
// A controller is constructed from validated parameters and is stateless between steps: all the
// memory it needs (u_last) travels in VehicleState. It has no clock; dt is an argument. It never
// logs or throws on bad numbers: non-finite inputs give a zero-velocity (hover) output with
// `valid = false`, and the caller's failure policy decides what to do.

#include "flock/core/types.hpp"

#include <optional>
#include <span>
#include <string_view>

namespace flock::core {

/// What one step chose, plus diagnostics for logs and benchmarks.
struct ControlOutput {
  Vec3 input_mps2 = Vec3::Zero();        ///< smoothed acceleration u* actually commanded
  Vec3 velocity_cmd_mps = Vec3::Zero();  ///< v* = v + u*·dt, clamped to v_max
  bool valid = true;                     ///< false: inputs were not finite, output is hover
  int candidate_count = 0;               ///< MRF: |μ|; baselines: 0
  int feasible_count = 0;                ///< MRF: candidates within v_max
  int chosen_index = -1;                 ///< MRF: index into the candidate set
  int iterations = 0;                    ///< MRF: mean-field iterations this step
  bool converged = true;                 ///< MRF: max |ΔQ| < ε before the cap
  bool braking = false;                  ///< MRF: no candidate was feasible, slowest chosen
  double chosen_energy = 0.0;            ///< MRF: the chosen label's mean-field energy
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// One control step for `self`. `neighbours` are the selected followers (leader excluded);
  /// `leader` is the leader's state, or nullopt when it is unknown.
  virtual ControlOutput step(const VehicleState& self, std::span<const VehicleState> neighbours,
                             const std::optional<VehicleState>& leader, double dt_s) const = 0;
  virtual std::string_view name() const = 0;
  virtual double max_speed_mps() const = 0;
};

}  // namespace flock::core
