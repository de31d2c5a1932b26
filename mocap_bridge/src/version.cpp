#include "flock/natnet/messages.hpp"

#include <charconv>

namespace flock::natnet {

std::expected<Version, std::string> parse_version(std::string_view text) {
  const auto bad = [&] {
    return std::unexpected("NatNet version '" + std::string(text) + "': expected MAJOR.MINOR[.BUILD.REVISION], e.g. 4.1");
  };
  std::array<int, 4> parts{};
  std::size_t count = 0;
  std::string_view rest = text;
  while (count < 4) {
    const auto dot = rest.find('.');
    const auto part = rest.substr(0, dot);
    int value = 0;
    const auto r = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || r.ec != std::errc{} || r.ptr != part.data() + part.size() || value < 0 || value > 255) {
      return bad();
    }
    parts[count++] = value;
    if (dot == std::string_view::npos) break;
    rest.remove_prefix(dot + 1);
    if (count == 4) return bad();
  }
  if (count != 2 && count != 4) return bad();
  if (parts[0] < 2 || parts[0] > 9) return bad();
  return Version{parts[0], parts[1], parts[2], parts[3]};
}

}  // namespace flock::natnet
