#include "flock/common/dds/validation.hpp"

#include <cmath>
#include <fmt/format.h>

namespace flock::dds {
namespace {

bool finite(const msg::Vector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}
double norm(const msg::Vector3& v) { return std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z()); }

std::optional<Rejection> check_id(std::uint32_t id, const ValidationLimits& l) {
  if (id == 0 || id > l.max_id) {
    return Rejection{RejectReason::kBadId, fmt::format("id {} outside 1..{}", id, l.max_id)};
  }
  return std::nullopt;
}

std::optional<Rejection> check_vec(const msg::Vector3& v, double limit, std::string_view what) {
  if (!finite(v)) return Rejection{RejectReason::kNotFinite, fmt::format("{} is not finite", what)};
  if (norm(v) > limit) {
    return Rejection{RejectReason::kOutOfRange,
                     fmt::format("|{}| = {:.3g} exceeds {:.3g}", what, norm(v), limit)};
  }
  return std::nullopt;
}

std::optional<Rejection> check_stamp(std::int64_t stamp_ns, std::int64_t now_ns, const ValidationLimits& l) {
  const double ahead_s = app::stamp_difference_s(stamp_ns, now_ns);
  if (ahead_s > l.max_future_stamp_s) {
    return Rejection{RejectReason::kOutOfRange,
                     fmt::format("stamp {:.3f} s in the future (limit {:.3f} s)", ahead_s, l.max_future_stamp_s)};
  }
  return std::nullopt;
}

}  // namespace

std::string_view to_string(RejectReason r) {
  switch (r) {
    case RejectReason::kNotFinite: return "not-finite";
    case RejectReason::kOutOfRange: return "out-of-range";
    case RejectReason::kBadId: return "bad-id";
    case RejectReason::kDuplicateId: return "duplicate-id";
    case RejectReason::kNotOwner: return "not-owner";
  }
  return "?";
}

std::optional<Rejection> validate(const msg::MocapPose& s, const ValidationLimits& l, std::int64_t now_ns) {
  if (auto r = check_id(s.id(), l)) return r;
  if (auto r = check_stamp(s.stamp_ns(), now_ns, l)) return r;
  if (auto r = check_vec(s.position_enu_m(), l.max_abs_position_m, "position")) return r;
  const auto& q = s.orientation();
  if (!std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z()) || !std::isfinite(q.w())) {
    return Rejection{RejectReason::kNotFinite, "orientation is not finite"};
  }
  if (s.velocity_valid()) {
    if (auto r = check_vec(s.velocity_enu_mps(), l.max_speed_mps, "velocity")) return r;
  }
  return std::nullopt;
}

std::optional<Rejection> validate(const msg::UavState& s, const ValidationLimits& l, std::int64_t now_ns) {
  if (auto r = check_id(s.id(), l)) return r;
  if (auto r = check_stamp(s.stamp_ns(), now_ns, l)) return r;
  if (auto r = check_vec(s.position_enu_m(), l.max_abs_position_m, "position")) return r;
  if (auto r = check_vec(s.velocity_enu_mps(), l.max_speed_mps, "velocity")) return r;
  if (auto r = check_vec(s.last_input_enu_mps2(), l.max_input_mps2, "last input")) return r;
  if (static_cast<std::uint32_t>(s.role()) > msg::ROLE_LEADER || static_cast<std::uint32_t>(s.mode()) > msg::MODE_EMERGENCY ||
      static_cast<std::uint32_t>(s.reason()) > msg::REASON_LINK_DEGRADED) {
    return Rejection{RejectReason::kOutOfRange,
                     fmt::format("role {}, mode {} or reason {} out of range", static_cast<std::uint32_t>(s.role()),
                                 static_cast<std::uint32_t>(s.mode()), static_cast<std::uint32_t>(s.reason()))};
  }
  // The IDL bounds the list (sequence<unsigned long, 32>), but fastcdr 1 reads any length: a sample
  // with more would reach the monitor's CSV and every consumer unbounded (found by fuzz_cdr).
  if (s.neighbour_ids().size() > kMaxNeighbourIds) {
    return Rejection{RejectReason::kOutOfRange,
                     fmt::format("{} neighbour ids, the IDL allows {}", s.neighbour_ids().size(), kMaxNeighbourIds)};
  }
  return std::nullopt;
}

std::optional<Rejection> validate(const msg::VelocityCommand& s, const ValidationLimits& l, std::int64_t now_ns) {
  if (auto r = check_id(s.id(), l)) return r;
  if (static_cast<std::uint32_t>(s.mode()) > msg::MODE_EMERGENCY) {
    return Rejection{RejectReason::kOutOfRange, fmt::format("mode {} unknown", static_cast<std::uint32_t>(s.mode()))};
  }
  if (auto r = check_stamp(s.stamp_ns(), now_ns, l)) return r;
  if (auto r = check_vec(s.velocity_enu_mps(), l.max_speed_mps, "velocity command")) return r;
  if (auto r = check_vec(s.input_ff_enu_mps2(), l.max_input_mps2, "input feed-forward")) return r;
  if (!std::isfinite(s.yaw_rate_radps())) return Rejection{RejectReason::kNotFinite, "yaw rate is not finite"};
  return std::nullopt;
}

std::optional<Rejection> validate(const msg::MissionCommand& s, const ValidationLimits& l) {
  if (s.target_id() > l.max_id) {
    return Rejection{RejectReason::kBadId, fmt::format("target id {} above {}", s.target_id(), l.max_id)};
  }
  if (static_cast<std::uint32_t>(s.kind()) > msg::MISSION_JOG) {
    return Rejection{RejectReason::kOutOfRange,
                     fmt::format("mission kind {} unknown", static_cast<std::uint32_t>(s.kind()))};
  }
  if (s.kind() == msg::MISSION_JOG) {
    if (auto r = check_vec(s.jog_velocity_enu_mps(), l.max_speed_mps, "jog velocity")) return r;
    if (!std::isfinite(s.jog_duration_s()) || s.jog_duration_s() < 0 || s.jog_duration_s() > 60) {
      return Rejection{RejectReason::kOutOfRange, "jog duration outside 0..60 s"};
    }
  }
  return std::nullopt;
}

void RejectLog::reject(std::string_view topic, std::uint32_t id, const Rejection& r) {
  ++total_;
  ++by_reason_[static_cast<int>(r.reason)];
  std::lock_guard lock(mutex_);
  if (logged_.emplace(std::string(topic), static_cast<int>(r.reason), id).second) {
    log_->warn("rejected {} sample (id {}): {}: {} (further rejections of this kind are counted, "
               "not logged)", topic, id, to_string(r.reason), r.detail);
  }
}

}  // namespace flock::dds
