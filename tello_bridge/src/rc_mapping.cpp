#include "flock/tello/rc_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace flock::tello {
namespace {

int to_percent(double value, double full_scale) {
  const double pct = std::round(100.0 * value / full_scale);
  return static_cast<int>(std::clamp(pct, -100.0, 100.0));
}

}  // namespace

RcCommand map_world_velocity_to_rc(const WorldVelocity& v, double yaw, const RcScale& scale) {
  const bool finite = std::isfinite(v.vx_enu_mps) && std::isfinite(v.vy_enu_mps) && std::isfinite(v.vz_enu_mps) &&
                      std::isfinite(v.yaw_rate_enu_rad_s) && std::isfinite(yaw);
  if (!finite) return kRcHover;
  const double speed_mps = std::clamp(scale.speed_cm_s, kMinSpeedCmS, kMaxSpeedCmS) / 100.0;
  const double forward = std::cos(yaw) * v.vx_enu_mps + std::sin(yaw) * v.vy_enu_mps;
  const double right = std::sin(yaw) * v.vx_enu_mps - std::cos(yaw) * v.vy_enu_mps;
  const double yaw_cw_deg_s = -v.yaw_rate_enu_rad_s * 180.0 / std::numbers::pi;
  const double yaw_full = scale.yaw_full_scale_deg_s > 0.0 ? scale.yaw_full_scale_deg_s : 100.0;
  return RcCommand{to_percent(right, speed_mps), to_percent(forward, speed_mps), to_percent(v.vz_enu_mps, speed_mps),
                   to_percent(yaw_cw_deg_s, yaw_full)};
}

std::string format_rc(const RcCommand& rc) {
  return "rc " + std::to_string(rc.a_right_pct) + " " + std::to_string(rc.b_forward_pct) + " " +
         std::to_string(rc.c_up_pct) + " " + std::to_string(rc.d_yaw_cw_pct);
}

}  // namespace flock::tello
