#pragma once
// A closing-speed limit toward airframes that cannot get out of the way. The leader flies its path
// and no potential pulls it away from anyone; the followers that flock avoid it themselves, but a
// vehicle that hovers blind (pose lost), lands, has its motors off, or whose state is lost does not.
// Toward each such airframe j the commanded velocity's closing component is limited to
//     v·n_j ≤ max(0, d_j − d_stop) / τ,        n_j = (p_j − p_i)/d_j,
// so the vehicle may approach at speed only while far away, stops closing in at d_stop, and keeps
// every motion across or away from j. Toward a moving airframe the limit is relative to its motion
// (Airframe below). Pure: the caller says which airframes are passive.

#include "flock/core/types.hpp"

#include <span>
#include <vector>

namespace flock::core {

struct SeparationGuard {
  double stop_distance_m = 0.34;  ///< closing speed reaches zero here (centre to centre)
  double closing_time_s = 1.0;    ///< τ: the allowed closing speed is the gap beyond d_stop over τ
};

/// Another airframe as the guard sees it. A moving one may be closed in on as fast as it moves away:
/// toward j the limit is v·n_j ≤ v_j·n_j + max(0, d_j − d_stop)/τ (v_j = 0 for a passive one), so a
/// vehicle that keeps its distance, flying with us, costs nothing, and one that comes at us is
/// backed away from.
struct Airframe {
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
};

/// v_cmd with its closing component toward each airframe limited as above; the limits are applied
/// one airframe after another (each removes only its own excess component). Airframes at the
/// vehicle's own position (distance below 1e-6 m) give no direction and are skipped, as are
/// non-finite ones.
Vec3 limit_closing_speed(const Vec3& position_m, const Vec3& velocity_cmd_mps, std::span<const Airframe> airframes,
                         const SeparationGuard& guard);
/// The same for passive airframes given by position only (velocity zero).
Vec3 limit_closing_speed(const Vec3& position_m, const Vec3& velocity_cmd_mps,
                         std::span<const Vec3> passive_positions_m, const SeparationGuard& guard);

}  // namespace flock::core
