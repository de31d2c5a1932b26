#pragma once
// Wall-clock stamps carried in samples (ns since the Unix epoch, CLOCK_REALTIME) and a monotonic
// clock for local timing (seconds since an arbitrary origin). Stamps from different hosts are only
// comparable when their clocks are synchronised; local failsafe timing never uses them.

#include <chrono>
#include <cstdint>

namespace flock::dds {

inline std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

inline double mono_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace flock::dds
