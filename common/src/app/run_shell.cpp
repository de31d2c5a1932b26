#include "flock/common/app/run_shell.hpp"

#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

namespace flock::app {
namespace {

std::mutex g_mutex;
StopSignal* g_signal = nullptr;
bool g_thread_started = false;

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

void signal_thread() {
  const sigset_t set = stop_signals();
  for (;;) {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) continue;
    std::lock_guard lock(g_mutex);
    if (g_signal != nullptr) g_signal->stop();
  }
}

}  // namespace

StopSignal::~StopSignal() {
  std::lock_guard lock(g_mutex);
  if (g_signal == this) g_signal = nullptr;
}

void StopSignal::stop() {
  {
    std::lock_guard lock(mutex_);
    stopped_.store(true);
  }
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

bool sd_notify(std::string_view state) {
  const char* path = std::getenv("NOTIFY_SOCKET");
  if (path == nullptr || (path[0] != '/' && path[0] != '@')) return false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::size_t len = std::strlen(path);
  if (len >= sizeof addr.sun_path) return false;
  std::memcpy(addr.sun_path, path, len);
  if (addr.sun_path[0] == '@') addr.sun_path[0] = '\0';
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  const auto addr_len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + len);
  const ssize_t sent = ::sendto(fd, state.data(), state.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&addr),
                                addr_len);
  ::close(fd);
  return sent == static_cast<ssize_t>(state.size());
}

std::optional<double> sd_watchdog_period_s() {
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (usec == nullptr) return std::nullopt;
  if (const char* pid = std::getenv("WATCHDOG_PID"); pid != nullptr && std::strtol(pid, nullptr, 10) != ::getpid()) {
    return std::nullopt;
  }
  char* end = nullptr;
  const double us = std::strtod(usec, &end);
  if (end == usec || !(us > 0.0)) return std::nullopt;
  return us * 1e-6;
}

void install_stop_handlers(StopSignal& signal) {
  const sigset_t set = stop_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  {
    std::lock_guard lock(g_mutex);
    g_signal = &signal;
    if (!g_thread_started) {
      g_thread_started = true;
      std::thread(signal_thread).detach();
    }
  }
  if (const char* parent = std::getenv(kStopWithParentEnv); parent != nullptr && *parent != '\0') {
    const long parent_pid = std::strtol(parent, nullptr, 10);
    ::unsetenv(kStopWithParentEnv);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (parent_pid > 0 && ::getppid() != static_cast<pid_t>(parent_pid)) signal.stop();  // died before the prctl
  }
}

}  // namespace flock::app
