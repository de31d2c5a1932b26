#pragma once
// Little-endian cursor over untrusted bytes with a sticky error: the first failed read records
// the reason and every later read returns 0 (counts return 0), so loops end and callers check
// ok() at section boundaries. It never reads outside its span.

#include "flock/natnet/parser.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace flock::natnet::detail {

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::byte> bytes, std::size_t base_offset = 0)
      : bytes_(bytes), base_offset_(base_offset) {}

  [[nodiscard]] bool ok() const { return !error_; }
  [[nodiscard]] const ParseError& error() const { return *error_; }
  [[nodiscard]] std::size_t position() const { return pos_; }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - pos_; }

  void fail(ParseErrorReason reason, std::string_view what) {
    if (!error_) {
      error_ = ParseError{reason, std::string(what) + " at byte " + std::to_string(base_offset_ + pos_)};
    }
  }

  [[nodiscard]] bool need(std::size_t n, std::string_view what) {
    if (error_) return false;
    if (n > remaining()) {
      fail(ParseErrorReason::truncated, std::string(what) + ": needs " + std::to_string(n) +
                                            " bytes, " + std::to_string(remaining()) + " left");
      return false;
    }
    return true;
  }

  template <typename T>
  [[nodiscard]] T read(std::string_view what) {
    static_assert(std::endian::native == std::endian::little, "NatNet is little-endian");
    T value{};
    if (!need(sizeof(T), what)) return value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }

  std::int32_t i32(std::string_view what) { return read<std::int32_t>(what); }
  std::uint32_t u32(std::string_view what) { return read<std::uint32_t>(what); }
  std::uint16_t u16(std::string_view what) { return read<std::uint16_t>(what); }
  std::uint64_t u64(std::string_view what) { return read<std::uint64_t>(what); }
  std::uint8_t u8(std::string_view what) { return read<std::uint8_t>(what); }
  float f32(std::string_view what) { return read<float>(what); }
  double f64(std::string_view what) { return read<double>(what); }

  Vec3f vec3(std::string_view what) {
    if (!need(12, what)) return {};
    Vec3f v;
    v.x = f32(what);
    v.y = f32(what);
    v.z = f32(what);
    return v;
  }

  Quatf quat(std::string_view what) {
    if (!need(16, what)) return {};
    Quatf q;
    q.x = f32(what);
    q.y = f32(what);
    q.z = f32(what);
    q.w = f32(what);
    return q;
  }

  /// Reads a count and checks it against the bytes left: count × min_record_bytes <= remaining.
  std::int32_t count(std::string_view what, std::size_t min_record_bytes) {
    const std::int32_t n = i32(what);
    if (error_) return 0;
    if (n < 0) {
      fail(ParseErrorReason::negative_count, std::string(what) + " = " + std::to_string(n));
      return 0;
    }
    if (static_cast<std::uint64_t>(n) * min_record_bytes > remaining()) {
      fail(ParseErrorReason::count_exceeds_data,
           std::string(what) + " = " + std::to_string(n) + " needs at least " +
               std::to_string(static_cast<std::uint64_t>(n) * min_record_bytes) + " bytes, " +
               std::to_string(remaining()) + " left");
      return 0;
    }
    return n;
  }

  /// NUL-terminated string; the NUL must lie inside the data.
  std::string cstr(std::string_view what) {
    if (error_) return {};
    const auto* begin = reinterpret_cast<const char*>(bytes_.data() + pos_);
    const std::size_t left = remaining();
    const void* nul = std::memchr(begin, '\0', left);
    if (nul == nullptr) {
      fail(ParseErrorReason::unterminated_string, std::string(what) + ": no NUL");
      return {};
    }
    const auto length = static_cast<std::size_t>(static_cast<const char*>(nul) - begin);
    pos_ += length + 1;
    return std::string(begin, length);
  }

  /// Fixed-size field holding a NUL-terminated string; the NUL must lie inside the field.
  std::string fixed_string(std::size_t field_bytes, std::string_view what) {
    if (!need(field_bytes, what)) return {};
    const auto* begin = reinterpret_cast<const char*>(bytes_.data() + pos_);
    const void* nul = std::memchr(begin, '\0', field_bytes);
    if (nul == nullptr) {
      fail(ParseErrorReason::unterminated_string,
           std::string(what) + ": no NUL in " + std::to_string(field_bytes) + " bytes");
      return {};
    }
    pos_ += field_bytes;
    return std::string(begin, static_cast<std::size_t>(static_cast<const char*>(nul) - begin));
  }

  void skip(std::size_t n, std::string_view what) {
    if (need(n, what)) pos_ += n;
  }

 private:
  std::span<const std::byte> bytes_;
  std::size_t base_offset_ = 0;
  std::size_t pos_ = 0;
  std::optional<ParseError> error_;
};

}  // namespace flock::natnet::detail
