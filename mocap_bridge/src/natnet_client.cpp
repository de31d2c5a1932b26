#include "flock/natnet/natnet_client.hpp"

#include "flock/natnet/commands.hpp"

#include <array>

namespace flock::natnet {

std::expected<NatNetClient, udp::SocketError> NatNetClient::create(const NatNetClientConfig& config) {
  const auto server = udp::parse_ipv4(config.server_ip);
  if (!server) return std::unexpected(server.error());
  const auto local = udp::parse_ipv4(config.local_ip);
  if (!local) return std::unexpected(local.error());
  auto command = udp::UdpSocket::open(udp::Endpoint{*local, 0}, {.receive_buffer_bytes = 1 << 20});
  if (!command) return std::unexpected(command.error());
  std::optional<udp::UdpSocket> data;
  if (!config.unicast) {
    const auto group = udp::parse_ipv4(config.multicast_group);
    if (!group) return std::unexpected(group.error());
    auto sock = udp::UdpSocket::open(udp::Endpoint{0, config.data_port},
                                     {.reuse_address = true, .receive_buffer_bytes = 1 << 20});
    if (!sock) return std::unexpected(sock.error());
    if (auto joined = sock->join_multicast(*group, *local); !joined) return std::unexpected(joined.error());
    data = std::move(*sock);
  }
  return NatNetClient(config, udp::Endpoint{*server, config.command_port}, std::move(*command), std::move(data));
}

NatNetClient::NatNetClient(NatNetClientConfig config, udp::Endpoint server, udp::UdpSocket command,
                           std::optional<udp::UdpSocket> data)
    : config_(std::move(config)),
      server_(server),
      command_(std::move(command)),
      data_(std::move(data)),
      decoder_(config_.version_override),
      buffer_(kReceiveBufferBytes) {}

std::expected<void, udp::SocketError> NatNetClient::send_due(double now_s) {
  if (!server_info_ && (!last_connect_s_ || now_s - *last_connect_s_ >= config_.connect_retry_s)) {
    const auto connect = encode_connect(config_.client_name, {0, 1, 0, 0}, {4, 1, 0, 0});
    if (auto sent = command_.send_to(connect, server_); !sent) return sent;
    last_connect_s_ = now_s;
    ++stats_.connects_sent;
  }
  if (config_.unicast && server_info_ &&
      (!last_keepalive_s_ || now_s - *last_keepalive_s_ >= config_.keepalive_period_s)) {
    if (auto sent = command_.send_to(encode_keep_alive(), server_); !sent) return sent;
    last_keepalive_s_ = now_s;
    ++stats_.keepalives_sent;
  }
  return {};
}

void NatNetClient::handle(std::span<const std::byte> datagram, const udp::Received& from, PollResult& out) {
  ++stats_.datagrams;
  if (from.from.address != server_.address) {
    ++stats_.foreign_datagrams;
    stats_.last_foreign_source = from.from;
    return;
  }
  if (from.truncated) ++stats_.oversized_datagrams;
  auto message = decoder_.decode(datagram);
  if (!message) {
    out.rejects.push_back(std::move(message.error()));
    return;
  }
  if (auto* frame = std::get_if<FrameOfData>(&*message)) {
    out.frames.push_back(std::move(*frame));
  } else if (auto* info = std::get_if<ServerInfo>(&*message)) {
    server_info_ = *info;
    out.server_info = std::move(*info);
  }
}

std::expected<PollResult, udp::SocketError> NatNetClient::poll(double now_s, int timeout_ms) {
  if (auto sent = send_due(now_s); !sent) return std::unexpected(sent.error());
  PollResult out;
  std::array<int, 2> fds{command_.fd(), data_ ? data_->fd() : -1};
  const auto ready = udp::wait_readable(std::span<const int>(fds.data(), data_ ? 2 : 1), timeout_ms);
  if (!ready) return std::unexpected(ready.error());
  for (std::size_t i = 0; i < ready->size(); ++i) {
    if (!(*ready)[i]) continue;
    udp::UdpSocket& sock = i == 0 ? command_ : *data_;
    for (int drained = 0; drained < 256; ++drained) {
      auto got = sock.receive(buffer_, 0);
      if (!got) return std::unexpected(got.error());
      if (!*got) break;
      handle(std::span<const std::byte>(buffer_.data(), (*got)->bytes), **got, out);
    }
  }
  return out;
}

}  // namespace flock::natnet
