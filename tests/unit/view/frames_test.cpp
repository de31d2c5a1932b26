// flock-view's frames (tools/view/.../frames.hpp): the page's frame and Foxglove's SceneUpdate.
// Expected values by hand: two vehicles 0.5 m apart, one flying north at 0.3 m/s.
#include "flock/view/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flock::view {
namespace {

Snapshot two_vehicles() {
  Snapshot s;
  s.stamp_ns = 1'700'000'000'123'000'000;
  s.t_s = 2.5;
  VehicleView leader;
  leader.id = 1;
  leader.leader = true;
  leader.mode = "FLOCKING";
  leader.reason = "none";
  VehicleView f;
  f.id = 2;
  f.mode = "HOLD";
  f.reason = "leader-lost";
  f.position_m = core::Vec3(0.3, 0.4, 0.0);  // 0.5 m from the leader
  f.velocity_mps = core::Vec3(0.0, 0.3, 0.0);
  f.neighbour_ids = {1};
  s.vehicles = {leader, f};
  s.metrics = metrics_of(s.vehicles, 0.12);
  return s;
}

TEST(ViewFrames, MetricsAreTheMonitorsOwn) {
  const Snapshot s = two_vehicles();
  ASSERT_TRUE(s.metrics.has_value());
  EXPECT_NEAR(s.metrics->d_min_m, 0.5, 1e-12);
  EXPECT_NEAR(s.metrics->d_max_m, 0.5, 1e-12);
  EXPECT_FALSE(s.metrics->unsafe);  // 0.5 m > 2·0.12 m
  EXPECT_FALSE(metrics_of({s.vehicles[0]}, 0.12).has_value());  // one vehicle: no pair
}

TEST(ViewFrames, FrameCarriesEveryVehicleAndNullForTheUnmeasured) {
  const auto j = frame_json(two_vehicles());
  EXPECT_EQ(j["type"], "frame");
  ASSERT_EQ(j["vehicles"].size(), 2u);
  EXPECT_EQ(j["vehicles"][1]["mode"], "HOLD");
  EXPECT_EQ(j["vehicles"][1]["neighbours"][0], 1);
  EXPECT_TRUE(j["vehicles"][1]["battery_pct"].is_null());  // no Tello bridge: not measured
  EXPECT_DOUBLE_EQ(j["metrics"]["d_min_m"].get<double>(), 0.5);
}

TEST(ViewFrames, SceneUpdateHasOneEntityPerVehicleWithItsArrowAlongTheVelocity) {
  const auto j = scene_update_json(two_vehicles());
  ASSERT_EQ(j["entities"].size(), 2u);
  const auto& e = j["entities"][1];
  EXPECT_EQ(e["id"], "vehicle-2");
  EXPECT_EQ(e["timestamp"]["sec"], 1'700'000'000);
  EXPECT_EQ(e["timestamp"]["nsec"], 123'000'000);
  ASSERT_EQ(e["arrows"].size(), 1u);  // the leader is still: no arrow for it
  EXPECT_TRUE(j["entities"][0]["arrows"].empty());
  // +x turned to +y: a quarter turn about z, (0, 0, sin 45°, cos 45°).
  const auto& q = e["arrows"][0]["pose"]["orientation"];
  EXPECT_NEAR(q["z"].get<double>(), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(q["w"].get<double>(), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(e["arrows"][0]["shaft_length"].get<double>(), 0.3, 1e-9);
  ASSERT_EQ(e["lines"].size(), 1u);  // its link to the leader
  EXPECT_EQ(e["lines"][0]["points"][1]["x"], 0);
  const Rgb hold = mode_colour("HOLD");
  EXPECT_DOUBLE_EQ(e["spheres"][0]["color"]["r"].get<double>(), hold.r);
}

}  // namespace
}  // namespace flock::view
