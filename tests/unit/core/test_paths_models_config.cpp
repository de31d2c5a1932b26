// Leader paths, vehicle models and the config/preset loader.
#include "flock/common/config.hpp"
#include "flock/core/leader_path.hpp"
#include "flock/sim/vehicle_model.hpp"
#include "../scratch_dir.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace flock {
namespace {

using core::Vec3;
constexpr double kPi = std::numbers::pi;

TEST(LeaderPath, SCurveHoldsThenTurnsTwice) {
  // hold 8 s, 0.2 m/s, leg 3 m, radius 1.5 m, heading +x from the origin.
  core::PathParams p;
  p.hold_s = 8;
  p.speed_mps = 0.2;
  p.s_leg_m = 3;
  p.s_radius_m = 1.5;
  const auto sut = core::make_path(p).value();
  EXPECT_EQ(sut->at(4).position_m, Vec3::Zero());
  EXPECT_EQ(sut->at(4).velocity_mps, Vec3::Zero());
  const double leg_s = 3 / 0.2, half_turn_s = kPi * 1.5 / 0.2;
  auto end_of_leg = sut->at(8 + leg_s);
  EXPECT_NEAR(end_of_leg.position_m.x(), 3, 1e-9);
  EXPECT_NEAR(end_of_leg.velocity_mps.x(), 0.2, 1e-9);
  auto after_first_turn = sut->at(8 + leg_s + half_turn_s);  // CCW half-turn: (3, 3), heading −x
  EXPECT_NEAR(after_first_turn.position_m.x(), 3, 1e-9);
  EXPECT_NEAR(after_first_turn.position_m.y(), 3, 1e-9);
  EXPECT_NEAR(after_first_turn.velocity_mps.x(), -0.2, 1e-9);
  auto after_second_turn = sut->at(8 + leg_s + 2 * half_turn_s);  // CW half-turn: (3, 6), heading +x
  EXPECT_NEAR(after_second_turn.position_m.y(), 6, 1e-9);
  EXPECT_NEAR(after_second_turn.velocity_mps.x(), 0.2, 1e-9);
  auto quarter = sut->at(8 + leg_s + half_turn_s / 2);  // top of the first turn: (4.5, 1.5)
  EXPECT_NEAR(quarter.position_m.x(), 4.5, 1e-9);
  EXPECT_NEAR(quarter.position_m.y(), 1.5, 1e-9);
}

TEST(LeaderPath, CircleAndLineAndWaypoints) {
  core::PathParams c;
  c.kind = "circle";
  c.hold_s = 0;
  c.circle_radius_m = 2;
  c.speed_mps = 0.5;
  const auto circle = core::make_path(c).value();
  const double lap_s = 2 * kPi * 2 / 0.5;
  EXPECT_NEAR(circle->at(lap_s / 2).position_m.y(), 4.0, 1e-9);  // opposite side of the circle
  EXPECT_NEAR(circle->at(lap_s).position_m.norm(), 0.0, 1e-9);
  core::PathParams l;
  l.kind = "line";
  l.hold_s = 1;
  l.heading_rad = kPi / 2;
  EXPECT_NEAR(core::make_path(l).value()->at(11).position_m.y(), 2.0, 1e-9);
  core::PathParams w;
  w.kind = "waypoints";
  w.hold_s = 0;
  w.speed_mps = 1;
  w.waypoints_m = {Vec3(3, 0, 0), Vec3(3, 4, 0)};
  const auto wp = core::make_path(w).value();
  EXPECT_NEAR(wp->at(5).position_m.y(), 2.0, 1e-9);
  EXPECT_EQ(wp->at(100).position_m, Vec3(3, 4, 0));
  EXPECT_EQ(wp->at(100).velocity_mps, Vec3::Zero());
  w.kind = "spiral";
  EXPECT_NE(core::make_path(w).error().find("spiral"), std::string::npos);
}

TEST(Waypoints, ParsesAndNamesTheBadLine) {
  const auto ok = core::parse_waypoints("# x y z\n0 0\n1.5 2 1 # comment\n\n");
  ASSERT_TRUE(ok.has_value());
  ASSERT_EQ(ok->size(), 2u);
  EXPECT_EQ((*ok)[1], Vec3(1.5, 2, 1));
  const auto bad = core::parse_waypoints("0 0\n1 abc\n");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().find("line 2"), std::string::npos);
  EXPECT_FALSE(core::parse_waypoints("1\n").has_value());
  EXPECT_FALSE(core::parse_waypoints("# nothing\n").has_value());
}

TEST(LeaderTracking, CommandIsFeedForwardPlusPullCutToVmaxAndInputInvertsTheCommandLaw) {
  // ref (0.5, 0) m at 0.1 m/s along x, leader at (0.45, 0) moving 0.05 m/s, gain 1 /s:
  // v* = 0.1 + 1·0.05 = 0.15 m/s (below v_max 0.35); u = (0.15 − 0.05)/lead.
  const core::PathSample ref{Vec3(0.5, 0, 0), Vec3(0.1, 0, 0)};
  const auto tello = core::track_leader_path(ref, Vec3(0.45, 0, 0), Vec3(0.05, 0, 0), 1.0, 0.35, 0.35);
  EXPECT_NEAR(tello.velocity_cmd_mps.x(), 0.15, 1e-12);
  EXPECT_NEAR(tello.input_mps2.x(), 0.10 / 0.35, 1e-12);  // 0.2857 m/s², the lead of the experiment preset
  const auto paper = core::track_leader_path(ref, Vec3(0.45, 0, 0), Vec3(0.05, 0, 0), 1.0, 0.35, 0.05);
  EXPECT_NEAR(paper.input_mps2.x(), 0.10 / 0.05, 1e-12);  // 2 m/s²: lead = Δt, the paper's law
  // 2 m behind: v* = 0.1 + 2 = 2.1 m/s, cut to 0.35 m/s; u = (0.35 − 0)/0.35 = 1 m/s².
  const auto far = core::track_leader_path(ref, Vec3(-1.5, 0, 0), Vec3::Zero(), 1.0, 0.35, 0.35);
  EXPECT_NEAR(far.velocity_cmd_mps.norm(), 0.35, 1e-12);
  EXPECT_NEAR(far.input_mps2.x(), 1.0, 1e-12);
  EXPECT_EQ(core::track_leader_path(ref, Vec3::Zero(), Vec3::Zero(), 1.0, 0.35, 0.0).input_mps2, Vec3::Zero());
}

TEST(VehicleModel, IdealReachesTheCommandInOneStep) {
  auto sut = sim::make_vehicle_model({}, 1).value();
  sut->reset(Vec3::Zero(), Vec3::Zero());
  sut->set_velocity_command(Vec3(1, 0, 0), 0);
  sut->advance(0, 0.1);
  EXPECT_NEAR(sut->velocity_mps().x(), 1.0, 1e-12);
  EXPECT_NEAR(sut->position_m().x(), 0.05, 1e-12);  // ½·(1/0.1)·0.1²
  EXPECT_NEAR(sut->acceleration_mps2().x(), 10.0, 1e-12);
}

TEST(VehicleModel, TelloLagsBehindADelay) {
  // τ = 0.3 s, delay 0.2 s, step to 1 m/s at t = 0. At t = 1: v = 1 − e^(−0.8/0.3) = 0.930517,
  // x = 0.8 − 0.3·(1 − e^(−0.8/0.3)) = 0.520845.
  sim::VehicleModelParams p;
  p.kind = "tello";
  p.time_constant_s = 0.3;
  p.delay_s = 0.2;
  auto sut = sim::make_vehicle_model(p, 1).value();
  sut->reset(Vec3::Zero(), Vec3::Zero());
  sut->set_velocity_command(Vec3(1, 0, 0), 0);
  for (int k = 0; k < 20; ++k) sut->advance(k * 0.05, 0.05);
  EXPECT_NEAR(sut->velocity_mps().x(), 0.9305165488, 1e-9);
  EXPECT_NEAR(sut->position_m().x(), 0.5208450354, 1e-9);
  p.time_constant_s = 0;
  EXPECT_EQ(sim::make_vehicle_model(p, 1).error().field, "time_constant_s");
}

TEST(Config, PresetValuePrintsWhatTheFileSetsAndTheDefaultsOtherwise) {
  // config/presets/experiment.conf sets these; heading_deg and land_after_s it leaves at the
  // defaults (0 degrees; 0.5 s, as its [failsafe] section also writes it).
  const auto p = config::load_preset("experiment");
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_EQ(config::preset_value(*p, "mrf.attraction_gain").value(), "160");
  EXPECT_EQ(config::preset_value(*p, "mrf.neighbour_rule").value(), "leader-within-k");
  EXPECT_EQ(config::preset_value(*p, "vehicle.time_constant_s").value(), "0.35");
  EXPECT_EQ(config::preset_value(*p, "failsafe.pose_timeout_s").value(), "0.1");
  EXPECT_EQ(config::preset_value(*p, "failsafe.land_after_s").value(), "0.5");
  EXPECT_EQ(config::preset_value(*p, "path.heading_deg").value(), "0");
  const auto bad = config::preset_value(*p, "failsafe.pose_timeout");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("unknown key 'failsafe.pose_timeout'"), std::string::npos);
}

TEST(Config, ParsesSectionsAndRejectsMalformedText) {
  const auto ok = config::parse_config_text("# c\n[mrf]\nhorizon_s = 0.5 # tuned\n[path]\nkind = \"line\"\n");
  ASSERT_TRUE(ok.has_value());
  EXPECT_EQ(ok->at("mrf.horizon_s").value, "0.5");
  EXPECT_EQ(ok->at("mrf.horizon_s").line, 3);
  EXPECT_EQ(ok->at("path.kind").value, "line");
  for (const char* bad : {"[mrf\nx = 1\n", "[mrf]\nno equals sign\n", "[mrf]\nx = 1\nx = 2\n", "[mrf]\n = 3\n",
                          "[mrf]\nx =\n"}) {
    const auto r = config::parse_config_text(bad, "f.conf");
    ASSERT_FALSE(r.has_value()) << bad;
    EXPECT_EQ(r.error().message.rfind("f.conf:", 0), 0u) << r.error().message;
  }
}

TEST(Config, PresetErrorsNameTheKeyLineAndValue) {
  auto table = config::parse_config_text("[mrf]\nhorizon_s = 0.5\nbogus_key = 1\n", "p.conf").value();
  auto r = config::preset_from_table(table, "p", "p.conf");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("p.conf:3"), std::string::npos);
  EXPECT_NE(r.error().message.find("mrf.bogus_key"), std::string::npos);
  table = config::parse_config_text("[mrf]\nhorizon_s = fast\n", "p.conf").value();
  r = config::preset_from_table(table, "p", "p.conf");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("'fast'"), std::string::npos);
  table = config::parse_config_text("[mrf]\nsmoothing = 2\n", "p.conf").value();
  r = config::preset_from_table(table, "p", "p.conf");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("mrf.smoothing"), std::string::npos);
  EXPECT_NE(r.error().message.find("p.conf:2"), std::string::npos);
}

TEST(Config, RealKeysRefuseInfinityNanAndTrailingGarbageNamingTheValue) {
  for (const char* text : {"[scenario]\nduration_s = inf\n", "[scenario]\ninit_box_m = +inf\n",
                           "[scenario]\nduration_s = -inf\n", "[path]\nhold_s = nan\n",
                           "[scenario]\nduration_s = 120s\n", "[mrf]\nmax_iterations = 30x\n"}) {
    const auto table = config::parse_config_text(text, "p.conf").value();
    const auto sut = config::preset_from_table(table, "p", "p.conf");
    ASSERT_FALSE(sut.has_value()) << text;
    EXPECT_NE(sut.error().message.find("p.conf:2: bad value for '"), std::string::npos) << sut.error().message;
  }
  const auto table = config::parse_config_text("[scenario]\nduration_s = inf\n", "p.conf").value();
  EXPECT_NE(config::preset_from_table(table, "p", "p.conf").error().message.find("'inf' is not a finite number"),
            std::string::npos);
}

TEST(Config, DdsCellKeysDefaultOnAndRefuseBadValuesNamingKeyAndValue) {
  const auto p = config::load_preset("paper-tuned");
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_EQ(config::preset_value(*p, "dds.cell_size_m").value(), "10");
  EXPECT_EQ(config::preset_value(*p, "dds.cell_hysteresis_m").value(), "0.25");
  config::ConfigTable off;
  ASSERT_TRUE(config::add_override(off, "dds.cell_size_m=0"));
  const auto q = config::load_preset("paper-tuned", "", off);
  ASSERT_TRUE(q.has_value()) << q.error().message;  // off with the default hysteresis is no error
  EXPECT_FALSE(q->cells.enabled());
  for (const char* text : {"[dds]\ncell_size_m = -2\n", "[dds]\ncell_size_m = 2\ncell_hysteresis_m = 0.75\n"}) {
    const auto table = config::parse_config_text(text, "p.conf").value();
    const auto sut = config::preset_from_table(table, "p", "p.conf");
    ASSERT_FALSE(sut.has_value()) << text;
    EXPECT_NE(sut.error().message.find("p.conf:"), std::string::npos) << sut.error().message;
    EXPECT_NE(sut.error().message.find("dds.cell_"), std::string::npos) << sut.error().message;
  }
  const auto table = config::parse_config_text("[dds]\ncell_size_m = 2\ncell_hysteresis_m = 0.75\n", "p.conf").value();
  const auto msg = config::preset_from_table(table, "p", "p.conf").error().message;
  EXPECT_NE(msg.find("p.conf:3: dds.cell_hysteresis_m = 0.75"), std::string::npos) << msg;
}

TEST(Config, AltitudeMustBeAboveTheFloorAndBelowTenMetres) {
  for (const char* bad : {"-1", "0", "0.1", "10.5", "1000"}) {
    const auto table = config::parse_config_text(std::string("[scenario]\naltitude_m = ") + bad + "\n", "p.conf").value();
    const auto sut = config::preset_from_table(table, "p", "p.conf");
    ASSERT_FALSE(sut.has_value()) << bad;
    EXPECT_NE(sut.error().message.find("p.conf:2: scenario.altitude_m"), std::string::npos) << sut.error().message;
  }
  for (const char* good : {"0.2", "1.5", "10"}) {
    const auto table = config::parse_config_text(std::string("[scenario]\naltitude_m = ") + good + "\n", "p.conf").value();
    EXPECT_TRUE(config::preset_from_table(table, "p", "p.conf").has_value()) << good;
  }
}

TEST(Config, WaypointFileLargerThanOneMebibyteIsRefused) {
  const test::ScratchDir scratch("wp");
  const auto& dir = scratch.path();
  {
    std::ofstream big(dir / "big.txt");
    for (int i = 0; i < 120000; ++i) big << "0.0 0.0 # padding\n";  // 2.1 MB of valid lines
  }
  const std::string text = "[path]\nkind = waypoints\nwaypoints_file = " + (dir / "big.txt").string() + "\n";
  const auto table = config::parse_config_text(text, (dir / "p.conf").string()).value();
  const auto sut = config::preset_from_table(table, "p", (dir / "p.conf").string());
  ASSERT_FALSE(sut.has_value());
  EXPECT_NE(sut.error().message.find("is larger than 1048576 bytes"), std::string::npos) << sut.error().message;
}

TEST(Config, ShippedPresetsLoadWithTheirDocumentedValues) {
  const auto literal = config::load_preset("paper-literal", "paper-sim").value();
  EXPECT_DOUBLE_EQ(literal.mrf.horizon_s, 0.15);
  EXPECT_DOUBLE_EQ(literal.mrf.repulsion_range_m, 0.2);
  EXPECT_EQ(literal.scenario.vehicles, 7);
  const auto tuned = config::load_preset("paper-tuned", "paper-sim").value();
  EXPECT_DOUBLE_EQ(tuned.mrf.horizon_s, 0.6);
  const auto unknown = config::load_preset("no-such-preset");
  ASSERT_FALSE(unknown.has_value());
  EXPECT_NE(unknown.error().message.find("paper-tuned"), std::string::npos);  // lists the known ones
  config::ConfigTable overrides;
  ASSERT_TRUE(config::add_override(overrides, "mrf.k_neighbours=2").has_value());
  EXPECT_FALSE(config::add_override(overrides, "k_neighbours").has_value());
  EXPECT_EQ(config::load_preset("paper-tuned", "", overrides).value().mrf.k_neighbours, 2);
}

TEST(Config, NeighbourRuleIsOneOfTwoNamesAndABadOneIsNamed) {
  EXPECT_FALSE(config::load_preset("paper-tuned").value().mrf.leader_within_k);  // the spec's rule
  config::ConfigTable within;
  ASSERT_TRUE(config::add_override(within, "mrf.neighbour_rule=leader-within-k").has_value());
  EXPECT_TRUE(config::load_preset("paper-tuned", "", within).value().mrf.leader_within_k);
  config::ConfigTable bad;
  ASSERT_TRUE(config::add_override(bad, "mrf.neighbour_rule=nearest").has_value());
  const auto refused = config::load_preset("paper-tuned", "", bad);
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().message.find("'nearest'"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("neighbour_rule"), std::string::npos) << refused.error().message;
}

}  // namespace
}  // namespace flock
