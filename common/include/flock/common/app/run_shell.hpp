#pragma once
// The run/stop shell every node shares: a stop flag plus a condition variable that the main loop
// waits on with a period. Nodes may also call notify() to wake the loop early (e.g. when a new
// pose arrives).
//
// Signals: install_stop_handlers() blocks SIGINT and SIGTERM in the calling thread (and so in
// every thread created after it) and starts one thread that takes them with sigwait() and calls
// stop() there: no code runs in signal context. Call it first in main, before any thread exists
// (DDS participants, loggers), and declare the StopSignal before the node so it outlives it.
// A process started by flock-swarm's supervisor (FLOCK_STOP_WITH_PARENT_PID in its environment)
// also stops when that parent dies (PR_SET_PDEATHSIG, SIGTERM), or at once if it has already.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string_view>

namespace flock::app {

class StopSignal {
 public:
  StopSignal() = default;
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;
  /// Detaches from the signal thread: a late signal no longer reaches a dead object.
  ~StopSignal();

  void stop();
  bool stopped() const { return stopped_.load(); }
  /// Wake waiters without stopping.
  void notify();
  /// Waits up to `timeout` or until stop() or `wake()` is true; returns stopped().
  bool wait_for(std::chrono::duration<double> timeout, const std::function<bool()>& wake = {});

 private:
  std::atomic<bool> stopped_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
};

/// Routes SIGINT and SIGTERM to `signal.stop()` (from a sigwait thread) until `signal` is destroyed.
void install_stop_handlers(StopSignal& signal);

/// systemd's notify protocol (sd_notify(3), without libsystemd): sends `state` ("READY=1",
/// "WATCHDOG=1", "STOPPING=1") as one datagram to $NOTIFY_SOCKET (a path, or '@' for the abstract
/// namespace). False when not run by systemd (no NOTIFY_SOCKET) or the send failed.
bool sd_notify(std::string_view state);
/// The WatchdogSec systemd gave this process ($WATCHDOG_USEC, if $WATCHDOG_PID is unset or ours).
std::optional<double> sd_watchdog_period_s();

/// The environment variable naming the supervising parent's pid (see the contract above).
inline constexpr const char* kStopWithParentEnv = "FLOCK_STOP_WITH_PARENT_PID";

}  // namespace flock::app
