#include "flock/natnet/natnet_server.hpp"

#include "flock/natnet/parser.hpp"

namespace flock::natnet {

std::expected<NatNetServer, std::string> NatNetServer::create(const NatNetServerConfig& config) {
  const auto local = udp::parse_ipv4(config.local_ip);
  if (!local) return std::unexpected(local.error().message);
  const auto group = udp::parse_ipv4(config.multicast_group);
  if (!group) return std::unexpected(group.error().message);
  auto command = udp::UdpSocket::open(udp::Endpoint{*local, config.command_port});
  if (!command) return std::unexpected(command.error().message);
  auto data = udp::UdpSocket::open(udp::Endpoint{*local, 0});
  if (!data) return std::unexpected(data.error().message);
  if (!config.unicast) {
    if (auto ok = data->set_multicast_sender(*local, true); !ok) return std::unexpected(ok.error().message);
  }
  return NatNetServer(config, std::move(*command), std::move(*data), udp::Endpoint{*group, config.data_port});
}

NatNetServer::NatNetServer(NatNetServerConfig config, udp::UdpSocket command, udp::UdpSocket data,
                           udp::Endpoint group)
    : config_(std::move(config)),
      command_(std::move(command)),
      data_(std::move(data)),
      group_(group),
      buffer_(kReceiveBufferBytes) {}

std::expected<void, udp::SocketError> NatNetServer::poll(double now_s, int timeout_ms) {
  for (int drained = 0; drained < 256; ++drained) {
    auto got = command_.receive(buffer_, drained == 0 ? timeout_ms : 0);
    if (!got) return std::unexpected(got.error());
    if (!*got) return {};
    const auto header = parse_header(std::span<const std::byte>(buffer_.data(), (*got)->bytes));
    if (!header) continue;
    const udp::Endpoint from = (*got)->from;
    switch (static_cast<MessageId>(header->id)) {
      case MessageId::connect:
      case MessageId::discovery: {
        ServerInfo info;
        info.app_name = config_.app_name;
        info.app_version = {1, 0, 0, 0};
        info.natnet_version = config_.version;
        info.has_connection_info = true;
        info.hires_clock_hz = 1'000'000'000;
        info.data_port = config_.data_port;
        info.is_multicast = !config_.unicast;
        info.multicast_group = {static_cast<std::uint8_t>(group_.address >> 24U),
                                static_cast<std::uint8_t>(group_.address >> 16U),
                                static_cast<std::uint8_t>(group_.address >> 8U),
                                static_cast<std::uint8_t>(group_.address)};
        (void)command_.send_to(encode_server_info(info), from);
        if (header->id == static_cast<std::uint16_t>(MessageId::connect)) clients_[{from.address, from.port}] = now_s;
        break;
      }
      case MessageId::keep_alive:
        clients_[{from.address, from.port}] = now_s;
        break;
      case MessageId::request_model_def:
        if (auto def = encode_model_def(config_.rigid_bodies, config_.version)) (void)command_.send_to(*def, from);
        break;
      case MessageId::disconnect:
        clients_.erase({from.address, from.port});
        break;
      default:
        break;
    }
  }
  return {};
}

std::expected<void, std::string> NatNetServer::send_frame(const FrameOfData& frame, double now_s) {
  auto packet = encode_frame_of_data(frame, config_.version);
  if (!packet) return std::unexpected(packet.error());
  if (!config_.unicast) {
    if (auto sent = data_.send_to(*packet, group_); !sent) return std::unexpected(sent.error().message);
    return {};
  }
  for (const auto& [endpoint, last_s] : clients_) {
    if (now_s - last_s > config_.client_timeout_s) continue;
    (void)command_.send_to(*packet, udp::Endpoint{endpoint.first, endpoint.second});
  }
  return {};
}

std::size_t NatNetServer::client_count(double now_s) const {
  std::size_t n = 0;
  for (const auto& [endpoint, last_s] : clients_) n += now_s - last_s <= config_.client_timeout_s ? 1 : 0;
  return n;
}

}  // namespace flock::natnet
