#pragma once
// Client -> server command datagrams (header included), ready to send to the command port.

#include "flock/natnet/messages.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace flock::natnet {

/// CONNECT (and DISCOVERY, same body): name[256], app version[4], NatNet version[4].
/// `client_name` is cut to 255 bytes so the NUL always fits.
[[nodiscard]] std::vector<std::byte> encode_connect(std::string_view client_name,
                                                    std::array<std::uint8_t, 4> app_version,
                                                    std::array<std::uint8_t, 4> natnet_version,
                                                    MessageId id = MessageId::connect);
[[nodiscard]] std::vector<std::byte> encode_empty(MessageId id);
[[nodiscard]] inline std::vector<std::byte> encode_keep_alive() { return encode_empty(MessageId::keep_alive); }
[[nodiscard]] inline std::vector<std::byte> encode_request_model_def() {
  return encode_empty(MessageId::request_model_def);
}
/// REQUEST (id 2) with a NUL-terminated text command such as "TestRequest".
[[nodiscard]] std::vector<std::byte> encode_request(std::string_view command);

}  // namespace flock::natnet
