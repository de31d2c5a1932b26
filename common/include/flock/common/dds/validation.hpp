#pragma once
// Sample validation at the DDS boundary: a sample with a non-finite number, a value outside the
// physical limits, an enum value outside its IDL range, a stamp more than max_future_stamp_s ahead
// of the receiver's wall clock, an id outside 1..max_id, or an id another writer already owns is
// rejected before it reaches the controller (a consumer of a rejected velocity command hovers).
// Mission stamps are MissionGate's business (an EMERGENCY_STOP is obeyed whatever its stamp). RejectLog counts every rejection and logs each distinct
// (topic, reason, id) once, with the offending detail.

#include "flock/common/app/clock.hpp"

#include <flock/msg/flock_msgs.h>

#include <spdlog/logger.h>

#include <atomic>
#include <cstdint>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>

namespace flock::dds {

/// kNotOwner: with security, a state or velocity_command for a vehicle its writer's identity does not own.
enum class RejectReason { kNotFinite, kOutOfRange, kBadId, kDuplicateId, kNotOwner };
inline constexpr RejectReason kRejectReasons[] = {RejectReason::kNotFinite, RejectReason::kOutOfRange,
                                                  RejectReason::kBadId, RejectReason::kDuplicateId,
                                                  RejectReason::kNotOwner};
std::string_view to_string(RejectReason r);

/// UavState.neighbour_ids is sequence<unsigned long, 32> in idl/flock_msgs.idl.
inline constexpr std::size_t kMaxNeighbourIds = 32;

struct ValidationLimits {
  double max_abs_position_m = 1000.0;
  double max_speed_mps = 20.0;
  double max_input_mps2 = 50.0;
  std::uint32_t max_id = 254;
  double max_future_stamp_s = 1.0;  ///< clock offset between hosts tolerated in sample stamps
};

struct Rejection {
  RejectReason reason;
  std::string detail;
};

std::optional<Rejection> validate(const msg::MocapPose& s, const ValidationLimits& limits,
                                  std::int64_t now_wall_ns = app::wall_now_ns());
std::optional<Rejection> validate(const msg::UavState& s, const ValidationLimits& limits,
                                  std::int64_t now_wall_ns = app::wall_now_ns());
std::optional<Rejection> validate(const msg::VelocityCommand& s, const ValidationLimits& limits,
                                  std::int64_t now_wall_ns = app::wall_now_ns());
std::optional<Rejection> validate(const msg::MissionCommand& s, const ValidationLimits& limits);

class RejectLog {
 public:
  explicit RejectLog(std::shared_ptr<spdlog::logger> log) : log_(std::move(log)) {}
  void reject(std::string_view topic, std::uint32_t id, const Rejection& r);
  std::uint64_t total() const { return total_.load(); }
  std::uint64_t count(RejectReason r) const { return by_reason_[static_cast<int>(r)].load(); }

 private:
  std::shared_ptr<spdlog::logger> log_;
  std::atomic<std::uint64_t> total_{0};
  std::atomic<std::uint64_t> by_reason_[std::size(kRejectReasons)]{};
  std::mutex mutex_;
  std::set<std::tuple<std::string, int, std::uint32_t>> logged_;
};

}  // namespace flock::dds
