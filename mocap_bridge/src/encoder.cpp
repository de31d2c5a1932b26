#include "flock/natnet/encoder.hpp"

#include <cstring>
#include <limits>

namespace flock::natnet {
namespace {

class Writer {
 public:
  explicit Writer(Version v) : v_(v) {}

  template <typename T>
  void put(T value) {
    const auto at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &value, sizeof(T));
  }
  void i32(std::int32_t v) { put(v); }
  void count(std::size_t n) { put(static_cast<std::int32_t>(n)); }
  void f32(float v) { put(v); }
  void vec(const Vec3f& p) {
    put(p.x);
    put(p.y);
    put(p.z);
  }
  void quat(const Quatf& q) {
    put(q.x);
    put(q.y);
    put(q.z);
    put(q.w);
  }
  void cstr(const std::string& s) {
    const auto at = out_.size();
    out_.resize(at + s.size() + 1);
    std::memcpy(out_.data() + at, s.data(), s.size());
  }
  /// A count, then (4.1+) a byte-size placeholder; returns where the size goes.
  std::size_t open_section(std::size_t n) {
    count(n);
    return size_placeholder();
  }
  /// 4.1+: a byte-size placeholder closed by close_section(); before 4.1 nothing.
  std::size_t size_placeholder() {
    if (!v_.has_section_sizes()) return 0;
    const auto at = out_.size();
    i32(0);
    return at;
  }
  void close_section(std::size_t at) {
    if (!v_.has_section_sizes()) return;
    const auto size = static_cast<std::int32_t>(out_.size() - at - 4);
    std::memcpy(out_.data() + at, &size, 4);
  }
  std::expected<std::vector<std::byte>, std::string> finish() {
    const std::size_t payload = out_.size() - kHeaderBytes;
    if (payload > std::numeric_limits<std::uint16_t>::max()) {
      return std::unexpected("message of " + std::to_string(payload) + " bytes does not fit one NatNet datagram");
    }
    const auto len = static_cast<std::uint16_t>(payload);
    std::memcpy(out_.data() + 2, &len, 2);
    return std::move(out_);
  }

  [[nodiscard]] Version version() const { return v_; }

 private:
  Version v_;
  std::vector<std::byte> out_;
};

void rigid_body(Writer& w, const RigidBody& rb) {
  const Version v = w.version();
  w.i32(rb.id);
  w.vec(rb.position_m);
  w.quat(rb.orientation);
  if (v.major < 3) w.i32(0);
  if (v.at_least(2, 0)) w.f32(rb.mean_error_m);
  if (v.at_least(2, 6)) {
    const auto params = static_cast<std::uint16_t>((rb.params & ~0x01U) | (rb.tracking_valid ? 0x01U : 0U));
    w.put(params);
  }
}

void analog(Writer& w, const std::vector<AnalogDevice>& devices) {
  const auto at = w.open_section(devices.size());
  for (const auto& d : devices) {
    w.i32(d.id);
    w.count(d.channels.size());
    for (const auto& channel : d.channels) {
      w.count(channel.size());
      for (float sample : channel) w.f32(sample);
    }
  }
  w.close_section(at);
}

}  // namespace

std::expected<std::vector<std::byte>, std::string> encode_frame_of_data(const FrameOfData& f, Version v) {
  if (v.major < 2) return std::unexpected(std::string("NatNet versions before 2.0 are not supported"));
  Writer w(v);
  w.put(static_cast<std::uint16_t>(MessageId::frame_of_data));
  w.put(std::uint16_t{0});
  w.i32(f.frame_number);

  auto at = w.open_section(f.marker_sets.size());
  for (const auto& set : f.marker_sets) {
    w.cstr(set.name);
    w.count(set.markers_m.size());
    for (const auto& m : set.markers_m) w.vec(m);
  }
  w.close_section(at);

  at = w.open_section(f.other_markers_m.size());
  for (const auto& m : f.other_markers_m) w.vec(m);
  w.close_section(at);

  at = w.open_section(f.rigid_bodies.size());
  for (const auto& rb : f.rigid_bodies) rigid_body(w, rb);
  w.close_section(at);

  if (v.at_least(2, 1)) {
    at = w.open_section(f.skeletons.size());
    for (const auto& s : f.skeletons) {
      w.i32(s.id);
      w.count(s.rigid_bodies.size());
      for (const auto& rb : s.rigid_bodies) rigid_body(w, rb);
    }
    w.close_section(at);
  }
  if (v.has_section_sizes()) {
    at = w.open_section(f.assets.size());
    for (const auto& a : f.assets) {
      w.i32(a.id);
      w.count(a.rigid_bodies.size());
      for (const auto& rb : a.rigid_bodies) {
        w.i32(rb.id);
        w.vec(rb.position_m);
        w.quat(rb.orientation);
        w.f32(rb.mean_error_m);
        w.put(rb.params);
      }
      w.count(a.markers.size());
      for (const auto& m : a.markers) {
        w.i32(m.id);
        w.vec(m.position_m);
        w.f32(m.size_m);
        w.put(m.params);
        w.f32(m.residual_m);
      }
    }
    w.close_section(at);
  }
  if (v.at_least(2, 3)) {
    at = w.open_section(f.labeled_markers.size());
    for (const auto& m : f.labeled_markers) {
      w.i32(m.id);
      w.vec(m.position_m);
      w.f32(m.size_m);
      if (v.at_least(2, 6)) w.put(m.params);
      if (v.at_least(3, 0)) w.f32(m.residual_m);
    }
    w.close_section(at);
  }
  if (v.at_least(2, 9)) analog(w, f.force_plates);
  if (v.at_least(2, 11)) analog(w, f.devices);
  if (v.major < 3) w.f32(f.software_latency.value_or(0.0F));
  w.put(f.timecode);
  w.put(f.timecode_sub);
  if (v.at_least(2, 7)) {
    w.put(f.timestamp_s);
  } else {
    w.f32(static_cast<float>(f.timestamp_s));
  }
  if (v.at_least(3, 0)) {
    const HiResStamps s = f.hires_stamps.value_or(HiResStamps{});
    w.put(s.camera_mid_exposure_ticks);
    w.put(s.data_received_ticks);
    w.put(s.transmit_ticks);
  }
  if (v.has_section_sizes()) {
    const PrecisionTimestamp p = f.precision_timestamp.value_or(PrecisionTimestamp{});
    w.put(p.seconds);
    w.put(p.fraction);
  }
  if (v.at_least(2, 6)) w.put(f.params);
  w.i32(0);
  return w.finish();
}

std::vector<std::byte> encode_server_info(const ServerInfo& info) {
  Writer w(info.natnet_version);
  w.put(static_cast<std::uint16_t>(MessageId::server_info));
  w.put(std::uint16_t{0});
  std::string name = info.app_name.substr(0, kFixedNameBytes - 1);
  name.resize(kFixedNameBytes, '\0');
  for (char c : name) w.put(c);
  for (auto b : info.app_version) w.put(b);
  w.put(static_cast<std::uint8_t>(info.natnet_version.major));
  w.put(static_cast<std::uint8_t>(info.natnet_version.minor));
  w.put(static_cast<std::uint8_t>(info.natnet_version.build));
  w.put(static_cast<std::uint8_t>(info.natnet_version.revision));
  if (info.has_connection_info) {
    w.put(info.hires_clock_hz);
    w.put(info.data_port);
    w.put(static_cast<std::uint8_t>(info.is_multicast ? 1 : 0));
    for (auto b : info.multicast_group) w.put(b);
  }
  return *w.finish();
}

std::expected<std::vector<std::byte>, std::string> encode_model_def(const std::vector<RigidBodyDescription>& bodies,
                                                                   Version v) {
  if (v.major < 2) return std::unexpected(std::string("NatNet versions before 2.0 are not supported"));
  constexpr std::int32_t kRigidBodyType = 1;
  Writer w(v);
  w.put(static_cast<std::uint16_t>(MessageId::model_def));
  w.put(std::uint16_t{0});
  w.count(bodies.size());
  for (const auto& rb : bodies) {
    w.i32(kRigidBodyType);
    const std::size_t size_at = w.size_placeholder();
    w.cstr(rb.name);
    w.i32(rb.id);
    w.i32(rb.parent_id);
    w.vec(rb.offset_m);
    if (v.at_least(3, 0)) {
      w.count(rb.marker_positions_m.size());
      for (const auto& m : rb.marker_positions_m) w.vec(m);
      for (std::size_t i = 0; i < rb.marker_positions_m.size(); ++i) w.i32(0);
      if (v.at_least(4, 0)) {
        for (std::size_t i = 0; i < rb.marker_positions_m.size(); ++i) w.cstr("Marker" + std::to_string(i + 1));
      }
    }
    w.close_section(size_at);
  }
  return w.finish();
}

Vec3f position_from_enu(const Vec3d& p, UpAxis up) {
  if (up == UpAxis::z) return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
  return {static_cast<float>(p.x), static_cast<float>(p.z), static_cast<float>(-p.y)};
}

Quatf orientation_from_enu(const Quatd& q, UpAxis up) {
  if (up == UpAxis::z) {
    return {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z), static_cast<float>(q.w)};
  }
  return {static_cast<float>(q.x), static_cast<float>(q.z), static_cast<float>(-q.y), static_cast<float>(q.w)};
}

}  // namespace flock::natnet
