#include "flock/tello/drone_map.hpp"

#include "flock/common/number_parse.hpp"

#include <array>

namespace flock::tello {
namespace {

bool is_dotted_quad(std::string_view s) {
  int parts = 0;
  while (true) {
    const auto dot = s.find('.');
    const auto part = s.substr(0, dot);
    const auto v = parse::integer_in(part, "octet", 0, 255);
    if (!v || part.size() > 3) return false;
    ++parts;
    if (dot == std::string_view::npos) break;
    s.remove_prefix(dot + 1);
  }
  return parts == 4;
}

}  // namespace

std::expected<DroneAddress, std::string> parse_drone_mapping(std::string_view text) {
  const auto bad = [&](std::string_view why) {
    return std::unexpected("--drone '" + std::string(text) + "': " + std::string(why) +
                           " (expected VEHICLE_ID=IPV4[:PORT], e.g. 2=192.168.10.1)");
  };
  const auto eq = text.find('=');
  if (eq == std::string_view::npos) return bad("no '='");
  const auto vehicle = parse::vehicle_id(text.substr(0, eq), "vehicle id");
  if (!vehicle) return bad(vehicle.error());
  std::string_view address = text.substr(eq + 1);
  DroneAddress out;
  out.vehicle_id = static_cast<int>(*vehicle);
  if (const auto colon = address.find(':'); colon != std::string_view::npos) {
    const auto port = parse::integer_in(address.substr(colon + 1), "port", 1, 65535);
    if (!port) return bad(port.error());
    out.port = static_cast<std::uint16_t>(*port);
    address = address.substr(0, colon);
  }
  if (!is_dotted_quad(address)) return bad("not an IPv4 address");
  out.ip = std::string(address);
  return out;
}

}  // namespace flock::tello
