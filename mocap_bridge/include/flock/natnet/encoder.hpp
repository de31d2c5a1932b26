#pragma once
// Server-side NatNet encoding, for emulating Motive (the virtual lab, test servers): FRAMEOFDATA
// for any supported version (4.1+ section sizes included), SERVERINFO and a MODELDEF holding
// rigid-body descriptions, plus the inverse of the ENU conversion. Before 3.0 rigid bodies are
// written with no markers (legacy_marker_count is not reproduced). Output is one datagram,
// header included; a frame too large for the 16-bit length is an error.

#include "flock/natnet/frame_conversion.hpp"
#include "flock/natnet/messages.hpp"

#include <cstddef>
#include <expected>
#include <string>
#include <vector>

namespace flock::natnet {

[[nodiscard]] std::expected<std::vector<std::byte>, std::string> encode_frame_of_data(const FrameOfData& frame,
                                                                                     Version version);
[[nodiscard]] std::vector<std::byte> encode_server_info(const ServerInfo& info);
[[nodiscard]] std::expected<std::vector<std::byte>, std::string> encode_model_def(
    const std::vector<RigidBodyDescription>& rigid_bodies, Version version);

/// Inverse of position_to_enu / orientation_to_enu.
[[nodiscard]] Vec3f position_from_enu(const Vec3d& position_enu_m, UpAxis up);
[[nodiscard]] Quatf orientation_from_enu(const Quatd& orientation_enu, UpAxis up);

}  // namespace flock::natnet
