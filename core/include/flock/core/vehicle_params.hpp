#pragma once
// The response model a preset asks for (the [vehicle] section), as plain data. The models
// themselves (an ideal double integrator, the Tello-like lag behind a delay) live in sim/; the
// parameters are here so that the config layer can carry them without depending on sim.

#include "flock/core/types.hpp"

#include <expected>
#include <string>

namespace flock::core {

struct VehicleModelParams {
  std::string kind = "ideal";      ///< ideal | tello
  double time_constant_s = 0.35;   ///< tello: τ of the velocity lag
  double delay_s = 0.3;            ///< tello: pure command delay
  double noise_mps = 0.0;          ///< tello: std-dev of velocity noise per sqrt(s)
  double substep_s = 0.005;        ///< tello: integration sub-step
  double max_speed_mps = 2.0;      ///< physical limit of the airframe
  /// Refuses an unknown kind or a value out of range, naming the field.
  std::expected<void, ParamError> validate() const;
};

}  // namespace flock::core
