#include "flock/common/dds/mission_gate.hpp"

#include "flock/common/app/clock.hpp"
#include "flock/common/dds/convert.hpp"

#include <fmt/format.h>

namespace flock::dds {
namespace {
std::string kind_name(msg::MissionKind k) {
  if (static_cast<std::uint32_t>(k) > msg::MISSION_JOG) return fmt::format("kind {}", static_cast<std::uint32_t>(k));
  return std::string(to_string(from_msg(k)));
}
}  // namespace

std::string to_string(const WriterGuid& g) {
  std::string s;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (i == 12) s += '|';
    else if (i > 0) s += '.';
    s += fmt::format("{:02x}", g[i]);
  }
  return s;
}

WriterGuid writer_guid(const eprosima::fastdds::dds::SampleInfo& info) {
  const auto& g = info.sample_identity.writer_guid();
  WriterGuid out{};
  for (std::size_t i = 0; i < 12; ++i) out[i] = g.guidPrefix.value[i];
  for (std::size_t i = 0; i < 4; ++i) out[12 + i] = g.entityId.value[i];
  return out;
}

bool MissionGate::admit(const msg::MissionCommand& m, const eprosima::fastdds::dds::SampleInfo& info,
                        spdlog::logger& log) {
  const MissionVerdict v = check(m, writer_guid(info), app::wall_now_ns());
  if (!v.reason.empty()) {
    if (v.warn) log.warn("{}", v.reason);
    else log.info("{}", v.reason);
  }
  return v.accept;
}

MissionVerdict MissionGate::check(const msg::MissionCommand& m, const WriterGuid& writer, std::int64_t now_wall_ns) {
  const double ahead_s = app::stamp_difference_s(m.stamp_ns(), now_wall_ns);
  const bool future = ahead_s > static_cast<double>(max_future_ns_) * 1e-9;
  const auto seen = last_seq_.find(writer);
  if (m.kind() == msg::MISSION_EMERGENCY_STOP) {
    if (seen == last_seq_.end() || m.seq() > seen->second) last_seq_[writer] = m.seq();
    if (!future) return {true, false, {}};
    return {true, true,
            fmt::format("EMERGENCY_STOP from writer {} is stamped {:.3f} s in the future; obeyed anyway",
                        to_string(writer), ahead_s)};
  }
  if (future) {
    return {false, true,
            fmt::format("mission {} (seq {}) from writer {} refused: stamped {:.3f} s in the future "
                        "(limit {:.3f} s); check that host's clock",
                        kind_name(m.kind()), m.seq(), to_string(writer), ahead_s,
                        static_cast<double>(max_future_ns_) * 1e-9)};
  }
  if (seen != last_seq_.end() && m.seq() <= seen->second) {
    return {false, false,
            fmt::format("mission {} (seq {}) from writer {} dropped: not after seq {} of the same writer",
                        kind_name(m.kind()), m.seq(), to_string(writer), seen->second)};
  }
  last_seq_[writer] = m.seq();
  return {true, false, {}};
}

bool ArmingGuard::obey_emergency_command(msg::Mode mode) {
  if (mode != msg::MODE_EMERGENCY) {
    awaiting_rearm_ = false;
    return false;
  }
  return !awaiting_rearm_;
}

}  // namespace flock::dds
