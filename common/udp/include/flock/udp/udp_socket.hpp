#pragma once
// Thin RAII wrapper over a POSIX IPv4 UDP socket, shared by both bridges. Non-blocking
// receive with a poll timeout, multicast join, and std::expected errors that carry errno and a
// message naming the address. No threads, no logging.

#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace flock::udp {

enum class SocketErrorCode { bad_address, create, option, bind, join, send, receive };

struct SocketError {
  SocketErrorCode code = SocketErrorCode::create;
  int errno_value = 0;
  std::string message;
};

struct Endpoint {
  std::uint32_t address = 0;  ///< IPv4, host byte order (0x7F000001 = 127.0.0.1)
  std::uint16_t port = 0;

  [[nodiscard]] std::string to_string() const;
  friend bool operator==(const Endpoint&, const Endpoint&) = default;
};

/// Dotted quad ("192.168.10.1") to a host-order address.
[[nodiscard]] std::expected<std::uint32_t, SocketError> parse_ipv4(std::string_view text);
[[nodiscard]] std::string format_ipv4(std::uint32_t address);

struct Received {
  Endpoint from;
  std::size_t bytes = 0;
  bool truncated = false;  ///< the datagram was larger than the buffer
};

struct SocketOptions {
  bool reuse_address = false;
  int receive_buffer_bytes = 0;  ///< 0: system default
};

class UdpSocket {
 public:
  [[nodiscard]] static std::expected<UdpSocket, SocketError> open(Endpoint bind_to, SocketOptions options = {});

  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  /// Joins `group` on the interface with address `interface_address` (0: any).
  [[nodiscard]] std::expected<void, SocketError> join_multicast(std::uint32_t group, std::uint32_t interface_address);
  /// Outgoing multicast interface and loopback (used by test servers).
  [[nodiscard]] std::expected<void, SocketError> set_multicast_sender(std::uint32_t interface_address, bool loop);

  [[nodiscard]] std::expected<void, SocketError> send_to(std::span<const std::byte> bytes, Endpoint to);
  [[nodiscard]] std::expected<void, SocketError> send_to(std::string_view text, Endpoint to);
  /// Waits up to timeout_ms (0: no wait) for one datagram; nullopt when none arrived.
  [[nodiscard]] std::expected<std::optional<Received>, SocketError> receive(std::span<std::byte> buffer,
                                                                           int timeout_ms);

  [[nodiscard]] Endpoint local_endpoint() const;
  [[nodiscard]] int fd() const { return fd_; }

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
};

/// Waits up to timeout_ms until at least one socket is readable; returns which ones.
[[nodiscard]] std::expected<std::vector<bool>, SocketError> wait_readable(std::span<const int> fds, int timeout_ms);

}  // namespace flock::udp
