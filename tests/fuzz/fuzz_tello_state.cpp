// libFuzzer target: Tello state strings through parse_state and the counting StateDecoder.

#include "flock/tello/state.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto state = flock::tello::parse_state(text);
  if (state && (state->battery_pct < 0 || state->battery_pct > 100)) std::abort();
  flock::tello::StateDecoder decoder;
  const auto decoded = decoder.decode(text);
  if (decoded.has_value() != state.has_value()) std::abort();
  if (decoder.stats().accepted + decoder.stats().rejected_total() != 1) std::abort();
  return 0;
}
