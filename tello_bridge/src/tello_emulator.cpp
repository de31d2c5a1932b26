#include "flock/tello/tello_emulator.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace flock::tello {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n' || s.back() == ' ' || s.back() == '\0')) {
    s.remove_suffix(1);
  }
  return s;
}

std::optional<int> int_in(std::string_view s, int lo, int hi) {
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size() || v < lo || v > hi) return std::nullopt;
  return v;
}

std::optional<RcCommand> parse_rc(std::string_view args) {
  std::array<int, 4> v{};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto space = args.find(' ');
    if ((i < 3) == (space == std::string_view::npos)) return std::nullopt;
    const auto value = int_in(args.substr(0, space), -100, 100);
    if (!value) return std::nullopt;
    v[i] = *value;
    args = space == std::string_view::npos ? std::string_view{} : args.substr(space + 1);
  }
  return RcCommand{v[0], v[1], v[2], v[3]};
}

}  // namespace

std::optional<EmulatorReply> TelloEmulator::handle(std::string_view raw, double now_s) {
  const std::string_view cmd = trim(raw);
  const auto reply = [&](std::string text, double delay_s = 0.0) {
    return std::optional<EmulatorReply>{EmulatorReply{std::move(text), now_s + delay_s}};
  };
  if (!sdk_mode_) {
    if (cmd != "command") {
      ++ignored_before_command_;
      return std::nullopt;
    }
    sdk_mode_ = true;
    last_command_s_ = now_s;
    return reply("ok");
  }
  last_command_s_ = now_s;
  if (cmd == "command" || cmd == "keepalive") return reply("ok");
  if (cmd.starts_with("rc ")) {
    if (auto rc = parse_rc(cmd.substr(3))) rc_ = *rc;
    return std::nullopt;
  }
  if (cmd.starts_with("speed ")) {
    const auto v = int_in(cmd.substr(6), kMinSpeedCmS, kMaxSpeedCmS);
    if (!v) return reply("error");
    speed_cm_s_ = *v;
    return reply("ok");
  }
  if (cmd == "takeoff") {
    ++takeoffs_heard_;
    if (flight_ != EmulatedFlight::landed && flight_ != EmulatedFlight::motors_off) return reply("error");
    flight_ = EmulatedFlight::taking_off;
    rc_ = kRcHover;
    transition_done_s_ = now_s + params_.takeoff_s;
    return reply("ok", params_.takeoff_s);
  }
  if (cmd == "land") {
    if (!airborne()) return reply("error");
    flight_ = EmulatedFlight::landing;
    transition_done_s_ = now_s + params_.land_s;
    return reply("ok", params_.land_s);
  }
  if (cmd == "emergency") {
    flight_ = EmulatedFlight::motors_off;
    rc_ = kRcHover;
    return reply("ok");
  }
  if (cmd == "stop") {
    rc_ = kRcHover;
    return reply("ok");
  }
  if (cmd == "battery?") return reply(std::to_string(params_.battery_pct));
  if (cmd == "speed?") return reply(std::to_string(speed_cm_s_));
  if (cmd == "sdk?") return reply("20");
  return reply("unknown command: " + std::string(cmd));
}

void TelloEmulator::tick(double now_s) {
  if ((flight_ == EmulatedFlight::taking_off || flight_ == EmulatedFlight::landing) && now_s >= transition_done_s_) {
    flight_ = flight_ == EmulatedFlight::taking_off ? EmulatedFlight::flying : EmulatedFlight::landed;
  }
  if (flight_ == EmulatedFlight::flying && last_command_s_ && now_s - *last_command_s_ >= params_.auto_land_after_s) {
    flight_ = EmulatedFlight::landing;
    transition_done_s_ = now_s + params_.land_s;
    ++auto_landings_;
  }
}

WorldVelocity TelloEmulator::world_velocity(double yaw) const {
  const RcCommand c = rc();
  const double speed_mps = speed_cm_s_ / 100.0;
  const double right = c.a_right_pct / 100.0 * speed_mps;
  const double forward = c.b_forward_pct / 100.0 * speed_mps;
  const double up = c.c_up_pct / 100.0 * speed_mps;
  const double yaw_cw_deg_s = c.d_yaw_cw_pct / 100.0 * params_.yaw_full_scale_deg_s;
  return WorldVelocity{std::cos(yaw) * forward + std::sin(yaw) * right,
                       std::sin(yaw) * forward - std::cos(yaw) * right, up,
                       -yaw_cw_deg_s * std::numbers::pi / 180.0};
}

namespace {

template <typename... Args>
std::string printf_string(const char* format, Args... args) {
  const int n = std::snprintf(nullptr, 0, format, args...);
  if (n <= 0) return {};
  std::string out(static_cast<std::size_t>(n) + 1, '\0');
  std::snprintf(out.data(), out.size(), format, args...);
  out.pop_back();
  return out;
}

}  // namespace

std::string format_state(const TelloState& s) {
  std::string out;
  if (s.mission_pad) {
    const auto& p = *s.mission_pad;
    out += printf_string("mid:%d;x:%d;y:%d;z:%d;mpry:%d,%d,%d;", p.id, p.x_cm, p.y_cm, p.z_cm,
                         p.pitch_roll_yaw_deg[0], p.pitch_roll_yaw_deg[1], p.pitch_roll_yaw_deg[2]);
  }
  out += printf_string(
      "pitch:%d;roll:%d;yaw:%d;vgx:%d;vgy:%d;vgz:%d;templ:%d;temph:%d;tof:%d;h:%d;bat:%d;baro:%.2f;"
      "time:%d;agx:%.2f;agy:%.2f;agz:%.2f;\r\n",
      s.pitch_deg, s.roll_deg, s.yaw_deg, s.vgx_dm_s.value_or(0), s.vgy_dm_s.value_or(0), s.vgz_dm_s.value_or(0),
      s.temp_low_c.value_or(0), s.temp_high_c.value_or(0), s.tof_cm.value_or(0), s.height_cm, s.battery_pct,
      s.baro_m.value_or(0.0), s.motor_time_s.value_or(0), s.agx_mg.value_or(0.0), s.agy_mg.value_or(0.0),
      s.agz_mg.value_or(0.0));
  return out;
}

}  // namespace flock::tello
