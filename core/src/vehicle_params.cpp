#include "flock/core/vehicle_params.hpp"

#include "flock/core/detail/param_check.hpp"

#include <cmath>

namespace flock::core {

using detail::refuse;

std::expected<void, ParamError> VehicleModelParams::validate() const {
  if (kind != "ideal" && kind != "tello")
    return std::unexpected(ParamError{"kind", "kind = '" + kind + "' is unknown: expected ideal or tello"});
  if (!(std::isfinite(time_constant_s) && time_constant_s > 0 && time_constant_s < 10))
    return refuse("time_constant_s", time_constant_s, "must be in (0, 10)");
  if (!(std::isfinite(delay_s) && delay_s >= 0 && delay_s < 10)) return refuse("delay_s", delay_s, "must be in [0, 10)");
  if (!(std::isfinite(noise_mps) && noise_mps >= 0)) return refuse("noise_mps", noise_mps, "must be >= 0");
  if (!(std::isfinite(substep_s) && substep_s > 0 && substep_s <= 0.1)) return refuse("substep_s", substep_s, "must be in (0, 0.1]");
  if (!(std::isfinite(max_speed_mps) && max_speed_mps > 0)) return refuse("max_speed_mps", max_speed_mps, "must be > 0");
  return {};
}
}  // namespace flock::core
