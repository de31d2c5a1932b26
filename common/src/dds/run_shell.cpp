#include "flock/common/dds/run_shell.hpp"

#include <csignal>

namespace flock::dds {
namespace {
StopSignal* g_signal = nullptr;
extern "C" void on_stop_signal(int) {
  if (g_signal != nullptr) g_signal->stop();
}
}  // namespace

void StopSignal::stop() {
  stopped_.store(true);
  cv_.notify_all();
}

void StopSignal::notify() {
  { std::lock_guard lock(mutex_); }
  cv_.notify_all();
}

bool StopSignal::wait_for(std::chrono::duration<double> timeout, const std::function<bool()>& wake) {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return stopped_.load() || (wake && wake()); });
  return stopped_.load();
}

void install_stop_handlers(StopSignal& signal) {
  g_signal = &signal;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

}  // namespace flock::dds
