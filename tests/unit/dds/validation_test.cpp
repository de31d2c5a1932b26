// Sample validation at the DDS boundary: NaN/Inf, out-of-range values and bad ids are refused
// with the right reason; RejectLog counts every rejection.
#include "flock/common/dds/logging.hpp"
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
  RejectLog sut(make_logger("test"));
  for (int i = 0; i < 5; ++i) sut.reject("state", 3, {RejectReason::kNotFinite, "x"});
  sut.reject("state", 4, {RejectReason::kBadId, "y"});
  EXPECT_EQ(sut.total(), 6u);
  EXPECT_EQ(sut.count(RejectReason::kNotFinite), 5u);
  EXPECT_EQ(sut.count(RejectReason::kBadId), 1u);
}

}  // namespace
}  // namespace flock::dds
