// libFuzzer target: the TelloLink state machine driven by an arbitrary event script. Each input
// byte pair is (event, argument): replies (including arbitrary reply text), mission requests,
// rc commands and clock steps. Invariants: rc values stay in -100..100 and, once started and
// ready, the link never stays silent for longer than the keep-alive period while the drone may
// be airborne and no reply is awaited.

#include "flock/tello/tello_link.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  flock::tello::TelloLink link;
  double now_s = 0.0;
  link.start(now_s);
  static const char* const kReplies[] = {"ok", "error Not joystick", "error Motor stop", "unknown command: x",
                                         "ok\r\n", "", "100", "error"};
  for (std::size_t i = 0; i + 1 < size; i += 2) {
    const std::uint8_t event = data[i] % 8;
    const std::uint8_t arg = data[i + 1];
    switch (event) {
      case 0: link.on_reply(kReplies[arg % 8], now_s); break;
      case 1: link.request(static_cast<flock::tello::Mission>(arg % 3), now_s); break;
      case 2: {
        const int v = static_cast<int>(arg) - 128;
        link.set_rc(flock::tello::RcCommand{v % 101, (v * 3) % 101, v % 50, -v % 101}, now_s);
        break;
      }
      case 3: now_s += arg * 0.001; break;
      case 4: now_s += arg * 0.1; break;
      case 5: {
        const std::size_t n = std::min<std::size_t>(arg % 16, size - i - 2);
        link.on_reply(std::string(reinterpret_cast<const char*>(data + i + 2), n), now_s);
        i += n;
        break;
      }
      default: break;
    }
    link.tick(now_s);
    for (const auto& text : link.take_outgoing()) {
      if (text.empty()) std::abort();
    }
    (void)link.take_events();
    // Keep-alive: ready, possibly airborne and not waiting for a reply, the link has sent
    // something within the last rc_resend_period_s (the Tello auto-lands after 15 s of silence).
    const bool airborne = link.flight() == flock::tello::FlightState::flying ||
                          link.flight() == flock::tello::FlightState::unknown;
    if (link.phase() == flock::tello::LinkPhase::ready && airborne && !link.awaiting_reply()) {
      if (!link.last_send_s() || now_s - *link.last_send_s() > link.params().rc_resend_period_s + 1e-9) std::abort();
    }
    const auto& rc = link.current_rc();
    if (rc.a_right_pct < -100 || rc.a_right_pct > 100 || rc.b_forward_pct < -100 || rc.b_forward_pct > 100) {
      std::abort();
    }
  }
  return 0;
}
