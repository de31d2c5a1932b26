// PeerHealth (common/dds/peer_health.hpp): who is reported, who re-creates, the backoff and the
// per-process cap, from hand-made event sequences. Times are seconds on a made-up clock.
#include "flock/common/dds/peer_health.hpp"

#include <gtest/gtest.h>

namespace flock::dds {
namespace {

GuidPrefix prefix(std::uint8_t process, std::uint8_t participant) {
  GuidPrefix p{};
  p[0] = 0x01;
  p[1] = 0x0f;
  p[4] = process;      // the pid bytes (with security: the identity's)
  p[6] = participant;  // with security the rest is a hash, new for each participant
  p[8] = participant;
  return p;
}

PeerIdentity peer(std::uint8_t process, std::uint8_t participant, RecoveryRank rank = RecoveryRank::kVehicle) {
  PeerIdentity id;
  id.prefix = prefix(process, participant);
  id.guid = "peer-" + std::to_string(process) + "." + std::to_string(participant);
  id.name = "agent-" + std::to_string(process);
  id.rank = static_cast<int>(rank);
  return id;
}

PeerHealth secure_health(std::uint8_t self_process, RecoveryRank rank = RecoveryRank::kVehicle) {
  PeerHealth h(PeerHealthOptions{.secure = true, .stall_after_s = 10.0});
  h.set_self(prefix(self_process, 0), static_cast<int>(rank));
  return h;
}

TEST(PeerHealth, PlainPeersAreDiscoveredAndNeverStall) {
  PeerHealth h(PeerHealthOptions{.secure = false, .stall_after_s = 10.0});
  h.set_self(prefix(9, 0), 1);
  h.discovered(peer(1, 0), 0.0);
  const auto t = h.tick(100.0);
  EXPECT_TRUE(t.newly_stalled.empty());
  EXPECT_FALSE(t.recover);
  ASSERT_EQ(h.peers(100.0).size(), 1u);
  EXPECT_EQ(h.peers(100.0)[0].state, PeerState::kDiscovered);
}

TEST(PeerHealth, AuthorisedInTimeIsNeitherReportedNorHealed) {
  auto h = secure_health(9);
  h.discovered(peer(1, 0), 0.0);
  h.authorised(prefix(1, 0), 3.0);
  const auto t = h.tick(30.0);
  EXPECT_TRUE(t.newly_stalled.empty());
  EXPECT_FALSE(t.recover);
  EXPECT_EQ(h.count(PeerState::kAuthorised), 1);
}

TEST(PeerHealth, StalledPeerIsReportedOnceAtTheBound) {
  auto h = secure_health(1);  // the lesser side: reports at 10 s, heals only at 25 s
  h.discovered(peer(9, 0), 0.0);
  EXPECT_TRUE(h.tick(9.9).newly_stalled.empty());
  const auto t = h.tick(10.0);
  ASSERT_EQ(t.newly_stalled.size(), 1u);
  EXPECT_EQ(t.newly_stalled[0].id.guid, "peer-9.0");
  EXPECT_DOUBLE_EQ(t.newly_stalled[0].since_s, 10.0);
  EXPECT_TRUE(h.tick(11.0).newly_stalled.empty());
  const auto peers = h.peers(12.0);
  ASSERT_EQ(peers.size(), 1u);
  EXPECT_EQ(peers[0].state, PeerState::kPending);
  EXPECT_DOUBLE_EQ(peers[0].since_s, 12.0);
}

TEST(PeerHealth, GreaterPrefixOfEqualRankHealsAtTheBoundTheLesserAtTwoAndAHalfTimes) {
  auto greater = secure_health(9);
  auto lesser = secure_health(1);
  greater.discovered(peer(1, 0), 0.0);
  lesser.discovered(peer(9, 0), 0.0);
  EXPECT_TRUE(greater.tick(10.0).recover.has_value());
  EXPECT_FALSE(lesser.tick(10.0).recover.has_value());
  EXPECT_FALSE(lesser.tick(24.9).recover.has_value());
  EXPECT_TRUE(lesser.tick(25.0).recover.has_value());
}

TEST(PeerHealth, LowerRankHealsFirstWhateverThePrefixes) {
  auto tool = secure_health(1, RecoveryRank::kTool);
  tool.discovered(peer(9, 0, RecoveryRank::kVehicle), 0.0);
  EXPECT_TRUE(tool.recovers_first(peer(9, 0, RecoveryRank::kVehicle)));
  EXPECT_TRUE(tool.tick(10.0).recover.has_value());
  auto source = secure_health(9, RecoveryRank::kSource);
  source.discovered(peer(1, 0, RecoveryRank::kVehicle), 0.0);
  EXPECT_FALSE(source.recovers_first(peer(1, 0, RecoveryRank::kVehicle)));
  EXPECT_FALSE(source.tick(10.0).recover.has_value());
}

TEST(PeerHealth, RefusedPeersNeverTriggerARecovery) {
  auto h = secure_health(9);
  h.discovered(peer(1, 0), 0.0);
  h.refused(prefix(1, 0), 0.5);
  const auto t = h.tick(100.0);
  EXPECT_FALSE(t.recover);
  EXPECT_TRUE(t.newly_stalled.empty());
  EXPECT_EQ(h.count(PeerState::kRefused), 1);
}

TEST(PeerHealth, BackoffDoublesBetweenRecoveriesAndForgetsThePeers) {
  auto h = secure_health(9);
  h.discovered(peer(1, 0), 0.0);
  ASSERT_TRUE(h.tick(10.0).recover);
  h.recovered(10.0);  // backoff 10 s: next at 20 s
  EXPECT_TRUE(h.peers(10.0).empty());
  h.discovered(peer(2, 0), 10.5);
  EXPECT_FALSE(h.tick(20.4).recover);  // stalled only at 20.5
  ASSERT_TRUE(h.tick(20.5).recover);
  h.recovered(20.5);  // backoff 20 s: next at 40.5
  h.discovered(peer(3, 0), 21.0);
  EXPECT_FALSE(h.tick(40.0).recover);
  EXPECT_TRUE(h.tick(40.5).recover);
  EXPECT_EQ(h.recoveries(), 2);
}

TEST(PeerHealth, OneRemoteProcessCausesAtMostThreeRecoveries) {
  auto h = secure_health(9);
  double t = 0.0;
  for (int i = 0; i < 3; ++i) {
    h.discovered(peer(1, 0), t);  // the same remote participant each time: it never heals
    t += 100.0;
    ASSERT_TRUE(h.tick(t).recover) << "recovery " << i + 1;
    h.recovered(t);
  }
  h.discovered(peer(1, 0), t);
  EXPECT_FALSE(h.tick(t + 100.0).recover);
  EXPECT_EQ(h.peers(t + 100.0)[0].state, PeerState::kPending);  // still listed as pending
}

TEST(PeerHealth, ANewParticipantOfAProcessReplacesItsPendingOne) {
  auto h = secure_health(1);
  h.discovered(peer(9, 0), 0.0);
  h.discovered(peer(9, 1), 12.0);  // process 9 re-created its participant
  const auto peers = h.peers(13.0);
  ASSERT_EQ(peers.size(), 1u);
  EXPECT_EQ(peers[0].id.guid, "peer-9.1");
  EXPECT_FALSE(h.tick(25.0).recover);  // the new one's clock started at 12 s
}

TEST(PeerHealth, RemovedPeerIsForgotten) {
  auto h = secure_health(9);
  h.discovered(peer(1, 0), 0.0);
  h.removed(prefix(1, 0));
  EXPECT_TRUE(h.peers(1.0).empty());
  EXPECT_FALSE(h.tick(50.0).recover);
}

}  // namespace
}  // namespace flock::dds
