#pragma once
// What a participant knows of each remote participant it discovered, and when its own participant
// should be re-created to heal a secure handshake that never completes (docs/security.md,
// "Handshakes that stall"). Pure bookkeeping: no DDS types, the caller feeds it discovery and
// authentication events and asks tick() once a second.
//
// The rules, each side applying them alone:
// - a peer still not authorised `stall_after_s` after its discovery is stalled: reported once;
// - of a stalled pair, the side of the lower recovery rank re-creates its participant at once
//   (tools 0, vehicles 1, the pose and command sources 2), the greater GUID prefix on a tie; the
//   other side only after `lesser_factor` times as long, should the first one not have acted (a
//   pair can be stalled on one side alone);
// - recoveries are spaced by a backoff that doubles from stall_after_s up to max_backoff_s and
//   goes back to its start once every peer is authorised;
// - one remote process (bytes 0..5 of its GUID prefix: its process, or with security its
//   identity) causes at most max_recoveries_per_process of ours: a peer that never authenticates cannot keep a vehicle
//   re-creating forever.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace flock::dds {

/// A participant's GUID prefix. Bytes 0..5 name the process (vendor, host, pid), or with security
/// its identity: the DDS-Security spec derives them from the certificate's subject, and hashes the
/// rest, so a re-created secure participant keeps bytes 0..5 alone.
using GuidPrefix = std::array<std::uint8_t, 12>;

enum class PeerState { kDiscovered, kPending, kAuthorised, kRefused };
const char* to_string(PeerState s);

/// Recovery ranks announced in discovery (property "flock.recovery_rank"): who re-creates first.
enum class RecoveryRank : int { kTool = 0, kVehicle = 1, kSource = 2 };

struct PeerIdentity {
  GuidPrefix prefix{};
  std::string guid;      ///< text, for logs
  std::string name;      ///< the participant name it announces
  std::string subject;   ///< its certificate's subject, where its identity token says
  std::string locators;  ///< its metatraffic locators, for logs
  int rank = static_cast<int>(RecoveryRank::kVehicle);
};

struct PeerView {
  PeerIdentity id;
  PeerState state = PeerState::kDiscovered;
  double since_s = 0.0;  ///< seconds in this state
};

struct PeerHealthOptions {
  bool secure = false;
  double stall_after_s = 10.0;
  double lesser_factor = 2.5;
  double max_backoff_s = 60.0;
  int max_recoveries_per_process = 3;
};

class PeerHealth {
 public:
  explicit PeerHealth(PeerHealthOptions options = {}) : options_(options) {}
  void set_self(const GuidPrefix& prefix, int rank) {
    self_ = prefix;
    self_rank_ = rank;
  }
  const PeerHealthOptions& options() const { return options_; }

  void discovered(const PeerIdentity& peer, double now_s);
  void authorised(const GuidPrefix& peer, double now_s);
  void refused(const GuidPrefix& peer, double now_s);
  void removed(const GuidPrefix& peer);

  struct Tick {
    std::vector<PeerView> newly_stalled;  ///< to be reported once each
    std::optional<std::string> recover;   ///< set: re-create the participant now, for this reason
  };
  Tick tick(double now_s);
  /// The participant was re-created at now_s: every peer is forgotten (the new one discovers them
  /// again) and the next recovery waits for the backoff.
  void recovered(double now_s);

  std::vector<PeerView> peers(double now_s) const;
  int recoveries() const { return recoveries_; }
  int count(PeerState s) const;
  /// Whether this side of a stalled pair re-creates first.
  bool recovers_first(const PeerIdentity& peer) const;

 private:
  struct Entry {
    PeerIdentity id;
    PeerState state = PeerState::kDiscovered;
    double since_s = 0.0;
    bool reported = false;
  };
  static std::array<std::uint8_t, 6> process_of(const GuidPrefix& p);

  PeerHealthOptions options_;
  GuidPrefix self_{};
  int self_rank_ = static_cast<int>(RecoveryRank::kVehicle);
  std::map<GuidPrefix, Entry> peers_;
  std::map<std::array<std::uint8_t, 6>, int> recoveries_caused_;
  int recoveries_ = 0;
  int backoff_step_ = 0;
  double next_recovery_s_ = 0.0;
  std::optional<double> all_authorised_since_s_;
};

}  // namespace flock::dds
