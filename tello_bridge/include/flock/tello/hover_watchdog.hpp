#pragma once
// HoverWatchdog: a thread that hovers every drone when the bridge's main loop stalls. The loop
// calls feed() once per iteration; when no feed() came for stall_after_s, the thread sends
// `rc 0 0 0 0` to every drone from its own UDP socket (rc gets no reply, so the main loop's
// replies are not disturbed), and again every resend_s while the stall lasts (the Tello's 15 s
// auto-land then lands it). It never sends anything while the loop is fed. Not before start().

#include "flock/udp/udp_socket.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <expected>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace flock::tello {

struct HoverWatchdogConfig {
  std::vector<udp::Endpoint> drones;
  std::string local_ip = "0.0.0.0";
  double stall_after_s = 0.3;  ///< no feed() this long: hover every drone
  double resend_s = 0.5;       ///< while stalled, hover again this often
};

class HoverWatchdog {
 public:
  [[nodiscard]] static std::expected<std::unique_ptr<HoverWatchdog>, std::string> create(HoverWatchdogConfig config);
  HoverWatchdog(const HoverWatchdog&) = delete;
  HoverWatchdog& operator=(const HoverWatchdog&) = delete;
  /// Stops and joins the thread.
  ~HoverWatchdog();

  /// Starts the thread; the stall clock starts now.
  void start();
  /// The main loop is alive.
  void feed();
  /// Stalls seen so far (each may have sent several hovers).
  [[nodiscard]] std::uint64_t stalls() const { return stalls_.load(); }
  /// `rc 0 0 0 0` datagrams sent (one per drone per hover).
  [[nodiscard]] std::uint64_t hovers_sent() const { return hovers_sent_.load(); }

 private:
  HoverWatchdog(HoverWatchdogConfig config, udp::UdpSocket socket);
  void run();
  using Clock = std::chrono::steady_clock;

  HoverWatchdogConfig config_;
  udp::UdpSocket socket_;
  std::atomic<Clock::rep> last_feed_{0};
  std::atomic<std::uint64_t> stalls_{0};
  std::atomic<std::uint64_t> hovers_sent_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool quit_ = false;
  std::thread thread_;
};

}  // namespace flock::tello
