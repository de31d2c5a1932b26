#pragma once
// Bounds-checked NatNet parser. Input is one UDP datagram (header + payload) or a payload, as
// untrusted bytes. Every read is checked against the bytes left; counts are checked against the
// bytes left before anything is allocated, so no count can make the parser read out of bounds or
// allocate more than the datagram could describe. Failures are a ParseError with a reason and a
// message naming the field. No sockets, no clocks, no logging.

#include "flock/natnet/messages.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>

namespace flock::natnet {

enum class ParseErrorReason : std::uint8_t {
  truncated,               ///< a field runs past the end of the datagram
  length_mismatch,         ///< header payload length disagrees with the datagram size
  unexpected_message_id,   ///< the parser for one message got another id
  unsupported_version,     ///< NatNet version unknown (major < 2) for a version-dependent message
  negative_count,          ///< a count field is < 0
  count_exceeds_data,      ///< count × minimum record size is more than the bytes left
  unterminated_string,     ///< no NUL before the end of the datagram / fixed field
  section_size_mismatch,   ///< a 4.1+ section's declared byte size disagrees with its content
  bad_end_marker,          ///< the end-of-data int32 is not 0
  trailing_bytes,          ///< bytes left after the end of the message
};
inline constexpr std::size_t kParseErrorReasonCount = 10;

[[nodiscard]] std::string_view to_string(ParseErrorReason reason);

struct ParseError {
  ParseErrorReason reason = ParseErrorReason::truncated;
  std::string message;  ///< names the field and offset
};

template <typename T>
using ParseResult = std::expected<T, ParseError>;

/// Reads the 4-byte header and checks payload_bytes == datagram.size() - 4.
[[nodiscard]] ParseResult<MessageHeader> parse_header(std::span<const std::byte> datagram);

struct FrameParseOptions {
  /// 4.1+: reject a frame whose section content disagrees with the section's declared byte size.
  bool check_section_sizes = true;
};

/// The parse_* functions below take a whole datagram (header included) of the matching id.
[[nodiscard]] ParseResult<ServerInfo> parse_server_info(std::span<const std::byte> datagram);
[[nodiscard]] ParseResult<FrameOfData> parse_frame_of_data(std::span<const std::byte> datagram,
                                                           Version version,
                                                           FrameParseOptions options = {});
[[nodiscard]] ParseResult<ModelDef> parse_model_def(std::span<const std::byte> datagram,
                                                    Version version);

/// Rejected datagrams by reason, and accepted ones by kind.
struct ParseStats {
  std::uint64_t frames_accepted = 0;
  std::uint64_t server_infos_accepted = 0;
  std::uint64_t model_defs_accepted = 0;
  std::uint64_t other_messages = 0;  ///< well-formed header, message not decoded here
  std::array<std::uint64_t, kParseErrorReasonCount> rejected_by_reason{};

  [[nodiscard]] std::uint64_t rejected(ParseErrorReason reason) const {
    return rejected_by_reason[static_cast<std::size_t>(reason)];
  }
  [[nodiscard]] std::uint64_t rejected_total() const;
};

/// A message this side does not decode: its header only.
struct OtherMessage {
  MessageHeader header;
};
using Message = std::variant<ServerInfo, FrameOfData, ModelDef, OtherMessage>;

/// Stateful front end for a stream: remembers the NatNet version from SERVERINFO (unless an
/// override is given), dispatches on the message id and counts results in ParseStats.
/// A FRAMEOFDATA before any version is known is rejected as unsupported_version.
class Decoder {
 public:
  Decoder() = default;
  explicit Decoder(std::optional<Version> version_override, FrameParseOptions options = {})
      : override_(version_override), options_(options) {}

  [[nodiscard]] ParseResult<Message> decode(std::span<const std::byte> datagram);

  [[nodiscard]] std::optional<Version> version() const { return override_ ? override_ : from_server_; }
  void set_server_version(Version version) { from_server_ = version; }
  [[nodiscard]] const ParseStats& stats() const { return stats_; }

 private:
  std::optional<Version> override_;
  FrameParseOptions options_;
  std::optional<Version> from_server_;
  ParseStats stats_;
};

/// Reinterpret text bytes, e.g. a std::string or vector<char>, as a byte span.
[[nodiscard]] inline std::span<const std::byte> as_bytes(std::string_view text) {
  return {reinterpret_cast<const std::byte*>(text.data()), text.size()};
}

}  // namespace flock::natnet
