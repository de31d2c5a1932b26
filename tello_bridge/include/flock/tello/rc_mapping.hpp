#pragma once
// World-frame velocity -> Tello `rc a b c d`.
//
// Input: v* in ENU (x east, y north, z up) in m/s, the drone's yaw ψ from mocap (ENU, rad,
// counter-clockwise from +x) and an ENU yaw rate (rad/s, CCW positive).
// Body frame of `rc`: a = right (+) / left (−), b = forward (+) / back (−), c = up (+) / down (−),
// d = yaw clockwise (+) / counter-clockwise (−), seen from above.
//   forward = cos ψ · vx + sin ψ · vy
//   right   = sin ψ · vx − cos ψ · vy
//   up      = vz
// Each is a percentage of the speed set with `speed x` (cm/s): value = round(100 · v / speed),
// clamped to −100..100. d is a percentage of yaw_full_scale_deg_s (the Tello does not document
// its yaw rate at d = 100; 100 °/s is an assumption to calibrate) with CW positive, so an ENU
// (CCW) yaw rate maps with a minus sign. Non-finite inputs give rc 0 0 0 0.

#include <string>

namespace flock::tello {

struct RcCommand {
  int a_right_pct = 0;
  int b_forward_pct = 0;
  int c_up_pct = 0;
  int d_yaw_cw_pct = 0;

  friend bool operator==(const RcCommand&, const RcCommand&) = default;
};

inline constexpr RcCommand kRcHover{};
inline constexpr int kMinSpeedCmS = 10;
inline constexpr int kMaxSpeedCmS = 100;

struct RcScale {
  int speed_cm_s = 100;                 ///< as set with `speed x`, 10..100
  double yaw_full_scale_deg_s = 100.0;  ///< yaw rate at d = 100
};

struct WorldVelocity {
  double vx_enu_mps = 0.0;
  double vy_enu_mps = 0.0;
  double vz_enu_mps = 0.0;
  double yaw_rate_enu_rad_s = 0.0;
};

[[nodiscard]] RcCommand map_world_velocity_to_rc(const WorldVelocity& velocity, double yaw_enu_rad,
                                                 const RcScale& scale);

/// "rc a b c d"
[[nodiscard]] std::string format_rc(const RcCommand& rc);

}  // namespace flock::tello
