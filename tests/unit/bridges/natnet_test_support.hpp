#pragma once
// Test-side helpers for the NatNet tests: locating the real captures, a pcapng reader (no
// libpcap) and a NatNet frame packer written from the FRAMEOFDATA table in protocols.md,
// independently of the parser.

#include "flock/natnet/messages.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace flock::natnet::test {

inline std::string testdata_dir() {
  if (const char* env = std::getenv("FLOCK_TESTDATA_DIR"); env != nullptr && *env != '\0') return env;
  return FLOCK_NATNET_TESTDATA_DIR;
}

inline std::vector<std::byte> read_file(const std::string& name) {
  const std::string path = testdata_dir() + "/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open test data " + path);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(chars.size());
  std::memcpy(bytes.data(), chars.data(), chars.size());
  return bytes;
}

inline std::string read_text(const std::string& name) {
  const auto bytes = read_file(name);
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

// ---------------------------------------------------------------------------------------------
// pcapng: Section Header (0x0A0D0D0A), Interface Description (1), Enhanced Packet (6) blocks.
// Only little-endian sections, Ethernet link type, IPv4 and UDP are decoded.

struct UdpDatagram {
  std::uint32_t src_ip = 0;  ///< host order, e.g. 0xC0A8006A for 192.168.0.106
  std::uint32_t dst_ip = 0;
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  std::vector<std::byte> payload;
};

struct PcapngContents {
  std::vector<UdpDatagram> udp;
  std::size_t enhanced_packets = 0;
  std::size_t non_udp_packets = 0;
  std::size_t fragmented_packets = 0;
};

inline std::uint32_t le32(const std::vector<std::byte>& d, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, d.data() + at, 4);
  return v;
}
inline std::uint16_t le16(const std::vector<std::byte>& d, std::size_t at) {
  std::uint16_t v = 0;
  std::memcpy(&v, d.data() + at, 2);
  return v;
}
inline std::uint16_t be16(const std::vector<std::byte>& d, std::size_t at) {
  return static_cast<std::uint16_t>((std::to_integer<unsigned>(d[at]) << 8U) | std::to_integer<unsigned>(d[at + 1]));
}
inline std::uint32_t be32(const std::vector<std::byte>& d, std::size_t at) {
  return (static_cast<std::uint32_t>(be16(d, at)) << 16U) | be16(d, at + 2);
}

inline PcapngContents read_pcapng(const std::vector<std::byte>& file) {
  constexpr std::uint32_t kSectionHeader = 0x0A0D0D0A;
  constexpr std::uint32_t kInterfaceDescription = 1;
  constexpr std::uint32_t kEnhancedPacket = 6;
  constexpr std::uint32_t kByteOrderMagic = 0x1A2B3C4D;
  constexpr std::uint16_t kLinkEthernet = 1;
  PcapngContents out;
  std::vector<std::uint16_t> link_types;
  std::size_t at = 0;
  while (at + 12 <= file.size()) {
    const std::uint32_t type = le32(file, at);
    const std::uint32_t length = le32(file, at + 4);
    if (length < 12 || length % 4 != 0 || at + length > file.size()) throw std::runtime_error("bad pcapng block");
    if (le32(file, at + length - 4) != length) throw std::runtime_error("pcapng trailing length mismatch");
    if (type == kSectionHeader) {
      if (le32(file, at + 8) != kByteOrderMagic) throw std::runtime_error("big-endian pcapng not supported");
      link_types.clear();
    } else if (type == kInterfaceDescription) {
      link_types.push_back(le16(file, at + 8));
    } else if (type == kEnhancedPacket) {
      ++out.enhanced_packets;
      const std::uint32_t interface = le32(file, at + 8);
      const std::uint32_t captured = le32(file, at + 20);
      if (interface >= link_types.size() || link_types[interface] != kLinkEthernet) {
        throw std::runtime_error("packet on a non-Ethernet interface");
      }
      if (28 + captured > length) throw std::runtime_error("packet longer than its block");
      const std::vector<std::byte> frame(file.begin() + static_cast<std::ptrdiff_t>(at + 28),
                                         file.begin() + static_cast<std::ptrdiff_t>(at + 28 + captured));
      std::size_t ip = 14;
      std::uint16_t ethertype = be16(frame, 12);
      if (ethertype == 0x8100) {
        ethertype = be16(frame, 16);
        ip = 18;
      }
      if (ethertype != 0x0800 || frame.size() < ip + 20 || std::to_integer<unsigned>(frame[ip + 9]) != 17) {
        ++out.non_udp_packets;
      } else {
        const std::size_t ihl = (std::to_integer<unsigned>(frame[ip]) & 0x0FU) * 4U;
        const std::uint16_t flags_fragment = be16(frame, ip + 6);
        const std::uint16_t total_length = be16(frame, ip + 2);
        if ((flags_fragment & 0x3FFFU) != 0) {
          ++out.fragmented_packets;
        } else {
          const std::size_t udp = ip + ihl;
          UdpDatagram d;
          d.src_ip = be32(frame, ip + 12);
          d.dst_ip = be32(frame, ip + 16);
          d.src_port = be16(frame, udp);
          d.dst_port = be16(frame, udp + 2);
          const std::uint16_t udp_length = be16(frame, udp + 4);
          if (udp_length < 8 || udp + udp_length > frame.size() || ip + total_length > frame.size()) {
            throw std::runtime_error("UDP length runs past the captured frame");
          }
          d.payload.assign(frame.begin() + static_cast<std::ptrdiff_t>(udp + 8),
                           frame.begin() + static_cast<std::ptrdiff_t>(udp + udp_length));
          out.udp.push_back(std::move(d));
        }
      }
    }
    at += length;
  }
  if (at != file.size()) throw std::runtime_error("pcapng ends inside a block");
  return out;
}

// ---------------------------------------------------------------------------------------------
// FRAMEOFDATA packer written from the protocols.md table (not from the parser).

class Packer {
 public:
  explicit Packer(Version v) : v_(v) {}

  std::vector<std::byte> pack(const FrameOfData& f) {
    out_.clear();
    sizes_.clear();
    size_offsets_.clear();
    put<std::uint16_t>(7);
    put<std::uint16_t>(0);  // payload length, patched at the end
    put<std::int32_t>(f.frame_number);

    begin_section(static_cast<std::int32_t>(f.marker_sets.size()));
    for (const auto& set : f.marker_sets) {
      put_cstr(set.name);
      put<std::int32_t>(static_cast<std::int32_t>(set.markers_m.size()));
      for (const auto& m : set.markers_m) put_vec(m);
    }
    end_section();

    begin_section(static_cast<std::int32_t>(f.other_markers_m.size()));
    for (const auto& m : f.other_markers_m) put_vec(m);
    end_section();

    begin_section(static_cast<std::int32_t>(f.rigid_bodies.size()));
    for (const auto& rb : f.rigid_bodies) put_rigid_body(rb);
    end_section();

    if (ge(2, 1)) {
      begin_section(static_cast<std::int32_t>(f.skeletons.size()));
      for (const auto& s : f.skeletons) {
        put<std::int32_t>(s.id);
        put<std::int32_t>(static_cast<std::int32_t>(s.rigid_bodies.size()));
        for (const auto& rb : s.rigid_bodies) put_rigid_body(rb);
      }
      end_section();
    }
    if (ge(4, 1)) {
      begin_section(static_cast<std::int32_t>(f.assets.size()));
      for (const auto& a : f.assets) {
        put<std::int32_t>(a.id);
        put<std::int32_t>(static_cast<std::int32_t>(a.rigid_bodies.size()));
        for (const auto& rb : a.rigid_bodies) {
          put<std::int32_t>(rb.id);
          put_vec(rb.position_m);
          put_quat(rb.orientation);
          put<float>(rb.mean_error_m);
          put<std::uint16_t>(rb.params);
        }
        put<std::int32_t>(static_cast<std::int32_t>(a.markers.size()));
        for (const auto& m : a.markers) {
          put<std::int32_t>(m.id);
          put_vec(m.position_m);
          put<float>(m.size_m);
          put<std::uint16_t>(m.params);
          put<float>(m.residual_m);
        }
      }
      end_section();
    }
    if (ge(2, 3)) {
      begin_section(static_cast<std::int32_t>(f.labeled_markers.size()));
      for (const auto& m : f.labeled_markers) {
        put<std::int32_t>(m.id);
        put_vec(m.position_m);
        put<float>(m.size_m);
        if (ge(2, 6)) put<std::uint16_t>(m.params);
        if (ge(3, 0)) put<float>(m.residual_m);
      }
      end_section();
    }
    if (ge(2, 9)) put_devices(f.force_plates);
    if (ge(2, 11)) put_devices(f.devices);
    if (!ge(3, 0)) put<float>(f.software_latency.value_or(0.0F));
    put<std::uint32_t>(f.timecode);
    put<std::uint32_t>(f.timecode_sub);
    if (ge(2, 7)) {
      put<double>(f.timestamp_s);
    } else {
      put<float>(static_cast<float>(f.timestamp_s));
    }
    if (ge(3, 0)) {
      const HiResStamps s = f.hires_stamps.value_or(HiResStamps{});
      put<std::uint64_t>(s.camera_mid_exposure_ticks);
      put<std::uint64_t>(s.data_received_ticks);
      put<std::uint64_t>(s.transmit_ticks);
    }
    if (ge(4, 1)) {
      const PrecisionTimestamp p = f.precision_timestamp.value_or(PrecisionTimestamp{});
      put<std::uint32_t>(p.seconds);
      put<std::uint32_t>(p.fraction);
    }
    if (ge(2, 6)) put<std::uint16_t>(f.params);
    put<std::int32_t>(0);
    const auto payload = static_cast<std::uint16_t>(out_.size() - 4);
    std::memcpy(out_.data() + 2, &payload, 2);
    return out_;
  }

  /// Byte sizes written for each 4.1+ section of the last pack(), in order.
  [[nodiscard]] const std::vector<std::int32_t>& section_sizes() const { return sizes_; }
  /// Byte offsets (in the datagram) of each section-size field of the last pack().
  [[nodiscard]] const std::vector<std::size_t>& section_size_offsets() const { return size_offsets_; }

 private:
  [[nodiscard]] bool ge(int major, int minor) const {
    return v_.major > major || (v_.major == major && v_.minor >= minor);
  }

  template <typename T>
  void put(T value) {
    const auto at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &value, sizeof(T));
  }
  void put_cstr(const std::string& s) {
    for (char c : s) out_.push_back(static_cast<std::byte>(c));
    out_.push_back(std::byte{0});
  }
  void put_vec(const Vec3f& v) {
    put<float>(v.x);
    put<float>(v.y);
    put<float>(v.z);
  }
  void put_quat(const Quatf& q) {
    put<float>(q.x);
    put<float>(q.y);
    put<float>(q.z);
    put<float>(q.w);
  }
  void put_rigid_body(const RigidBody& rb) {
    put<std::int32_t>(rb.id);
    put_vec(rb.position_m);
    put_quat(rb.orientation);
    if (v_.major < 3) {
      put<std::int32_t>(rb.legacy_marker_count);
      for (int i = 0; i < rb.legacy_marker_count; ++i) put_vec(Vec3f{0.1F * static_cast<float>(i), 0.0F, 0.0F});
      if (v_.major >= 2) {
        for (int i = 0; i < rb.legacy_marker_count; ++i) put<std::int32_t>(i);
        for (int i = 0; i < rb.legacy_marker_count; ++i) put<float>(0.01F);
      }
    }
    if (ge(2, 0)) put<float>(rb.mean_error_m);
    if (ge(2, 6)) put<std::uint16_t>(rb.params);
  }
  void put_devices(const std::vector<AnalogDevice>& devices) {
    begin_section(static_cast<std::int32_t>(devices.size()));
    for (const auto& d : devices) {
      put<std::int32_t>(d.id);
      put<std::int32_t>(static_cast<std::int32_t>(d.channels.size()));
      for (const auto& channel : d.channels) {
        put<std::int32_t>(static_cast<std::int32_t>(channel.size()));
        for (float sample : channel) put<float>(sample);
      }
    }
    end_section();
  }
  void begin_section(std::int32_t count) {
    put<std::int32_t>(count);
    if (ge(4, 1)) {
      section_at_ = out_.size();
      put<std::int32_t>(0);
    }
  }
  void end_section() {
    if (!ge(4, 1)) return;
    const auto size = static_cast<std::int32_t>(out_.size() - section_at_ - 4);
    std::memcpy(out_.data() + section_at_, &size, 4);
    sizes_.push_back(size);
    size_offsets_.push_back(section_at_);
  }

  Version v_;
  std::vector<std::byte> out_;
  std::size_t section_at_ = 0;
  std::vector<std::int32_t> sizes_;
  std::vector<std::size_t> size_offsets_;
};

}  // namespace flock::natnet::test
