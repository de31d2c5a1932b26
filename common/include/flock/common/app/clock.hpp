#pragma once
// Wall-clock stamps carried in samples (ns since the Unix epoch, CLOCK_REALTIME) and a monotonic
// clock for local timing (seconds since an arbitrary origin). Stamps from different hosts are only
// comparable when their clocks are synchronised; local failsafe timing never uses them.

#include <chrono>
#include <cstdint>

namespace flock::app {

inline std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// later_ns − earlier_ns in seconds, for stamps that came from outside: computed in double, since
/// the difference of two arbitrary int64 stamps overflows int64 (found by fuzz_cdr).
inline double stamp_difference_s(std::int64_t later_ns, std::int64_t earlier_ns) {
  return (static_cast<double>(later_ns) - static_cast<double>(earlier_ns)) * 1e-9;
}

inline double mono_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace flock::app
