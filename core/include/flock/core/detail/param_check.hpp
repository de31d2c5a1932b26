#pragma once
// Shared helpers for parameter validation and input checks of the controllers.

#include "flock/core/types.hpp"

#include <expected>
#include <sstream>

namespace flock::core::detail {

/// The refusal of one parameter: "FIELD = VALUE is out of range: RULE".
inline std::unexpected<ParamError> refuse(const char* field, double value, const char* rule) {
  std::ostringstream msg;
  msg << field << " = " << value << " is out of range: " << rule;
  return std::unexpected(ParamError{field, msg.str()});
}

/// Position and velocity are finite (a state a controller may use).
inline bool finite_motion(const VehicleState& s) { return s.position_m.allFinite() && s.velocity_mps.allFinite(); }

}  // namespace flock::core::detail
