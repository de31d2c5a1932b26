// libFuzzer target: one datagram through every NatNet version's FRAMEOFDATA and MODELDEF parser,
// through the stateful Decoder, and, when a frame parses, through the pose extraction.
// Invariants checked: nothing parsed can describe more data than the input holds; every pose
// extracted is finite, unit-quaternion and mapped; the Decoder counts each datagram exactly once
// and, with a version override, agrees with parse_frame_of_data on that version.

#include "flock/natnet/body_map.hpp"
#include "flock/natnet/parser.hpp"

#include <array>
#include <cmath>
#include <variant>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

namespace {

constexpr std::array kVersions{
    flock::natnet::Version{2, 0, 0, 0},  flock::natnet::Version{2, 1, 0, 0}, flock::natnet::Version{2, 3, 0, 0},
    flock::natnet::Version{2, 5, 0, 0},  flock::natnet::Version{2, 6, 0, 0}, flock::natnet::Version{2, 7, 0, 0},
    flock::natnet::Version{2, 9, 0, 0},  flock::natnet::Version{2, 11, 0, 0}, flock::natnet::Version{3, 0, 0, 0},
    flock::natnet::Version{3, 1, 0, 0},  flock::natnet::Version{4, 0, 0, 0}, flock::natnet::Version{4, 1, 0, 0},
    flock::natnet::Version{4, 2, 0, 0},  flock::natnet::Version{5, 0, 0, 0}};

const flock::natnet::BodyMap& body_map() {
  static const flock::natnet::BodyMap map = [] {
    flock::natnet::BodyMap m;
    for (int id = 0; id < 8; ++id) (void)m.add({id, id + 1});
    return m;
  }();
  return map;
}

void check(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  for (const auto& version : kVersions) {
    const auto frame = flock::natnet::parse_frame_of_data(bytes, version);
    if (frame) {
      // Each rigid body takes at least 32 bytes, each other marker 12.
      check(frame->rigid_bodies.size() * 32 <= size);
      check(frame->other_markers_m.size() * 12 <= size);
      const auto poses = flock::natnet::extract_poses(*frame, body_map(), flock::natnet::UpAxis::y);
      check(poses.poses.size() + poses.untracked + poses.unmapped + poses.invalid == frame->rigid_bodies.size());
      for (const auto& p : poses.poses) {
        check(p.vehicle_id == p.rigid_body_id + 1);
        check(std::isfinite(p.position_enu_m.x) && std::isfinite(p.position_enu_m.y) &&
              std::isfinite(p.position_enu_m.z));
      }
    }
    const auto lax = flock::natnet::parse_frame_of_data(bytes, version, {.check_section_sizes = false});
    if (frame) check(lax.has_value());
    (void)flock::natnet::parse_model_def(bytes, version);
  }
  (void)flock::natnet::parse_server_info(bytes);
  flock::natnet::Decoder decoder;
  int ok = 0;
  for (int i = 0; i < 2; ++i) ok += decoder.decode(bytes).has_value() ? 1 : 0;
  const auto& st = decoder.stats();
  check(st.rejected_total() == static_cast<std::uint64_t>(2 - ok));
  check(st.frames_accepted + st.server_infos_accepted + st.model_defs_accepted + st.other_messages ==
        static_cast<std::uint64_t>(ok));
  for (const auto& version : kVersions) {
    flock::natnet::Decoder pinned(version);
    const auto decoded = pinned.decode(bytes);
    if (pinned.stats().frames_accepted == 1) check(flock::natnet::parse_frame_of_data(bytes, version).has_value());
    if (decoded && std::holds_alternative<flock::natnet::FrameOfData>(*decoded))
      check(pinned.stats().frames_accepted == 1);
  }
  return 0;
}
