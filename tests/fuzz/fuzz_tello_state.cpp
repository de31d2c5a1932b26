// libFuzzer target: Tello state strings through parse_state and the counting StateDecoder, and
// the same bytes as a command to the TelloEmulator (the virtual lab parses outside text too).

#include "flock/tello/state.hpp"
#include "flock/tello/tello_emulator.hpp"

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
  if (state) {
    // What the emulator formats must parse again (unless extreme floats make it overlong).
    const std::string formatted = flock::tello::format_state(*state);
    if (formatted.size() <= flock::tello::kMaxStateBytes && !flock::tello::parse_state(formatted)) std::abort();
  }
  flock::tello::TelloEmulator emulator(flock::tello::TelloEmulatorParams{.takeoff_s = 0.0});
  (void)emulator.handle("command", 0.0);
  (void)emulator.handle("takeoff", 0.0);
  emulator.tick(0.0);
  (void)emulator.handle(text, 1.0);
  const auto rc = emulator.rc();
  if (rc.a_right_pct < -100 || rc.a_right_pct > 100 || rc.d_yaw_cw_pct < -100 || rc.d_yaw_cw_pct > 100) std::abort();
  return 0;
}
