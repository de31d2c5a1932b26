#include "flock/tello/hover_watchdog.hpp"

#include "flock/tello/rc_mapping.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <cerrno>
#include <csignal>
#include <ctime>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <pthread.h>
#include <unistd.h>

namespace flock::tello {
namespace {

// The guardian process's whole life. Runs in the child of a fork() of a process with threads, so
// it calls only async-signal-safe functions and touches only memory the parent prepared.
[[noreturn]] void guard(int pair_fd, int socket_fd, const std::vector<sockaddr_in>& drones, const std::string& hover,
                        const std::string& notice, const sigset_t& parent_mask) {
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGABRT, SIGPIPE}) ::sigaction(sig, &ignore, nullptr);
  (void)::pthread_sigmask(SIG_SETMASK, &parent_mask, nullptr);  // what came before this is discarded
  (void)::prctl(PR_SET_NAME, "hover-guardian", 0, 0, 0);
  const unsigned lo = static_cast<unsigned>(std::min(pair_fd, socket_fd));
  const unsigned hi = static_cast<unsigned>(std::max(pair_fd, socket_fd));
  if (lo > 3) (void)::close_range(3, lo - 1, 0);  // 0..2 stay: stderr carries the notice
  if (hi > lo + 1) (void)::close_range(lo + 1, hi - 1, 0);
  (void)::close_range(hi + 1, ~0U, 0);
  char byte = 0;
  ssize_t n = 0;
  do {
    n = ::read(pair_fd, &byte, 1);
  } while (n < 0 && errno == EINTR);
  if (n == 1) ::_exit(0);  // released: the bridge shut down (and landed or hovered its drones)
  // EOF: the bridge is gone without a word. Three rounds, 20 ms apart, against a lost datagram.
  const timespec gap{0, 20'000'000};
  for (int round = 0; round < 3; ++round) {
    for (const auto& to : drones) {
      (void)::sendto(socket_fd, hover.data(), hover.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    }
    (void)::nanosleep(&gap, nullptr);
  }
  (void)!::write(STDERR_FILENO, notice.data(), notice.size());
  ::_exit(0);
}

}  // namespace

std::expected<std::unique_ptr<HoverWatchdog>, std::string> HoverWatchdog::create(HoverWatchdogConfig config) {
  if (!(config.stall_after_s > 0.0) || !(config.resend_s > 0.0)) {
    return std::unexpected("hover watchdog: stall_after_s " + std::to_string(config.stall_after_s) + " and resend_s " +
                           std::to_string(config.resend_s) + " must be > 0");
  }
  const auto local = udp::parse_ipv4(config.local_ip);
  if (!local) return std::unexpected(local.error().message);
  auto socket = udp::UdpSocket::open(udp::Endpoint{*local, 0});
  if (!socket) return std::unexpected("hover watchdog: " + socket.error().message);
  const bool guardian = config.guardian;
  std::unique_ptr<HoverWatchdog> self(new HoverWatchdog(std::move(config), std::move(*socket)));
  if (guardian) {
    if (auto forked = self->fork_guardian(); !forked) return std::unexpected(forked.error());
  }
  return self;
}

std::expected<void, std::string> HoverWatchdog::fork_guardian() {
  std::vector<sockaddr_in> drones;
  for (const auto& d : config_.drones) {
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(d.port);
    sa.sin_addr.s_addr = htonl(d.address);
    drones.push_back(sa);
  }
  const std::string hover = format_rc(kRcHover);
  const std::string notice = "hover guardian: the Tello bridge died without shutting down; sent `" + hover + "` to " +
                             std::to_string(drones.size()) +
                             " drone(s), which hover until a restarted bridge commands them or land by themselves "
                             "after 15 s\n";
  std::array<int, 2> pair{};
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair.data()) != 0) {
    return std::unexpected(std::string("hover guardian: socketpair: ") + std::strerror(errno));
  }
  // Every signal blocked across the fork, so none reaches the guardian before it ignores them.
  sigset_t all;
  sigset_t before;
  ::sigfillset(&all);
  ::pthread_sigmask(SIG_SETMASK, &all, &before);
  const pid_t pid = ::fork();
  if (pid == 0) guard(pair[1], socket_.fd(), drones, hover, notice, before);
  ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
  if (pid < 0) {
    const int e = errno;
    ::close(pair[0]);
    ::close(pair[1]);
    return std::unexpected(std::string("hover guardian: fork: ") + std::strerror(e));
  }
  ::close(pair[1]);
  guardian_fd_ = pair[0];
  guardian_pid_ = pid;
  return {};
}

HoverWatchdog::HoverWatchdog(HoverWatchdogConfig config, udp::UdpSocket socket)
    : config_(std::move(config)), socket_(std::move(socket)) {}

HoverWatchdog::~HoverWatchdog() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (guardian_fd_ >= 0) {
    (void)::send(guardian_fd_, "q", 1, MSG_NOSIGNAL);
    ::close(guardian_fd_);
    while (::waitpid(guardian_pid_, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
}

void HoverWatchdog::start() {
  feed();
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void HoverWatchdog::feed() { last_feed_.store(Clock::now().time_since_epoch().count()); }

void HoverWatchdog::run() {
  const auto stall_after = std::chrono::duration<double>(config_.stall_after_s);
  const auto resend = std::chrono::duration<double>(config_.resend_s);
  const auto period = std::chrono::duration<double>(std::min({config_.stall_after_s / 4.0, config_.resend_s, 0.05}));
  const std::string hover = format_rc(kRcHover);
  bool stalled = false;
  Clock::time_point last_hover{};
  std::unique_lock lock(mutex_);
  while (!cv_.wait_for(lock, period, [this] { return quit_; })) {
    const auto now = Clock::now();
    const Clock::time_point fed{Clock::duration(last_feed_.load())};
    if (now - fed < stall_after) {
      stalled = false;
      continue;
    }
    if (stalled && now - last_hover < resend) continue;
    if (!stalled) ++stalls_;
    stalled = true;
    last_hover = now;
    for (const auto& d : config_.drones) {
      if (socket_.send_to(hover, d)) ++hovers_sent_;
    }
  }
}

}  // namespace flock::tello
