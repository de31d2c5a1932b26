#include "flock/natnet/parser.hpp"

#include "byte_reader.hpp"

#include <string>

namespace flock::natnet {
namespace {

using detail::ByteReader;

constexpr std::size_t kVec3Bytes = 12;
constexpr std::size_t kServerInfoLegacyPayload = kFixedNameBytes + 4 + 4;
constexpr std::size_t kServerInfoPayload = kServerInfoLegacyPayload + 8 + 2 + 1 + 4;

std::unexpected<ParseError> fail(ParseErrorReason reason, std::string message) {
  return std::unexpected(ParseError{reason, std::move(message)});
}

/// Checks the header and the expected id; returns a reader over the payload.
ParseResult<ByteReader> open_payload(std::span<const std::byte> datagram, MessageId expected) {
  auto header = parse_header(datagram);
  if (!header) return std::unexpected(header.error());
  if (header->id != static_cast<std::uint16_t>(expected)) {
    return fail(ParseErrorReason::unexpected_message_id,
                "message id " + std::to_string(header->id) + ", expected " +
                    std::to_string(static_cast<int>(expected)));
  }
  return ByteReader(datagram.subspan(kHeaderBytes), kHeaderBytes);
}

ParseResult<void> check_version(Version version) {
  if (version.major < 2) {
    return fail(ParseErrorReason::unsupported_version,
                "NatNet version " + std::to_string(version.major) + "." +
                    std::to_string(version.minor) + " is not supported (2.0 or later)");
  }
  return {};
}

/// The 4.1+ byte size that follows a section's count, and the check that the content matches.
class SectionScope {
 public:
  SectionScope(ByteReader& reader, Version version, bool check, std::int32_t* declared,
               std::string_view name)
      : reader_(reader), check_(check), name_(name) {
    if (!version.has_section_sizes()) return;
    active_ = true;
    size_ = reader_.i32(name_);
    if (declared != nullptr) *declared = size_;
    start_ = reader_.position();
    if (reader_.ok() && check_ &&
        (size_ < 0 || static_cast<std::size_t>(size_) > reader_.remaining())) {
      reader_.fail(ParseErrorReason::section_size_mismatch,
                   std::string(name_) + " = " + std::to_string(size_) + " with " +
                       std::to_string(reader_.remaining()) + " bytes left");
    }
  }
  void close() {
    if (!active_ || !check_ || !reader_.ok()) return;
    const std::size_t used = reader_.position() - start_;
    if (used != static_cast<std::size_t>(size_)) {
      reader_.fail(ParseErrorReason::section_size_mismatch,
                   std::string(name_) + " declares " + std::to_string(size_) +
                       " bytes, content has " + std::to_string(used));
    }
  }

 private:
  ByteReader& reader_;
  bool check_;
  std::string_view name_;
  bool active_ = false;
  std::int32_t size_ = 0;
  std::size_t start_ = 0;
};

std::size_t rigid_body_min_bytes(Version v) {
  std::size_t n = 4 + 12 + 16;
  if (v.major < 3) n += 4;
  if (v.at_least(2, 0)) n += 4;
  if (v.at_least(2, 6)) n += 2;
  return n;
}

std::size_t labeled_marker_min_bytes(Version v) {
  std::size_t n = 4 + 12 + 4;
  if (v.at_least(2, 6)) n += 2;
  if (v.at_least(3, 0)) n += 4;
  return n;
}

RigidBody read_rigid_body(ByteReader& r, Version v) {
  RigidBody rb;
  rb.id = r.i32("rigid body id");
  rb.position_m = r.vec3("rigid body position");
  rb.orientation = r.quat("rigid body orientation");
  if (v.major < 3) {
    rb.legacy_marker_count = r.count("rigid body marker count", kVec3Bytes + (v.major >= 2 ? 8 : 0));
    r.skip(static_cast<std::size_t>(rb.legacy_marker_count) * kVec3Bytes, "rigid body markers");
    if (v.major >= 2) {
      r.skip(static_cast<std::size_t>(rb.legacy_marker_count) * 4, "rigid body marker ids");
      r.skip(static_cast<std::size_t>(rb.legacy_marker_count) * 4, "rigid body marker sizes");
    }
  }
  if (v.at_least(2, 0)) rb.mean_error_m = r.f32("rigid body mean error");
  if (v.at_least(2, 6)) {
    rb.params = r.u16("rigid body params");
    rb.tracking_valid = (rb.params & 0x01U) != 0;
  }
  return rb;
}

AnalogDevice read_analog_device(ByteReader& r) {
  AnalogDevice d;
  d.id = r.i32("device id");
  const std::int32_t channels = r.count("device channel count", 4);
  d.channels.reserve(static_cast<std::size_t>(channels));
  for (std::int32_t c = 0; c < channels && r.ok(); ++c) {
    const std::int32_t frames = r.count("device sample count", 4);
    std::vector<float> samples;
    samples.reserve(static_cast<std::size_t>(frames));
    for (std::int32_t f = 0; f < frames && r.ok(); ++f) samples.push_back(r.f32("device sample"));
    d.channels.push_back(std::move(samples));
  }
  return d;
}

std::vector<AnalogDevice> read_analog_section(ByteReader& r, Version v, bool check,
                                              std::int32_t* declared, std::string_view count_name,
                                              std::string_view size_name) {
  std::vector<AnalogDevice> devices;
  const std::int32_t n = r.count(count_name, 8);
  SectionScope section(r, v, check, declared, size_name);
  devices.reserve(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n && r.ok(); ++i) devices.push_back(read_analog_device(r));
  section.close();
  return devices;
}

}  // namespace

std::string_view to_string(ParseErrorReason reason) {
  switch (reason) {
    case ParseErrorReason::truncated: return "truncated";
    case ParseErrorReason::length_mismatch: return "length_mismatch";
    case ParseErrorReason::unexpected_message_id: return "unexpected_message_id";
    case ParseErrorReason::unsupported_version: return "unsupported_version";
    case ParseErrorReason::negative_count: return "negative_count";
    case ParseErrorReason::count_exceeds_data: return "count_exceeds_data";
    case ParseErrorReason::unterminated_string: return "unterminated_string";
    case ParseErrorReason::section_size_mismatch: return "section_size_mismatch";
    case ParseErrorReason::bad_end_marker: return "bad_end_marker";
    case ParseErrorReason::trailing_bytes: return "trailing_bytes";
  }
  return "unknown";
}

std::uint64_t ParseStats::rejected_total() const {
  std::uint64_t total = 0;
  for (const auto n : rejected_by_reason) total += n;
  return total;
}

ParseResult<MessageHeader> parse_header(std::span<const std::byte> datagram) {
  ByteReader r(datagram);
  MessageHeader h;
  h.id = r.u16("message id");
  h.payload_bytes = r.u16("payload length");
  if (!r.ok()) return std::unexpected(r.error());
  if (h.payload_bytes != datagram.size() - kHeaderBytes) {
    return fail(ParseErrorReason::length_mismatch,
                "header declares " + std::to_string(h.payload_bytes) + " payload bytes, datagram has " +
                    std::to_string(datagram.size() - kHeaderBytes));
  }
  return h;
}

ParseResult<ServerInfo> parse_server_info(std::span<const std::byte> datagram) {
  auto opened = open_payload(datagram, MessageId::server_info);
  if (!opened) return std::unexpected(opened.error());
  ByteReader& r = *opened;
  const std::size_t payload = r.remaining();
  if (payload != kServerInfoLegacyPayload && payload != kServerInfoPayload) {
    return fail(ParseErrorReason::length_mismatch,
                "SERVERINFO payload is " + std::to_string(payload) + " bytes, expected " +
                    std::to_string(kServerInfoLegacyPayload) + " or " + std::to_string(kServerInfoPayload));
  }
  ServerInfo info;
  info.app_name = r.fixed_string(kFixedNameBytes, "server name");
  for (auto& b : info.app_version) b = r.u8("app version");
  info.natnet_version.major = r.u8("natnet version");
  info.natnet_version.minor = r.u8("natnet version");
  info.natnet_version.build = r.u8("natnet version");
  info.natnet_version.revision = r.u8("natnet version");
  if (payload == kServerInfoPayload) {
    info.has_connection_info = true;
    info.hires_clock_hz = r.u64("hi-res clock frequency");
    info.data_port = r.u16("data port");
    info.is_multicast = r.u8("is multicast") != 0;
    for (auto& b : info.multicast_group) b = r.u8("multicast group");
  }
  if (!r.ok()) return std::unexpected(r.error());
  return info;
}

ParseResult<FrameOfData> parse_frame_of_data(std::span<const std::byte> datagram, Version v,
                                             FrameParseOptions options) {
  auto opened = open_payload(datagram, MessageId::frame_of_data);
  if (!opened) return std::unexpected(opened.error());
  if (auto ok = check_version(v); !ok) return std::unexpected(ok.error());
  ByteReader& r = *opened;
  const bool check = options.check_section_sizes;
  FrameOfData frame;
  SectionSizes sizes;

  frame.frame_number = r.i32("frame number");

  {
    const std::int32_t n = r.count("marker set count", 1 + 4);
    SectionScope section(r, v, check, &sizes.marker_sets, "marker set section size");
    frame.marker_sets.reserve(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n && r.ok(); ++i) {
      MarkerSet set;
      set.name = r.cstr("marker set name");
      const std::int32_t markers = r.count("marker set marker count", kVec3Bytes);
      set.markers_m.reserve(static_cast<std::size_t>(markers));
      for (std::int32_t m = 0; m < markers && r.ok(); ++m) set.markers_m.push_back(r.vec3("marker set marker"));
      frame.marker_sets.push_back(std::move(set));
    }
    section.close();
  }
  {
    const std::int32_t n = r.count("other marker count", kVec3Bytes);
    SectionScope section(r, v, check, &sizes.other_markers, "other marker section size");
    frame.other_markers_m.reserve(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n && r.ok(); ++i) frame.other_markers_m.push_back(r.vec3("other marker"));
    section.close();
  }
  {
    const std::int32_t n = r.count("rigid body count", rigid_body_min_bytes(v));
    SectionScope section(r, v, check, &sizes.rigid_bodies, "rigid body section size");
    frame.rigid_bodies.reserve(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n && r.ok(); ++i) frame.rigid_bodies.push_back(read_rigid_body(r, v));
    section.close();
  }
  if (v.at_least(2, 1)) {
    const std::int32_t n = r.count("skeleton count", 8);
    SectionScope section(r, v, check, &sizes.skeletons, "skeleton section size");
    frame.skeletons.reserve(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n && r.ok(); ++i) {
      Skeleton skeleton;
      skeleton.id = r.i32("skeleton id");
      const std::int32_t bodies = r.count("skeleton rigid body count", rigid_body_min_bytes(v));
      skeleton.rigid_bodies.reserve(static_cast<std::size_t>(bodies));
      for (std::int32_t b = 0; b < bodies && r.ok(); ++b) skeleton.rigid_bodies.push_back(read_rigid_body(r, v));
      frame.skeletons.push_back(std::move(skeleton));
    }
    section.close();
  }
  if (v.has_section_sizes()) {
    const std::int32_t n = r.count("asset count", 12);
    SectionScope section(r, v, check, &sizes.assets, "asset section size");
    frame.assets.reserve(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n && r.ok(); ++i) {
      Asset asset;
      asset.id = r.i32("asset id");
      const std::int32_t bodies = r.count("asset rigid body count", 38);
      asset.rigid_bodies.reserve(static_cast<std::size_t>(bodies));
      for (std::int32_t b = 0; b < bodies && r.ok(); ++b) {
        AssetRigidBody rb;
        rb.id = r.i32("asset rigid body id");
        rb.position_m = r.vec3("asset rigid body position");
        rb.orientation = r.quat("asset rigid body orientation");
        rb.mean_error_m = r.f32("asset rigid body mean error");
        rb.params = r.u16("asset rigid body params");
        asset.rigid_bodies.push_back(rb);
      }
      const std::int32_t markers = r.count("asset marker count", 26);
      asset.markers.reserve(static_cast<std::size_t>(markers));
      for (std::int32_t m = 0; m < markers && r.ok(); ++m) {
        AssetMarker mk;
        mk.id = r.i32("asset marker id");
        mk.position_m = r.vec3("asset marker position");
        mk.size_m = r.f32("asset marker size");
        mk.params = r.u16("asset marker params");
        mk.residual_m = r.f32("asset marker residual");
        asset.markers.push_back(mk);
      }
      frame.assets.push_back(std::move(asset));
    }
    section.close();
  }
  if (v.at_least(2, 3)) {
    const std::int32_t n = r.count("labeled marker count", labeled_marker_min_bytes(v));
    SectionScope section(r, v, check, &sizes.labeled_markers, "labeled marker section size");
    frame.labeled_markers.reserve(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n && r.ok(); ++i) {
      LabeledMarker mk;
      mk.id = r.i32("labeled marker id");
      mk.position_m = r.vec3("labeled marker position");
      mk.size_m = r.f32("labeled marker size");
      if (v.at_least(2, 6)) mk.params = r.u16("labeled marker params");
      if (v.at_least(3, 0)) mk.residual_m = r.f32("labeled marker residual");
      frame.labeled_markers.push_back(mk);
    }
    section.close();
  }
  if (v.at_least(2, 9)) {
    frame.force_plates = read_analog_section(r, v, check, &sizes.force_plates, "force plate count",
                                             "force plate section size");
  }
  if (v.at_least(2, 11)) {
    frame.devices = read_analog_section(r, v, check, &sizes.devices, "device count", "device section size");
  }
  if (v.major < 3) frame.software_latency = r.f32("software latency");
  frame.timecode = r.u32("timecode");
  frame.timecode_sub = r.u32("timecode sub");
  frame.timestamp_s = v.at_least(2, 7) ? r.f64("timestamp") : static_cast<double>(r.f32("timestamp"));
  if (v.at_least(3, 0)) {
    HiResStamps stamps;
    stamps.camera_mid_exposure_ticks = r.u64("mid-exposure stamp");
    stamps.data_received_ticks = r.u64("data received stamp");
    stamps.transmit_ticks = r.u64("transmit stamp");
    frame.hires_stamps = stamps;
  }
  if (v.has_section_sizes()) {
    PrecisionTimestamp precision;
    precision.seconds = r.u32("precision timestamp seconds");
    precision.fraction = r.u32("precision timestamp fraction");
    frame.precision_timestamp = precision;
  }
  if (v.at_least(2, 6)) frame.params = r.u16("frame params");
  const std::int32_t end_marker = r.i32("end of data");
  if (r.ok() && end_marker != 0) {
    r.fail(ParseErrorReason::bad_end_marker, "end of data is " + std::to_string(end_marker) + ", not 0");
  }
  if (r.ok() && r.remaining() != 0) {
    r.fail(ParseErrorReason::trailing_bytes, std::to_string(r.remaining()) + " bytes after end of data");
  }
  if (!r.ok()) return std::unexpected(r.error());
  if (v.has_section_sizes()) frame.section_sizes = sizes;
  return frame;
}

ParseResult<ModelDef> parse_model_def(std::span<const std::byte> datagram, Version v) {
  auto opened = open_payload(datagram, MessageId::model_def);
  if (!opened) return std::unexpected(opened.error());
  if (auto ok = check_version(v); !ok) return std::unexpected(ok.error());
  ByteReader& r = *opened;
  ModelDef def;
  constexpr std::int32_t kMarkerSetType = 0;
  constexpr std::int32_t kRigidBodyType = 1;
  def.description_count = r.count("description count", 4);
  for (std::int32_t i = 0; i < def.description_count && r.ok(); ++i) {
    const std::int32_t type = r.i32("description type");
    std::int32_t declared = 0;
    if (v.has_section_sizes()) {
      declared = r.i32("description size");
      if (r.ok() && (declared < 0 || static_cast<std::size_t>(declared) > r.remaining())) {
        r.fail(ParseErrorReason::section_size_mismatch,
               "description size " + std::to_string(declared) + " with " + std::to_string(r.remaining()) +
                   " bytes left");
      }
    }
    const std::size_t start = r.position();
    if (type == kMarkerSetType) {
      MarkerSetDescription set;
      set.name = r.cstr("marker set description name");
      const std::int32_t n = r.count("marker set description marker count", 1);
      for (std::int32_t m = 0; m < n && r.ok(); ++m) set.marker_names.push_back(r.cstr("marker name"));
      def.marker_sets.push_back(std::move(set));
    } else if (type == kRigidBodyType) {
      RigidBodyDescription rb;
      if (v.at_least(2, 0)) rb.name = r.cstr("rigid body description name");
      rb.id = r.i32("rigid body description id");
      rb.parent_id = r.i32("rigid body description parent id");
      rb.offset_m = r.vec3("rigid body description offset");
      if (v.at_least(3, 0)) {
        const std::int32_t n = r.count("rigid body description marker count", kVec3Bytes + 4);
        rb.marker_positions_m.reserve(static_cast<std::size_t>(n));
        for (std::int32_t m = 0; m < n && r.ok(); ++m) rb.marker_positions_m.push_back(r.vec3("marker offset"));
        r.skip(static_cast<std::size_t>(n) * 4, "marker required labels");
        if (v.at_least(4, 0)) {
          for (std::int32_t m = 0; m < n && r.ok(); ++m) (void)r.cstr("marker name");
        }
      }
      def.rigid_bodies.push_back(std::move(rb));
    } else if (v.has_section_sizes()) {
      r.skip(static_cast<std::size_t>(declared), "skipped description");
    } else {
      def.stopped_at_type = type;
      break;
    }
    if (r.ok() && v.has_section_sizes() && r.position() - start != static_cast<std::size_t>(declared)) {
      r.fail(ParseErrorReason::section_size_mismatch,
             "description declares " + std::to_string(declared) + " bytes, content has " +
                 std::to_string(r.position() - start));
    }
  }
  if (!r.ok()) return std::unexpected(r.error());
  if (!def.stopped_at_type && r.remaining() != 0) {
    return fail(ParseErrorReason::trailing_bytes, std::to_string(r.remaining()) + " bytes after MODELDEF");
  }
  return def;
}

ParseResult<Message> Decoder::decode(std::span<const std::byte> datagram) {
  auto count_error = [this](const ParseError& e) {
    ++stats_.rejected_by_reason[static_cast<std::size_t>(e.reason)];
    return std::unexpected(e);
  };
  auto header = parse_header(datagram);
  if (!header) return count_error(header.error());
  const auto unsupported = ParseError{ParseErrorReason::unsupported_version,
                                      "NatNet version unknown: no SERVERINFO yet and no override"};
  switch (static_cast<MessageId>(header->id)) {
    case MessageId::server_info: {
      auto info = parse_server_info(datagram);
      if (!info) return count_error(info.error());
      from_server_ = info->natnet_version;
      ++stats_.server_infos_accepted;
      return Message{std::move(*info)};
    }
    case MessageId::frame_of_data: {
      const auto v = version();
      if (!v) return count_error(unsupported);
      auto frame = parse_frame_of_data(datagram, *v, options_);
      if (!frame) return count_error(frame.error());
      ++stats_.frames_accepted;
      return Message{std::move(*frame)};
    }
    case MessageId::model_def: {
      const auto v = version();
      if (!v) return count_error(unsupported);
      auto def = parse_model_def(datagram, *v);
      if (!def) return count_error(def.error());
      ++stats_.model_defs_accepted;
      return Message{std::move(*def)};
    }
    default:
      ++stats_.other_messages;
      return Message{OtherMessage{*header}};
  }
}

}  // namespace flock::natnet
