#include "flock/tello/hover_watchdog.hpp"

#include "flock/tello/rc_mapping.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <cerrno>
#include <csignal>
#include <ctime>
#include <string_view>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <pthread.h>
#include <unistd.h>

namespace flock::tello {
namespace {

void write_all(std::string_view text) { (void)!::write(STDERR_FILENO, text.data(), text.size()); }

// The guardian process's whole life. Runs in the child of a fork() of a process with threads, so
// it calls only async-signal-safe functions and touches only memory the parent prepared: `armed`
// (one flag per drone, written here as the bridge arms them) included.
[[noreturn]] void guard(int pair_fd, int socket_fd, const std::vector<sockaddr_in>& drones,
                        std::vector<unsigned char>& armed, const std::string& hover, const std::string& notice_sent,
                        const std::string& notice_tail, const std::string& notice_none, const sigset_t& parent_mask) {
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
  // One byte per message: 0 releases the guardian (the bridge shut down, and landed or hovered its
  // drones), k arms drone k - 1 (it acknowledged `command`). EOF: the bridge is gone without a word.
  while (true) {
    unsigned char byte = 0;
    const ssize_t n = ::read(pair_fd, &byte, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n != 1) break;
    if (byte == 0) ::_exit(0);
    if (byte <= armed.size()) armed[byte - 1U] = 1;
  }
  // Three rounds, 20 ms apart, against a lost datagram; to the armed drones only.
  std::size_t sent_to = 0;
  for (const unsigned char a : armed) sent_to += a;
  const timespec gap{0, 20'000'000};
  for (int round = 0; sent_to > 0 && round < 3; ++round) {
    for (std::size_t i = 0; i < drones.size(); ++i) {
      if (armed[i] == 0) continue;
      const sockaddr_in& to = drones[i];
      (void)::sendto(socket_fd, hover.data(), hover.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    }
    (void)::nanosleep(&gap, nullptr);
  }
  if (sent_to == 0) {
    write_all(notice_none);
  } else {
    char digits[8];  // sent_to <= kMaxDrones
    std::size_t at = sizeof digits;
    for (std::size_t v = sent_to; v > 0 && at > 0; v /= 10) digits[--at] = static_cast<char>('0' + v % 10);
    write_all(notice_sent);
    write_all(std::string_view(digits + at, sizeof digits - at));
    write_all(notice_tail);
  }
  ::_exit(0);
}

}  // namespace

std::expected<std::unique_ptr<HoverWatchdog>, std::string> HoverWatchdog::create(HoverWatchdogConfig config) {
  if (!(config.stall_after_s > 0.0) || !(config.resend_s > 0.0)) {
    return std::unexpected("hover watchdog: stall_after_s " + std::to_string(config.stall_after_s) + " and resend_s " +
                           std::to_string(config.resend_s) + " must be > 0");
  }
  if (config.drones.size() > kMaxDrones) {
    return std::unexpected("hover watchdog: " + std::to_string(config.drones.size()) + " drones, at most " +
                           std::to_string(kMaxDrones));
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
  // "<sent>N<tail>" with N the armed drones, or <none>: the guardian formats no text of its own.
  const std::string notice_sent =
      "hover guardian: the Tello bridge died without shutting down; sent `" + hover + "` to ";
  const std::string notice_tail = " drone(s) (those that had acknowledged `command`), which hover until a restarted "
                                  "bridge commands them or land by themselves after 15 s\n";
  const std::string notice_none = "hover guardian: the Tello bridge died without shutting down before any drone "
                                  "acknowledged `command`: sent nothing (no drone was in SDK mode under it)\n";
  std::vector<unsigned char> armed(drones.size(), 0);
  for (std::size_t i = 0; i < drones.size(); ++i) armed[i] = armed_[i].load() ? 1 : 0;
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
  if (pid == 0) guard(pair[1], socket_.fd(), drones, armed, hover, notice_sent, notice_tail, notice_none, before);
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
    : config_(std::move(config)),
      socket_(std::move(socket)),
      armed_(std::make_unique<std::atomic<bool>[]>(config_.drones.size())) {}

std::optional<std::size_t> HoverWatchdog::index_of(const udp::Endpoint& drone) const {
  const auto it = std::find(config_.drones.begin(), config_.drones.end(), drone);
  if (it == config_.drones.end()) return std::nullopt;
  return static_cast<std::size_t>(it - config_.drones.begin());
}

bool HoverWatchdog::arm(const udp::Endpoint& drone) {
  const auto i = index_of(drone);
  if (!i) return false;
  if (armed_[*i].exchange(true)) return true;
  if (guardian_fd_ >= 0) {
    const auto byte = static_cast<unsigned char>(*i + 1);
    (void)::send(guardian_fd_, &byte, 1, MSG_NOSIGNAL);
  }
  return true;
}

bool HoverWatchdog::armed(const udp::Endpoint& drone) const {
  const auto i = index_of(drone);
  return i && armed_[*i].load();
}

HoverWatchdog::~HoverWatchdog() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (guardian_fd_ >= 0) {
    const unsigned char release = 0;
    (void)::send(guardian_fd_, &release, 1, MSG_NOSIGNAL);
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
    for (std::size_t i = 0; i < config_.drones.size(); ++i) {
      if (armed_[i].load() && socket_.send_to(hover, config_.drones[i])) ++hovers_sent_;
    }
  }
}

}  // namespace flock::tello
