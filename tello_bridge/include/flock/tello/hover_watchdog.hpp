#pragma once
// HoverWatchdog: a thread that hovers every armed drone when the bridge's main loop stalls. The
// loop calls feed() once per iteration; when no feed() came for stall_after_s, the thread sends
// `rc 0 0 0 0` to every armed drone from its own UDP socket (rc gets no reply, so the main loop's
// replies are not disturbed), and again every resend_s while the stall lasts (the Tello's 15 s
// auto-land then lands it). It never sends anything while the loop is fed. Not before start().
//
// Armed: the bridge calls arm() for a drone once it acknowledged `command` (TelloLink::
// command_acknowledged). Until then nothing goes to it from here: the drone is not in SDK mode,
// is not flying under this bridge's control, and an rc before `command` is outside the Tello SDK
// (the first datagram a drone hears from a bridge is `command`, TelloLink).
//
// The thread dies with the process. So create() also forks a guardian process (unless
// guardian = false): it blocks on a socket pair to the bridge (arm() tells it which drones are
// armed) and, when the bridge dies without its destructor running (SIGKILL, a crash, the OOM
// killer), sends `rc 0 0 0 0` to every armed drone from the watchdog's socket, says so on stderr
// and exits. A killed bridge therefore leaves its
// drones hovering instead of flying their last rc until the Tello's 15 s auto-land. The guardian
// only reads, sends and exits (no allocation, no locks: the bridge may have threads when it
// forks), ignores SIGINT/SIGTERM/SIGHUP/SIGQUIT/SIGABRT (a Ctrl-C or systemd's stop reaches the
// whole process group; the bridge shuts down and releases the guardian) and holds no other
// descriptor of the bridge's. The destructor releases it silently and reaps it.

#include "flock/udp/udp_socket.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <expected>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace flock::tello {

struct HoverWatchdogConfig {
  std::vector<udp::Endpoint> drones;  ///< at most kMaxDrones
  std::string local_ip = "0.0.0.0";
  double stall_after_s = 0.3;  ///< no feed() this long: hover every drone
  double resend_s = 0.5;       ///< while stalled, hover again this often
  bool guardian = true;        ///< fork the guardian process (see above)
};

class HoverWatchdog {
 public:
  /// The guardian learns of an armed drone from one byte, its index + 1 (0 releases it).
  static constexpr std::size_t kMaxDrones = 255;
  [[nodiscard]] static std::expected<std::unique_ptr<HoverWatchdog>, std::string> create(HoverWatchdogConfig config);
  HoverWatchdog(const HoverWatchdog&) = delete;
  HoverWatchdog& operator=(const HoverWatchdog&) = delete;
  /// Stops and joins the thread; releases the guardian (it sends nothing) and reaps it.
  ~HoverWatchdog();

  /// Starts the thread; the stall clock starts now.
  void start();
  /// The main loop is alive.
  void feed();
  /// From now on `drone` (one of config.drones) is hovered on a stall and by the guardian: it
  /// acknowledged `command`. Again for an armed drone: nothing. False: not one of config.drones.
  bool arm(const udp::Endpoint& drone);
  [[nodiscard]] bool armed(const udp::Endpoint& drone) const;
  /// Stalls seen so far (each may have sent several hovers).
  [[nodiscard]] std::uint64_t stalls() const { return stalls_.load(); }
  /// `rc 0 0 0 0` datagrams sent (one per armed drone per hover).
  [[nodiscard]] std::uint64_t hovers_sent() const { return hovers_sent_.load(); }
  /// The guardian's process id (0: none).
  [[nodiscard]] int guardian_pid() const { return guardian_pid_; }

 private:
  HoverWatchdog(HoverWatchdogConfig config, udp::UdpSocket socket);
  [[nodiscard]] std::expected<void, std::string> fork_guardian();
  void run();
  using Clock = std::chrono::steady_clock;

  [[nodiscard]] std::optional<std::size_t> index_of(const udp::Endpoint& drone) const;

  HoverWatchdogConfig config_;
  udp::UdpSocket socket_;
  std::unique_ptr<std::atomic<bool>[]> armed_;  ///< one per config_.drones: main loop writes, thread reads
  std::atomic<Clock::rep> last_feed_{0};
  std::atomic<std::uint64_t> stalls_{0};
  std::atomic<std::uint64_t> hovers_sent_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool quit_ = false;
  std::thread thread_;
  int guardian_pid_ = 0;
  int guardian_fd_ = -1;  ///< the bridge's end of the socket pair
};

}  // namespace flock::tello
