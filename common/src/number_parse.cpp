#include "flock/common/number_parse.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace flock::parse {
namespace {

std::string quoted(std::string_view what, std::string_view text) {
  return (what.empty() ? "" : std::string(what) + " ") + "'" + std::string(text) + "'";
}

std::string number_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

std::expected<double, std::string> finite_double(std::string_view text, std::string_view what) {
  double out = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out, std::chars_format::general);
  if (text.empty() || ec != std::errc{} || ptr != end || !std::isfinite(out))
    return std::unexpected(quoted(what, text) + " is not a finite number");
  return out;
}

std::expected<double, std::string> double_in(std::string_view text, std::string_view what, double min,
                                             double max) {
  auto v = finite_double(text, what);
  if (!v) return v;
  if (*v < min || *v > max)
    return std::unexpected(quoted(what, text) + " must be in " + number_text(min) + ".." + number_text(max));
  return v;
}

std::expected<long long, std::string> integer_in(std::string_view text, std::string_view what, long long min,
                                                 long long max) {
  long long out = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  if (text.empty() || ec != std::errc{} || ptr != end) return std::unexpected(quoted(what, text) + " is not an integer");
  if (out < min || out > max)
    return std::unexpected(quoted(what, text) + " must be in " + std::to_string(min) + ".." + std::to_string(max));
  return out;
}

std::expected<int, std::string> vehicle_id(std::string_view text, std::string_view what) {
  auto v = integer_in(text, what, kMinVehicleId, kMaxVehicleId);
  if (!v) return std::unexpected(v.error());
  return static_cast<int>(*v);
}

}  // namespace flock::parse
