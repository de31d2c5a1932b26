#include "flock/tello/state.hpp"

#include <charconv>
#include <cmath>
#include <set>

namespace flock::tello {
namespace {

std::unexpected<StateError> fail(StateErrorReason reason, std::string message) {
  return std::unexpected(StateError{reason, std::move(message)});
}

std::optional<int> to_int(std::string_view s) {
  int value = 0;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, value);
  if (s.empty() || r.ec != std::errc{} || r.ptr != end) return std::nullopt;
  return value;
}

std::optional<double> to_double(std::string_view s) {
  double value = 0.0;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, value);
  if (s.empty() || r.ec != std::errc{} || r.ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string_view trim_end(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n' || s.back() == ' ' || s.back() == '\0')) {
    s.remove_suffix(1);
  }
  return s;
}

}  // namespace

std::string_view to_string(StateErrorReason reason) {
  switch (reason) {
    case StateErrorReason::empty: return "empty";
    case StateErrorReason::too_long: return "too_long";
    case StateErrorReason::malformed_pair: return "malformed_pair";
    case StateErrorReason::bad_number: return "bad_number";
    case StateErrorReason::out_of_range: return "out_of_range";
    case StateErrorReason::duplicate_key: return "duplicate_key";
    case StateErrorReason::missing_key: return "missing_key";
  }
  return "unknown";
}

std::uint64_t StateStats::rejected_total() const {
  std::uint64_t total = 0;
  for (const auto n : rejected_by_reason) total += n;
  return total;
}

std::expected<TelloState, StateError> parse_state(std::string_view text) {
  if (text.size() > kMaxStateBytes) return fail(StateErrorReason::too_long, std::to_string(text.size()) + " bytes");
  text = trim_end(text);
  if (text.empty()) return fail(StateErrorReason::empty, "no pairs");

  TelloState st;
  std::set<std::string_view> seen;
  MissionPad pad;
  bool has_pad = false;

  while (!text.empty()) {
    const auto semi = text.find(';');
    const std::string_view pair = text.substr(0, semi);
    text = semi == std::string_view::npos ? std::string_view{} : text.substr(semi + 1);
    if (pair.empty()) continue;
    const auto colon = pair.find(':');
    if (colon == std::string_view::npos || colon == 0) {
      return fail(StateErrorReason::malformed_pair, "segment '" + std::string(pair) + "'");
    }
    const std::string_view key = pair.substr(0, colon);
    const std::string_view value = pair.substr(colon + 1);
    if (!seen.insert(key).second) return fail(StateErrorReason::duplicate_key, std::string(key));

    const auto bad = [&] { return fail(StateErrorReason::bad_number, std::string(key) + ":" + std::string(value)); };
    const auto int_into = [&](int& out, int lo, int hi) -> std::expected<void, StateError> {
      const auto v = to_int(value);
      if (!v) return bad();
      if (*v < lo || *v > hi) {
        return fail(StateErrorReason::out_of_range, std::string(key) + ":" + std::string(value));
      }
      out = *v;
      return {};
    };
    const auto opt_int_into = [&](std::optional<int>& out) -> std::expected<void, StateError> {
      int v = 0;
      if (auto r = int_into(v, -1000000, 1000000); !r) return r;
      out = v;
      return {};
    };
    const auto opt_double_into = [&](std::optional<double>& out) -> std::expected<void, StateError> {
      const auto v = to_double(value);
      if (!v) return bad();
      out = *v;
      return {};
    };

    std::expected<void, StateError> r;
    if (key == "pitch") r = int_into(st.pitch_deg, -360, 360);
    else if (key == "roll") r = int_into(st.roll_deg, -360, 360);
    else if (key == "yaw") r = int_into(st.yaw_deg, -360, 360);
    else if (key == "vgx") r = opt_int_into(st.vgx_dm_s);
    else if (key == "vgy") r = opt_int_into(st.vgy_dm_s);
    else if (key == "vgz") r = opt_int_into(st.vgz_dm_s);
    else if (key == "templ") r = opt_int_into(st.temp_low_c);
    else if (key == "temph") r = opt_int_into(st.temp_high_c);
    else if (key == "tof") r = opt_int_into(st.tof_cm);
    else if (key == "h") r = int_into(st.height_cm, -100000, 100000);
    else if (key == "bat") r = int_into(st.battery_pct, 0, 100);
    else if (key == "baro") r = opt_double_into(st.baro_m);
    else if (key == "time") r = opt_int_into(st.motor_time_s);
    else if (key == "agx") r = opt_double_into(st.agx_mg);
    else if (key == "agy") r = opt_double_into(st.agy_mg);
    else if (key == "agz") r = opt_double_into(st.agz_mg);
    else if (key == "mid") { has_pad = true; r = int_into(pad.id, -100000, 100000); }
    else if (key == "x") { has_pad = true; r = int_into(pad.x_cm, -1000000, 1000000); }
    else if (key == "y") { has_pad = true; r = int_into(pad.y_cm, -1000000, 1000000); }
    else if (key == "z") { has_pad = true; r = int_into(pad.z_cm, -1000000, 1000000); }
    else if (key == "mpry") {
      has_pad = true;
      std::string_view rest = value;
      for (std::size_t i = 0; i < 3 && r; ++i) {
        const auto comma = rest.find(',');
        if ((i < 2) == (comma == std::string_view::npos)) {
          r = bad();
          break;
        }
        const auto v = to_int(rest.substr(0, comma));
        if (!v) {
          r = bad();
          break;
        }
        pad.pitch_roll_yaw_deg[i] = *v;
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      }
    } else {
      ++st.unknown_keys;
    }
    if (!r) return std::unexpected(r.error());
  }
  if (seen.empty()) return fail(StateErrorReason::empty, "no pairs");
  for (const char* required : {"pitch", "roll", "yaw", "h", "bat"}) {
    if (!seen.contains(required)) return fail(StateErrorReason::missing_key, required);
  }
  if (has_pad) st.mission_pad = pad;
  return st;
}

std::optional<TelloState> StateDecoder::decode(std::string_view text) {
  auto result = parse_state(text);
  if (!result) {
    ++stats_.rejected_by_reason[static_cast<std::size_t>(result.error().reason)];
    last_error_ = std::move(result.error());
    return std::nullopt;
  }
  ++stats_.accepted;
  return std::move(*result);
}

}  // namespace flock::tello
