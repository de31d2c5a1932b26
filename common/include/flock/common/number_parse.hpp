#pragma once
// The one strict parser of numbers typed by a user (flags, ID@T specs, config values).
// The whole text must be the number: no leading/trailing spaces or garbage, no "nan", no "inf",
// no hex. Errors name `what` (may be empty, when the caller names the key) and the text.
// C++ standard library only (no DDS, no logging), so the bridges' pure libraries and the fuzz
// build can link it.

#include <expected>
#include <string>
#include <string_view>

namespace flock::parse {

/// Vehicle ids travel as DDS instance keys in 1..254 (the agent's --id, the sim's --vehicles).
inline constexpr long long kMinVehicleId = 1;
inline constexpr long long kMaxVehicleId = 254;

/// A finite decimal number ("1.5", "-2", "3e-2"); "nan", "inf", "1.5x", " 1", "" are refused.
std::expected<double, std::string> finite_double(std::string_view text, std::string_view what);

/// finite_double() that must also lie in [min, max].
std::expected<double, std::string> double_in(std::string_view text, std::string_view what, double min, double max);

/// A decimal integer in [min, max] ("+3" and "3.0" are refused).
std::expected<long long, std::string> integer_in(std::string_view text, std::string_view what, long long min,
                                                 long long max);

/// A vehicle id: integer_in(text, what, kMinVehicleId, kMaxVehicleId).
std::expected<int, std::string> vehicle_id(std::string_view text, std::string_view what);

}  // namespace flock::parse
