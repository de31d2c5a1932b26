#include "flock/tello/tello_emulator_endpoint.hpp"

namespace flock::tello {

std::expected<TelloEmulatorEndpoint, std::string> TelloEmulatorEndpoint::create(const TelloEmulatorEndpointConfig& c) {
  const auto ip = udp::parse_ipv4(c.ip);
  if (!ip) return std::unexpected(ip.error().message);
  auto sock = udp::UdpSocket::open(udp::Endpoint{*ip, c.port});
  if (!sock) return std::unexpected(sock.error().message);
  return TelloEmulatorEndpoint(c, std::move(*sock));
}

TelloEmulatorEndpoint::TelloEmulatorEndpoint(TelloEmulatorEndpointConfig config, udp::UdpSocket sock)
    : config_(std::move(config)), sock_(std::move(sock)), emulator_(config_.emulator), buffer_(2048) {
  state_.battery_pct = config_.emulator.battery_pct;
}

std::expected<void, udp::SocketError> TelloEmulatorEndpoint::poll(double now_s, int timeout_ms) {
  for (int drained = 0; drained < 256; ++drained) {
    auto got = sock_.receive(buffer_, drained == 0 ? timeout_ms : 0);
    if (!got) return std::unexpected(got.error());
    if (!*got) break;
    ++commands_;
    const std::string_view text(reinterpret_cast<const char*>(buffer_.data()), (*got)->bytes);
    if (auto reply = emulator_.handle(text, now_s)) due_.emplace_back(std::move(*reply), (*got)->from);
    if (emulator_.sdk_mode()) commander_ = (*got)->from;
  }
  for (auto it = due_.begin(); it != due_.end();) {
    if (it->first.due_s <= now_s) {
      (void)sock_.send_to(it->first.text + "\r\n", it->second);
      it = due_.erase(it);
    } else {
      ++it;
    }
  }
  emulator_.tick(now_s);
  if (commander_ && (!last_state_s_ || now_s - *last_state_s_ >= config_.state_period_s)) {
    last_state_s_ = now_s;
    (void)sock_.send_to(format_state(state_), udp::Endpoint{commander_->address, config_.state_port});
  }
  return {};
}

}  // namespace flock::tello
