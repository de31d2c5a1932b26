// Sample validation at the DDS boundary: NaN/Inf, out-of-range values and bad ids are refused
// with the right reason; RejectLog counts every rejection.
#include "flock/common/app/logging.hpp"
#include "flock/common/dds/validation.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace flock::dds {
namespace {

msg::Vector3 v3(double x, double y, double z) {
  msg::Vector3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

msg::UavState good_state() {
  msg::UavState s;
  s.id(3);
  s.position_enu_m(v3(1, 2, 1));
  s.velocity_enu_mps(v3(0.2, 0, 0));
  return s;
}

TEST(Validation, GoodStatePasses) { EXPECT_FALSE(validate(good_state(), ValidationLimits{}).has_value()); }

TEST(Validation, NonFiniteRejected) {
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    auto s = good_state();
    s.velocity_enu_mps(v3(bad, 0, 0));
    auto r = validate(s, ValidationLimits{});
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->reason, RejectReason::kNotFinite);
  }
}

TEST(Validation, OutOfRangeRejected) {
  auto s = good_state();
  s.position_enu_m(v3(1e6, 0, 0));
  auto r = validate(s, ValidationLimits{});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, RejectReason::kOutOfRange);
}

TEST(Validation, IdZeroAndAboveMaxRejected) {
  for (std::uint32_t id : {0u, 255u, 9999u}) {
    msg::MocapPose p;
    p.id(id);
    p.orientation().w(1.0);
    auto r = validate(p, ValidationLimits{});
    ASSERT_TRUE(r.has_value()) << id;
    EXPECT_EQ(r->reason, RejectReason::kBadId);
  }
}

TEST(Validation, MissionTargetZeroMeansAll) {
  msg::MissionCommand m;
  m.target_id(0);
  m.kind(msg::MISSION_EMERGENCY_STOP);
  EXPECT_FALSE(validate(m, ValidationLimits{}).has_value());
}

TEST(Validation, RejectLogCountsEveryRejection) {
  RejectLog sut(app::make_logger("test"));
  for (int i = 0; i < 5; ++i) sut.reject("state", 3, {RejectReason::kNotFinite, "x"});
  sut.reject("state", 4, {RejectReason::kBadId, "y"});
  EXPECT_EQ(sut.total(), 6u);
  EXPECT_EQ(sut.count(RejectReason::kNotFinite), 5u);
  EXPECT_EQ(sut.count(RejectReason::kBadId), 1u);
}

}  // namespace
}  // namespace flock::dds

namespace flock::dds {
namespace {

// Issue 9, item 6: every enum is range-checked (a velocity command of unknown mode is not flown)
// and stamps more than max_future_stamp_s ahead are refused.
constexpr std::int64_t kNowNs = 1'800'000'000'000'000'000;

msg::VelocityCommand good_command() {
  msg::VelocityCommand c;
  c.id(2);
  c.stamp_ns(kNowNs);
  c.mode(msg::MODE_FLOCKING);
  return c;
}

TEST(Validation, VelocityCommandOfUnknownModeRejected) {
  auto c = good_command();
  EXPECT_FALSE(validate(c, ValidationLimits{}, kNowNs).has_value());
  c.mode(static_cast<msg::Mode>(17));
  auto r = validate(c, ValidationLimits{}, kNowNs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, RejectReason::kOutOfRange);
  EXPECT_NE(r->detail.find("17"), std::string::npos) << r->detail;
}

TEST(Validation, StateOfUnknownReasonOrRoleRejected) {
  msg::UavState s;
  s.id(3);
  s.stamp_ns(kNowNs);
  s.reason(static_cast<msg::Reason>(9));
  EXPECT_TRUE(validate(s, ValidationLimits{}, kNowNs).has_value());
  s.reason(msg::REASON_NONE);
  s.role(static_cast<msg::Role>(2));
  EXPECT_TRUE(validate(s, ValidationLimits{}, kNowNs).has_value());
}

TEST(Validation, StateWithMoreNeighboursThanTheIdlBoundRejected) {
  // idl/flock_msgs.idl: sequence<unsigned long, 32> neighbour_ids; fastcdr 1 does not enforce it.
  auto s = good_state();
  s.neighbour_ids(std::vector<std::uint32_t>(32, 2));
  EXPECT_FALSE(validate(s, ValidationLimits{}, kNowNs).has_value());
  s.neighbour_ids(std::vector<std::uint32_t>(33, 2));
  const auto r = validate(s, ValidationLimits{}, kNowNs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, RejectReason::kOutOfRange);
}

TEST(Validation, StampsAtTheEndsOfInt64DoNotOverflow) {
  // An outside stamp of INT64_MIN or INT64_MAX (fuzz_cdr found the overflow of stamp - now).
  auto c = good_command();
  c.stamp_ns(std::numeric_limits<std::int64_t>::min());
  EXPECT_FALSE(validate(c, ValidationLimits{}, kNowNs).has_value());  // far in the past: not refused here
  c.stamp_ns(std::numeric_limits<std::int64_t>::max());
  EXPECT_TRUE(validate(c, ValidationLimits{}, kNowNs).has_value());  // far in the future: refused
}

TEST(Validation, FutureStampsRejected) {
  ValidationLimits l;
  l.max_future_stamp_s = 1.0;
  auto c = good_command();
  c.stamp_ns(kNowNs + 900'000'000);  // 0.9 s ahead: another host's clock, tolerated
  EXPECT_FALSE(validate(c, l, kNowNs).has_value());
  c.stamp_ns(kNowNs + 60'000'000'000);  // 60 s ahead
  ASSERT_TRUE(validate(c, l, kNowNs).has_value());
  msg::MocapPose p;
  p.id(2);
  p.orientation().w(1.0);
  p.stamp_ns(kNowNs + 60'000'000'000);
  EXPECT_TRUE(validate(p, l, kNowNs).has_value());
  p.stamp_ns(kNowNs - 60'000'000'000);  // old is not refused here (freshness is the failsafes' job)
  EXPECT_FALSE(validate(p, l, kNowNs).has_value());
}

}  // namespace
}  // namespace flock::dds
