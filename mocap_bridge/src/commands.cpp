#include "flock/natnet/commands.hpp"

#include <algorithm>
#include <cstring>

namespace flock::natnet {
namespace {

std::vector<std::byte> with_header(MessageId id, std::size_t payload_bytes) {
  std::vector<std::byte> out(kHeaderBytes + payload_bytes);
  const auto id_raw = static_cast<std::uint16_t>(id);
  const auto len = static_cast<std::uint16_t>(payload_bytes);
  std::memcpy(out.data(), &id_raw, 2);
  std::memcpy(out.data() + 2, &len, 2);
  return out;
}

}  // namespace

std::vector<std::byte> encode_connect(std::string_view client_name, std::array<std::uint8_t, 4> app_version,
                                      std::array<std::uint8_t, 4> natnet_version, MessageId id) {
  auto out = with_header(id, kFixedNameBytes + 8);
  const std::size_t name_bytes = std::min(client_name.size(), kFixedNameBytes - 1);
  std::memcpy(out.data() + kHeaderBytes, client_name.data(), name_bytes);
  std::memcpy(out.data() + kHeaderBytes + kFixedNameBytes, app_version.data(), 4);
  std::memcpy(out.data() + kHeaderBytes + kFixedNameBytes + 4, natnet_version.data(), 4);
  return out;
}

std::vector<std::byte> encode_empty(MessageId id) { return with_header(id, 0); }

std::vector<std::byte> encode_request(std::string_view command) {
  const std::size_t text_bytes = std::min<std::size_t>(command.size(), 1000);
  auto out = with_header(MessageId::request, text_bytes + 1);
  std::memcpy(out.data() + kHeaderBytes, command.data(), text_bytes);
  return out;
}

}  // namespace flock::natnet
