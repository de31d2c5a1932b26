#pragma once
// The run/stop shell every node shares: a stop flag plus a condition variable that the main loop
// waits on with a period. SIGINT and SIGTERM only call stop(). Nodes may also call notify() to
// wake the loop early (e.g. when a new pose arrives).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>

namespace flock::dds {

class StopSignal {
 public:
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

/// Routes SIGINT and SIGTERM to `signal.stop()` for the rest of the process's life.
void install_stop_handlers(StopSignal& signal);

}  // namespace flock::dds
