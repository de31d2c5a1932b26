#pragma once
// Tello state string parser (protocols.md A, "State string"): `key:value;` pairs, SDK 1.3 keys,
// optionally preceded by the 2.0 mission-pad keys, ending in ";\r\n". Unknown keys are
// tolerated and counted; a malformed packet (a pair without ':', a bad number, a duplicate
// key, an out-of-range battery, a missing core key) is rejected with a reason. Values keep the
// drone's units; accessors convert where the unit is odd (dm/s, 0.001 g). No I/O.

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>

namespace flock::tello {

struct MissionPad {
  int id = -1;  ///< mid; -1 when no pad is seen
  int x_cm = 0;
  int y_cm = 0;
  int z_cm = 0;
  std::array<int, 3> pitch_roll_yaw_deg{};  ///< mpry
};

struct TelloState {
  int pitch_deg = 0;
  int roll_deg = 0;
  int yaw_deg = 0;
  std::optional<int> vgx_dm_s, vgy_dm_s, vgz_dm_s;
  std::optional<int> temp_low_c, temp_high_c;
  std::optional<int> tof_cm;
  int height_cm = 0;
  int battery_pct = 0;
  std::optional<double> baro_m;
  std::optional<int> motor_time_s;
  std::optional<double> agx_mg, agy_mg, agz_mg;  ///< 0.001 g
  std::optional<MissionPad> mission_pad;          ///< SDK 2.0 only
  std::size_t unknown_keys = 0;

  [[nodiscard]] double height_m() const { return height_cm / 100.0; }
};

enum class StateErrorReason : std::uint8_t {
  empty,
  too_long,
  malformed_pair,   ///< a segment without ':' or with an empty key
  bad_number,       ///< a known key whose value is not the expected number
  out_of_range,     ///< a known key outside its physical range (battery 0..100, angles ±360)
  duplicate_key,
  missing_key,      ///< one of pitch, roll, yaw, h, bat is absent
};
inline constexpr std::size_t kStateErrorReasonCount = 7;
inline constexpr std::size_t kMaxStateBytes = 1024;

[[nodiscard]] std::string_view to_string(StateErrorReason reason);

struct StateError {
  StateErrorReason reason = StateErrorReason::empty;
  std::string message;
};

[[nodiscard]] std::expected<TelloState, StateError> parse_state(std::string_view text);

struct StateStats {
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kStateErrorReasonCount> rejected_by_reason{};

  [[nodiscard]] std::uint64_t rejected(StateErrorReason reason) const {
    return rejected_by_reason[static_cast<std::size_t>(reason)];
  }
  [[nodiscard]] std::uint64_t rejected_total() const;
};

/// parse_state plus counting: malformed packets are counted by reason and dropped.
class StateDecoder {
 public:
  [[nodiscard]] std::optional<TelloState> decode(std::string_view text);
  [[nodiscard]] const StateStats& stats() const { return stats_; }
  [[nodiscard]] const std::optional<StateError>& last_error() const { return last_error_; }

 private:
  StateStats stats_;
  std::optional<StateError> last_error_;
};

}  // namespace flock::tello
