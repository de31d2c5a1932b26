// Tello state strings: the two real samples of protocols.md, tolerance of unknown keys, and
// malformed packets counted and dropped.

#include "flock/tello/drone_map.hpp"
#include "flock/tello/state.hpp"

#include <gtest/gtest.h>

namespace flock::tello {
namespace {

constexpr std::string_view kSdk13 =
    "pitch:1;roll:5;yaw:0;vgx:0;vgy:0;vgz:0;templ:43;temph:46;tof:10;h:0;bat:83;baro:150.12;time:0;"
    "agx:15.00;agy:-97.00;agz:-988.00;\r\n";
constexpr std::string_view kSdk20 =
    "mid:-1;x:0;y:0;z:0;mpry:0,0,0;pitch:3;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;templ:60;temph:63;tof:10;h:0;"
    "bat:87;baro:-41.28;time:0;agx:-2.00;agy:2.00;agz:-1004.00;\r\n";

TEST(TelloState, Sdk13SampleParsesEveryKey) {
  const auto sut = parse_state(kSdk13);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_EQ(sut->pitch_deg, 1);
  EXPECT_EQ(sut->roll_deg, 5);
  EXPECT_EQ(sut->yaw_deg, 0);
  EXPECT_EQ(sut->vgx_dm_s, 0);
  EXPECT_EQ(sut->temp_low_c, 43);
  EXPECT_EQ(sut->temp_high_c, 46);
  EXPECT_EQ(sut->tof_cm, 10);
  EXPECT_EQ(sut->height_cm, 0);
  EXPECT_EQ(sut->battery_pct, 83);
  EXPECT_DOUBLE_EQ(*sut->baro_m, 150.12);
  EXPECT_EQ(sut->motor_time_s, 0);
  EXPECT_DOUBLE_EQ(*sut->agx_mg, 15.0);
  EXPECT_DOUBLE_EQ(*sut->agy_mg, -97.0);
  EXPECT_DOUBLE_EQ(*sut->agz_mg, -988.0);
  EXPECT_FALSE(sut->mission_pad.has_value());
  EXPECT_EQ(sut->unknown_keys, 0U);
}

TEST(TelloState, Sdk20SampleHasTheMissionPadKeys) {
  const auto sut = parse_state(kSdk20);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  ASSERT_TRUE(sut->mission_pad.has_value());
  EXPECT_EQ(sut->mission_pad->id, -1);
  EXPECT_EQ(sut->mission_pad->pitch_roll_yaw_deg, (std::array<int, 3>{0, 0, 0}));
  EXPECT_EQ(sut->pitch_deg, 3);
  EXPECT_EQ(sut->battery_pct, 87);
  EXPECT_DOUBLE_EQ(*sut->baro_m, -41.28);
  EXPECT_DOUBLE_EQ(*sut->agz_mg, -1004.0);
}

TEST(TelloState, UnknownKeysAreToleratedAndCounted) {
  const auto sut = parse_state("pitch:0;roll:0;yaw:-90;h:120;bat:50;newkey:7;other:x,y;\r\n");

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_EQ(sut->unknown_keys, 2U);
  EXPECT_EQ(sut->yaw_deg, -90);
  EXPECT_DOUBLE_EQ(sut->height_m(), 1.2);
}

TEST(TelloState, MissingTerminatorIsAccepted) {
  EXPECT_TRUE(parse_state("pitch:0;roll:0;yaw:0;h:0;bat:1").has_value());
}

struct MalformedCase {
  const char* name;
  const char* text;
  StateErrorReason reason;
};

void PrintTo(const MalformedCase& c, std::ostream* os) { *os << c.name; }

class TelloStateMalformed : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(TelloStateMalformed, IsRejectedWithItsReason) {
  const auto sut = parse_state(GetParam().text);

  ASSERT_FALSE(sut.has_value()) << GetParam().text;
  EXPECT_EQ(sut.error().reason, GetParam().reason) << sut.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TelloStateMalformed,
    ::testing::Values(
        MalformedCase{"Empty", "", StateErrorReason::empty},
        MalformedCase{"OnlySeparators", ";;\r\n", StateErrorReason::empty},
        MalformedCase{"PairWithoutColon", "pitch:1;roll;yaw:0;h:0;bat:5;", StateErrorReason::malformed_pair},
        MalformedCase{"EmptyKey", ":1;pitch:1;roll:0;yaw:0;h:0;bat:5;", StateErrorReason::malformed_pair},
        MalformedCase{"WordForInteger", "pitch:one;roll:0;yaw:0;h:0;bat:5;", StateErrorReason::bad_number},
        MalformedCase{"TwoDecimalPoints", "pitch:1;roll:0;yaw:0;h:0;bat:5;baro:1.2.3;", StateErrorReason::bad_number},
        MalformedCase{"NanBaro", "pitch:1;roll:0;yaw:0;h:0;bat:5;baro:nan;", StateErrorReason::bad_number},
        MalformedCase{"EmptyValue", "pitch:1;roll:0;yaw:0;h:0;bat:;", StateErrorReason::bad_number},
        MalformedCase{"BatteryOver100", "pitch:1;roll:0;yaw:0;h:0;bat:101;", StateErrorReason::out_of_range},
        MalformedCase{"YawOver360", "pitch:1;roll:0;yaw:999;h:0;bat:5;", StateErrorReason::out_of_range},
        MalformedCase{"DuplicateKey", "pitch:1;pitch:2;roll:0;yaw:0;h:0;bat:5;", StateErrorReason::duplicate_key},
        MalformedCase{"MissingBattery", "pitch:1;roll:0;yaw:0;h:0;", StateErrorReason::missing_key},
        MalformedCase{"MpryTwoValues", "mpry:1,2;pitch:1;roll:0;yaw:0;h:0;bat:5;", StateErrorReason::bad_number},
        MalformedCase{"MpryFourValues", "mpry:1,2,3,4;pitch:1;roll:0;yaw:0;h:0;bat:5;", StateErrorReason::bad_number}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) { return std::string(info.param.name); });

TEST(TelloState, OverlongPacketIsRejected) {
  const std::string text = std::string(kSdk13) + std::string(kMaxStateBytes, 'x');

  const auto sut = parse_state(text);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, StateErrorReason::too_long);
}

TEST(TelloState, DecoderCountsMalformedAndDropsThem) {
  StateDecoder sut;

  const auto good = sut.decode(kSdk13);
  const auto bad = sut.decode("pitch:x;");
  const auto missing = sut.decode("bat:1;");
  const auto again = sut.decode(kSdk20);

  EXPECT_TRUE(good.has_value());
  EXPECT_FALSE(bad.has_value());
  EXPECT_FALSE(missing.has_value());
  EXPECT_TRUE(again.has_value());
  EXPECT_EQ(sut.stats().accepted, 2U);
  EXPECT_EQ(sut.stats().rejected(StateErrorReason::bad_number), 1U);
  EXPECT_EQ(sut.stats().rejected(StateErrorReason::missing_key), 1U);
  EXPECT_EQ(sut.stats().rejected_total(), 2U);
}

TEST(TelloDroneMap, ParsesVehicleEqualsAddressWithOptionalPort) {
  const auto plain = parse_drone_mapping("2=192.168.10.1");
  const auto with_port = parse_drone_mapping("3=127.0.0.3:9000");

  ASSERT_TRUE(plain.has_value());
  EXPECT_EQ(plain->vehicle_id, 2);
  EXPECT_EQ(plain->ip, "192.168.10.1");
  EXPECT_FALSE(plain->port.has_value());
  ASSERT_TRUE(with_port.has_value());
  EXPECT_EQ(with_port->port, 9000);
  for (const char* bad : {"2", "=1.2.3.4", "0=1.2.3.4", "2=1.2.3", "2=1.2.3.256", "2=a.b.c.d", "2=1.2.3.4:0",
                          "2=1.2.3.4:70000"}) {
    EXPECT_FALSE(parse_drone_mapping(bad).has_value()) << bad;
  }
}

TEST(TelloDroneMap, VehicleIdsStopAt254LikeDdsIds) {
  EXPECT_TRUE(parse_drone_mapping("254=192.168.10.1").has_value());
  for (const char* bad : {"255=192.168.10.1", "65535=192.168.10.1", "2x=192.168.10.1", "2=192.168.10.1:80x"}) {
    const auto sut = parse_drone_mapping(bad);
    ASSERT_FALSE(sut.has_value()) << bad;
    EXPECT_NE(sut.error().find(bad), std::string::npos) << sut.error();
  }
  EXPECT_NE(parse_drone_mapping("255=1.2.3.4").error().find("vehicle id '255' must be in 1..254"), std::string::npos);
}

}  // namespace
}  // namespace flock::tello
