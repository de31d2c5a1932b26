#pragma once
// NatNet wire messages as plain structs (protocols.md section B). Units as on the wire: metres,
// Motive's frame (Y-up or Z-up), quaternions x, y, z, w. No conversion happens here.

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flock::natnet {

enum class MessageId : std::uint16_t {
  connect = 0,
  server_info = 1,
  request = 2,
  response = 3,
  request_model_def = 4,
  model_def = 5,
  request_frame_of_data = 6,
  frame_of_data = 7,
  message_string = 8,
  disconnect = 9,
  keep_alive = 10,
  disconnect_by_timeout = 11,
  echo_request = 12,
  echo_response = 13,
  discovery = 14,
  unrecognized_request = 100,
};

inline constexpr std::uint16_t kDefaultCommandPort = 1510;
inline constexpr std::uint16_t kDefaultDataPort = 1511;
inline constexpr std::string_view kDefaultMulticastGroup = "239.255.42.99";
inline constexpr std::size_t kReceiveBufferBytes = 64 * 1024;
inline constexpr std::size_t kHeaderBytes = 4;
inline constexpr std::size_t kFixedNameBytes = 256;

/// NatNet stream version (major.minor.build.revision); decides how FRAMEOFDATA parses.
struct Version {
  int major = 0;
  int minor = 0;
  int build = 0;
  int revision = 0;

  /// True when this version is at least major.minor.
  [[nodiscard]] constexpr bool at_least(int major_req, int minor_req) const {
    return major > major_req || (major == major_req && minor >= minor_req);
  }
  /// "4.1+" of the table: (major == 4 && minor >= 1) || major > 4.
  [[nodiscard]] constexpr bool has_section_sizes() const { return at_least(4, 1); }
  friend constexpr bool operator==(const Version&, const Version&) = default;
};

/// "3.0", "4.1" or "4.1.0.0" (major 2..9); for --natnet-version.
[[nodiscard]] std::expected<Version, std::string> parse_version(std::string_view text);

struct Vec3f {
  float x = 0.0F;
  float y = 0.0F;
  float z = 0.0F;
};

struct Quatf {
  float x = 0.0F;
  float y = 0.0F;
  float z = 0.0F;
  float w = 1.0F;
};

struct MessageHeader {
  std::uint16_t id = 0;
  std::uint16_t payload_bytes = 0;
};

struct ServerInfo {
  std::string app_name;
  std::array<std::uint8_t, 4> app_version{};
  Version natnet_version;
  /// The fields below exist from NatNet 3.0 (279-byte payload); a 264-byte payload lacks them.
  bool has_connection_info = false;
  std::uint64_t hires_clock_hz = 0;
  std::uint16_t data_port = 0;
  bool is_multicast = false;
  std::array<std::uint8_t, 4> multicast_group{};
};

struct MarkerSet {
  std::string name;
  std::vector<Vec3f> markers_m;
};

struct RigidBody {
  std::int32_t id = 0;
  Vec3f position_m;
  Quatf orientation;
  std::int32_t legacy_marker_count = 0;  ///< < 3.0 only: markers sent inside the record
  float mean_error_m = 0.0F;             ///< >= 2.0
  std::uint16_t params = 0;              ///< >= 2.6
  /// Bit 0x01 of params from 2.6 on. Before 2.6 the stream carries no flag and this stays true.
  bool tracking_valid = true;
};

struct Skeleton {
  std::int32_t id = 0;
  std::vector<RigidBody> rigid_bodies;
};

struct AssetRigidBody {
  std::int32_t id = 0;
  Vec3f position_m;
  Quatf orientation;
  float mean_error_m = 0.0F;
  std::uint16_t params = 0;
};

struct AssetMarker {
  std::int32_t id = 0;
  Vec3f position_m;
  float size_m = 0.0F;
  std::uint16_t params = 0;
  float residual_m = 0.0F;
};

struct Asset {
  std::int32_t id = 0;
  std::vector<AssetRigidBody> rigid_bodies;
  std::vector<AssetMarker> markers;
};

struct LabeledMarker {
  std::int32_t id = 0;  ///< high 16 bits: model id, low 16 bits: marker id
  Vec3f position_m;
  float size_m = 0.0F;
  std::uint16_t params = 0;  ///< >= 2.6
  float residual_m = 0.0F;   ///< >= 3.0

  [[nodiscard]] constexpr std::uint16_t model_id() const {
    return static_cast<std::uint16_t>(static_cast<std::uint32_t>(id) >> 16U);
  }
  [[nodiscard]] constexpr std::uint16_t marker_id() const {
    return static_cast<std::uint16_t>(static_cast<std::uint32_t>(id) & 0xFFFFU);
  }
};

/// Force plates and other analog devices share one shape: channels of float samples.
struct AnalogDevice {
  std::int32_t id = 0;
  std::vector<std::vector<float>> channels;
};

struct HiResStamps {
  std::uint64_t camera_mid_exposure_ticks = 0;
  std::uint64_t data_received_ticks = 0;
  std::uint64_t transmit_ticks = 0;
};

struct PrecisionTimestamp {
  std::uint32_t seconds = 0;
  std::uint32_t fraction = 0;
};

/// The declared byte size of each 4.1+ section, in payload order, as found on the wire.
struct SectionSizes {
  std::int32_t marker_sets = 0;
  std::int32_t other_markers = 0;
  std::int32_t rigid_bodies = 0;
  std::int32_t skeletons = 0;
  std::int32_t assets = 0;
  std::int32_t labeled_markers = 0;
  std::int32_t force_plates = 0;
  std::int32_t devices = 0;
};

struct FrameOfData {
  std::int32_t frame_number = 0;
  std::vector<MarkerSet> marker_sets;
  std::vector<Vec3f> other_markers_m;
  std::vector<RigidBody> rigid_bodies;
  std::vector<Skeleton> skeletons;
  std::vector<Asset> assets;
  std::vector<LabeledMarker> labeled_markers;
  std::vector<AnalogDevice> force_plates;
  std::vector<AnalogDevice> devices;
  std::optional<float> software_latency;  ///< < 3.0 only, as sent by the server
  std::uint32_t timecode = 0;
  std::uint32_t timecode_sub = 0;
  double timestamp_s = 0.0;
  std::optional<HiResStamps> hires_stamps;                ///< >= 3.0
  std::optional<PrecisionTimestamp> precision_timestamp;  ///< 4.1+
  std::optional<SectionSizes> section_sizes;              ///< 4.1+
  std::uint16_t params = 0;                               ///< >= 2.6

  [[nodiscard]] constexpr bool is_recording() const { return (params & 0x01U) != 0; }
  [[nodiscard]] constexpr bool tracked_models_changed() const { return (params & 0x02U) != 0; }
};

struct MarkerSetDescription {
  std::string name;
  std::vector<std::string> marker_names;
};

struct RigidBodyDescription {
  std::string name;
  std::int32_t id = 0;
  std::int32_t parent_id = -1;
  Vec3f offset_m;
  std::vector<Vec3f> marker_positions_m;  ///< >= 3.0
};

/// MODELDEF: only marker sets and rigid bodies are decoded. Decoding stops at the first other
/// description type; `stopped_at_type` then names it.
struct ModelDef {
  std::vector<MarkerSetDescription> marker_sets;
  std::vector<RigidBodyDescription> rigid_bodies;
  std::int32_t description_count = 0;
  std::optional<std::int32_t> stopped_at_type;
};

}  // namespace flock::natnet
