#pragma once
// `--drone 2=192.168.10.1` (vehicle 2 is the Tello at that address) with an optional port,
// `--drone 3=127.0.0.3:9000`. Pure parsing; the address is checked as a dotted quad.

#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>

namespace flock::tello {

struct DroneAddress {
  int vehicle_id = 0;
  std::string ip;
  std::optional<std::uint16_t> port;  ///< default: --tello-port
};

[[nodiscard]] std::expected<DroneAddress, std::string> parse_drone_mapping(std::string_view text);

}  // namespace flock::tello
