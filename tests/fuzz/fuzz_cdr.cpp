// libFuzzer target: a DDS payload (encapsulation header + CDR, as a reader receives it) for every
// topic type. The first byte picks the type, the rest is the payload. Invariants:
//  - deserialisation of any bytes either succeeds or throws fastcdr's exception, nothing else;
//  - a decoded sample re-serialises to bytes that decode and re-serialise to the same bytes;
//  - a sample that validate() accepts really is inside the limits (checked here independently of
//    validation.cpp): ids in 1..max_id, every number finite, |vectors| within the limits, enums in
//    the IDL's range, neighbour list within its IDL bound, stamp not too far ahead.
#include "flock/common/dds/validation.hpp"

#include <flock/msg/flock_msgs.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace {

using flock::dds::ValidationLimits;
namespace msg = flock::msg;

constexpr std::int64_t kNowNs = 1'700'000'000'000'000'000;  // a fixed wall clock: reproducible
const ValidationLimits kLimits{};

void require(bool ok) {
  if (!ok) std::abort();
}

bool finite(const msg::Vector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
bool within(const msg::Vector3& v, double limit) {
  return finite(v) && std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z()) <= limit;
}
bool id_ok(std::uint32_t id) { return id >= 1 && id <= kLimits.max_id; }
bool stamp_ok(std::int64_t stamp_ns) {
  return (static_cast<double>(stamp_ns) - static_cast<double>(kNowNs)) * 1e-9 <= kLimits.max_future_stamp_s;
}

template <typename T>
std::vector<char> serialize(T& sample) {
  std::vector<char> out(T::getCdrSerializedSize(sample) + 64);
  eprosima::fastcdr::FastBuffer buffer(out.data(), out.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  sample.serialize(cdr);
  out.resize(cdr.getSerializedDataLength());
  return out;
}

template <typename T>
bool deserialize(const char* data, std::size_t size, T& sample) {
  // fastcdr reads through a non-const pointer but does not write to it.
  eprosima::fastcdr::FastBuffer buffer(const_cast<char*>(data), size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    sample.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  return true;
}

template <typename T>
void round_trip(T& sample) {
  const std::vector<char> once = serialize(sample);
  T again;
  require(deserialize(once.data(), once.size(), again));
  require(serialize(again) == once);
}

void check(const msg::MocapPose& s) {
  if (flock::dds::validate(s, kLimits, kNowNs)) return;
  require(id_ok(s.id()) && stamp_ok(s.stamp_ns()));
  require(within(s.position_enu_m(), kLimits.max_abs_position_m));
  const auto& q = s.orientation();
  require(std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()) && std::isfinite(q.w()));
  if (s.velocity_valid()) require(within(s.velocity_enu_mps(), kLimits.max_speed_mps));
}

void check(const msg::UavState& s) {
  if (flock::dds::validate(s, kLimits, kNowNs)) return;
  require(id_ok(s.id()) && stamp_ok(s.stamp_ns()));
  require(within(s.position_enu_m(), kLimits.max_abs_position_m));
  require(within(s.velocity_enu_mps(), kLimits.max_speed_mps));
  require(within(s.last_input_enu_mps2(), kLimits.max_input_mps2));
  require(static_cast<std::uint32_t>(s.role()) <= msg::ROLE_LEADER);
  require(static_cast<std::uint32_t>(s.mode()) <= msg::MODE_EMERGENCY);
  require(static_cast<std::uint32_t>(s.reason()) <= msg::REASON_LINK_DEGRADED);
  require(s.neighbour_ids().size() <= 32);  // sequence<unsigned long, 32>
}

void check(const msg::VelocityCommand& s) {
  if (flock::dds::validate(s, kLimits, kNowNs)) return;
  require(id_ok(s.id()) && stamp_ok(s.stamp_ns()));
  require(static_cast<std::uint32_t>(s.mode()) <= msg::MODE_EMERGENCY);
  require(within(s.velocity_enu_mps(), kLimits.max_speed_mps));
  require(within(s.input_ff_enu_mps2(), kLimits.max_input_mps2));
  require(std::isfinite(s.yaw_rate_radps()));
}

void check(const msg::MissionCommand& s) {
  if (flock::dds::validate(s, kLimits)) return;
  require(s.target_id() <= kLimits.max_id);
  require(static_cast<std::uint32_t>(s.kind()) <= msg::MISSION_JOG);
  if (s.kind() == msg::MISSION_JOG) {
    require(within(s.jog_velocity_enu_mps(), kLimits.max_speed_mps));
    require(std::isfinite(s.jog_duration_s()) && s.jog_duration_s() >= 0 && s.jog_duration_s() <= 60);
  }
}

void check(const msg::SwarmMetrics&) {}   // no consumer validates metrics (the monitor writes them)
void check(const msg::VehicleStatus&) {}  // read by the monitor for display only

template <typename T>
void fuzz(const char* data, std::size_t size) {
  T sample;
  if (!deserialize(data, size, sample)) return;
  round_trip(sample);
  check(sample);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const char* payload = reinterpret_cast<const char*>(data + 1);
  const std::size_t n = size - 1;
  switch (data[0] % 6) {
    case 0: fuzz<msg::MocapPose>(payload, n); break;
    case 1: fuzz<msg::UavState>(payload, n); break;
    case 2: fuzz<msg::VelocityCommand>(payload, n); break;
    case 3: fuzz<msg::MissionCommand>(payload, n); break;
    case 4: fuzz<msg::SwarmMetrics>(payload, n); break;
    case 5: fuzz<msg::VehicleStatus>(payload, n); break;
  }
  return 0;
}
