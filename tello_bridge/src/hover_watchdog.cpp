#include "flock/tello/hover_watchdog.hpp"

#include "flock/tello/rc_mapping.hpp"

#include <algorithm>

namespace flock::tello {

std::expected<std::unique_ptr<HoverWatchdog>, std::string> HoverWatchdog::create(HoverWatchdogConfig config) {
  if (!(config.stall_after_s > 0.0) || !(config.resend_s > 0.0)) {
    return std::unexpected("hover watchdog: stall_after_s " + std::to_string(config.stall_after_s) + " and resend_s " +
                           std::to_string(config.resend_s) + " must be > 0");
  }
  const auto local = udp::parse_ipv4(config.local_ip);
  if (!local) return std::unexpected(local.error().message);
  auto socket = udp::UdpSocket::open(udp::Endpoint{*local, 0});
  if (!socket) return std::unexpected("hover watchdog: " + socket.error().message);
  return std::unique_ptr<HoverWatchdog>(new HoverWatchdog(std::move(config), std::move(*socket)));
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
