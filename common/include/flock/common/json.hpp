#pragma once
// JSON output through nlohmann-json (Debian nlohmann-json3-dev), for every file the project writes
// in JSON: status files, summary.json, supervisor.json, comparison.json, tune.json. Keys keep their
// insertion order; numbers are rounded for people (the reader gets the shortest text that parses
// back to the rounded value), whole numbers print without a fraction, and a non-finite number is
// null: JSON has no inf or nan.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>

namespace flock::common {

using Json = nlohmann::ordered_json;

/// `v` rounded to `decimals` places; null when not finite; an integer when whole (|v| < 2^53).
inline Json json_number(double v, int decimals = 6) {
  if (!std::isfinite(v)) return nullptr;
  if (v == std::trunc(v) && std::abs(v) < 9007199254740992.0) return static_cast<std::int64_t>(v);
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return std::isfinite(r) ? Json(r) : Json(v);
}

/// The document as text: two-space indent, a final newline; invalid UTF-8 in strings is replaced.
inline std::string json_text(const Json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace flock::common
