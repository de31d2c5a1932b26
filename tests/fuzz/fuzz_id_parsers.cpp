// libFuzzer target: the --drone and --body parsers and the strict number parser under them.
// Invariants: whatever parses has a vehicle id in 1..254 (the DDS id range), a port in 1..65535
// and a dotted-quad address; printing what was parsed and parsing it again gives the same values;
// a number accepted by flock::parse is finite and inside the range asked for.
#include "flock/common/number_parse.hpp"
#include "flock/natnet/body_map.hpp"
#include "flock/tello/drone_map.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

void check(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (const auto d = flock::tello::parse_drone_mapping(text)) {
    check(d->vehicle_id >= 1 && d->vehicle_id <= 254);
    check(!d->port || *d->port >= 1);
    const std::string again = std::to_string(d->vehicle_id) + "=" + d->ip +
                              (d->port ? ":" + std::to_string(*d->port) : std::string());
    const auto r = flock::tello::parse_drone_mapping(again);
    check(r && r->vehicle_id == d->vehicle_id && r->ip == d->ip && r->port == d->port);
  }
  if (const auto b = flock::natnet::parse_body_mapping(text)) {
    check(b->vehicle_id >= 1 && b->vehicle_id <= 254);
    const auto r = flock::natnet::parse_body_mapping(std::to_string(b->rigid_body_id) + ":" + std::to_string(b->vehicle_id));
    check(r && r->rigid_body_id == b->rigid_body_id && r->vehicle_id == b->vehicle_id);
  }
  if (const auto v = flock::parse::double_in(text, "x", -1e3, 1e3)) check(std::isfinite(*v) && *v >= -1e3 && *v <= 1e3);
  if (const auto v = flock::parse::integer_in(text, "n", -7, 300)) check(*v >= -7 && *v <= 300);
  if (const auto v = flock::parse::vehicle_id(text, "id")) check(*v >= 1 && *v <= 254);
  return 0;
}
