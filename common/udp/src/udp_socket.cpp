#include "flock/udp/udp_socket.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

namespace flock::udp {
namespace {

std::unexpected<SocketError> os_error(SocketErrorCode code, std::string what) {
  const int e = errno;
  return std::unexpected(SocketError{code, e, what + ": " + std::strerror(e)});
}

sockaddr_in to_sockaddr(Endpoint ep) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(ep.port);
  sa.sin_addr.s_addr = htonl(ep.address);
  return sa;
}

}  // namespace

std::string format_ipv4(std::uint32_t a) {
  return std::to_string((a >> 24U) & 0xFFU) + "." + std::to_string((a >> 16U) & 0xFFU) + "." +
         std::to_string((a >> 8U) & 0xFFU) + "." + std::to_string(a & 0xFFU);
}

std::string Endpoint::to_string() const { return format_ipv4(address) + ":" + std::to_string(port); }

std::expected<std::uint32_t, SocketError> parse_ipv4(std::string_view text) {
  const std::string s(text);
  in_addr addr{};
  if (s.empty() || inet_pton(AF_INET, s.c_str(), &addr) != 1) {
    return std::unexpected(SocketError{SocketErrorCode::bad_address, 0, "not an IPv4 address: '" + s + "'"});
  }
  return ntohl(addr.s_addr);
}

std::expected<UdpSocket, SocketError> UdpSocket::open(Endpoint bind_to, SocketOptions options) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return os_error(SocketErrorCode::create, "socket()");
  UdpSocket sock(fd);
  if (options.reuse_address) {
    const int one = 1;
    if (::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) {
      return os_error(SocketErrorCode::option, "SO_REUSEADDR");
    }
  }
  if (options.receive_buffer_bytes > 0) {
    (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof options.receive_buffer_bytes);
  }
  const sockaddr_in sa = to_sockaddr(bind_to);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
    return os_error(SocketErrorCode::bind, "bind " + bind_to.to_string());
  }
  return sock;
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

std::expected<void, SocketError> UdpSocket::join_multicast(std::uint32_t group, std::uint32_t interface_address) {
  ip_mreq mreq{};
  mreq.imr_multiaddr.s_addr = htonl(group);
  mreq.imr_interface.s_addr = htonl(interface_address);
  if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
    return os_error(SocketErrorCode::join, "join " + format_ipv4(group) + " on " + format_ipv4(interface_address));
  }
  return {};
}

std::expected<void, SocketError> UdpSocket::set_multicast_sender(std::uint32_t interface_address, bool loop) {
  in_addr iface{};
  iface.s_addr = htonl(interface_address);
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface) != 0) {
    return os_error(SocketErrorCode::option, "IP_MULTICAST_IF " + format_ipv4(interface_address));
  }
  const unsigned char on = loop ? 1 : 0;
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &on, sizeof on) != 0) {
    return os_error(SocketErrorCode::option, "IP_MULTICAST_LOOP");
  }
  return {};
}

std::expected<void, SocketError> UdpSocket::send_to(std::span<const std::byte> bytes, Endpoint to) {
  const sockaddr_in sa = to_sockaddr(to);
  const auto sent = ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&sa), sizeof sa);
  if (sent < 0) return os_error(SocketErrorCode::send, "sendto " + to.to_string());
  return {};
}

std::expected<void, SocketError> UdpSocket::send_to(std::string_view text, Endpoint to) {
  return send_to(std::span<const std::byte>(reinterpret_cast<const std::byte*>(text.data()), text.size()), to);
}

std::expected<std::optional<Received>, SocketError> UdpSocket::receive(std::span<std::byte> buffer, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready < 0) {
    if (errno == EINTR) return std::optional<Received>{};
    return os_error(SocketErrorCode::receive, "poll");
  }
  if (ready == 0) return std::optional<Received>{};
  sockaddr_in from{};
  socklen_t from_len = sizeof from;
  const auto n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC,
                            reinterpret_cast<sockaddr*>(&from), &from_len);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::optional<Received>{};
    return os_error(SocketErrorCode::receive, "recvfrom");
  }
  Received r;
  r.from = Endpoint{ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)};
  // MSG_TRUNC reports the datagram's real size; a datagram larger than the buffer is cut to it.
  r.bytes = std::min(static_cast<std::size_t>(n), buffer.size());
  r.truncated = static_cast<std::size_t>(n) > buffer.size();
  return std::optional<Received>{r};
}

Endpoint UdpSocket::local_endpoint() const {
  sockaddr_in sa{};
  socklen_t len = sizeof sa;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len) != 0) return {};
  return Endpoint{ntohl(sa.sin_addr.s_addr), ntohs(sa.sin_port)};
}

std::expected<std::vector<bool>, SocketError> wait_readable(std::span<const int> fds, int timeout_ms) {
  std::vector<pollfd> polls;
  polls.reserve(fds.size());
  for (const int fd : fds) polls.push_back(pollfd{fd, POLLIN, 0});
  const int ready = ::poll(polls.data(), polls.size(), timeout_ms);
  std::vector<bool> out(fds.size(), false);
  if (ready < 0) {
    if (errno == EINTR) return out;
    return os_error(SocketErrorCode::receive, "poll");
  }
  for (std::size_t i = 0; i < polls.size(); ++i) out[i] = (polls[i].revents & POLLIN) != 0;
  return out;
}

}  // namespace flock::udp
