#pragma once
// The seam between MrfController and the variants of its step, one per instruction-set level
// (core/src/mrf_engine.cpp, compiled once per level; see core/CMakeLists.txt). A variant is
// compiled with its own names for the library's and Eigen's namespaces, so no inline function of
// one level can stand in for another's at link time; only these plain types and the function
// table cross. This header therefore names neither of those two namespaces outside comments.

#include <cstddef>

namespace flock_mrf_isa {

struct Vehicle {
  int id = 0;
  double position[3] = {};
  double velocity[3] = {};
  double last_input[3] = {};
};

struct Output {
  double input[3] = {};
  double velocity_cmd[3] = {};
  bool valid = true;
  bool converged = true;
  bool braking = false;
  int candidate_count = 0;
  int feasible_count = 0;
  int chosen_index = -1;
  int iterations = 0;
  double chosen_energy = 0.0;
};

/// One variant's entry points. `params` points at an MrfParams (trivially copyable); the variant
/// copies its bytes into its own MrfParams, the same definition under its namespace's name.
struct Ops {
  const char* name;  ///< "default" (the library's own flags), "x86-64-v3", "x86-64-v4"
  void* (*create)(const void* params, std::size_t params_size, const double* candidates_xyz, int candidate_count);
  void* (*clone)(const void* engine);
  void (*destroy)(void* engine);
  void (*step)(void* engine, const Vehicle& self, const Vehicle* neighbours, int neighbour_count,
               const Vehicle* leader, double dt_s, Output& out);
  int (*belief_count)(const void* engine);
  void (*belief)(const void* engine, int node, double* out);  ///< candidate_count values
};

/// The fields of a Vehicle and a VehicleState, or an Output and a ControlOutput, in pairs:
/// copy(plain field, library field) for each, so that both directions share one list (the
/// library's types are template parameters: a variant's are its own renamed ones).
template <typename Plain, typename State, typename Copy>
void vehicle_fields(Plain& plain, State& state, Copy copy) {
  copy(plain.id, state.id);
  for (int i = 0; i < 3; ++i) {
    copy(plain.position[i], state.position_m(i));
    copy(plain.velocity[i], state.velocity_mps(i));
    copy(plain.last_input[i], state.last_input_mps2(i));
  }
}

template <typename Plain, typename ControlOutput, typename Copy>
void output_fields(Plain& plain, ControlOutput& out, Copy copy) {
  for (int i = 0; i < 3; ++i) {
    copy(plain.input[i], out.input_mps2(i));
    copy(plain.velocity_cmd[i], out.velocity_cmd_mps(i));
  }
  copy(plain.valid, out.valid);
  copy(plain.converged, out.converged);
  copy(plain.braking, out.braking);
  copy(plain.candidate_count, out.candidate_count);
  copy(plain.feasible_count, out.feasible_count);
  copy(plain.chosen_index, out.chosen_index);
  copy(plain.iterations, out.iterations);
  copy(plain.chosen_energy, out.chosen_energy);
}

/// Defined by each variant compiled into the library (FLOCK_MRF_OPS names it in mrf_engine.cpp).
const Ops& ops_default();
const Ops& ops_x86_64_v3();
const Ops& ops_x86_64_v4();

}  // namespace flock_mrf_isa
