// The one strict number parser of user input (flock::parse).
#include "flock/common/number_parse.hpp"

#include <gtest/gtest.h>

namespace flock::parse {
namespace {

TEST(NumberParse, FiniteDoubleTakesWholeDecimalNumbersOnly) {
  EXPECT_DOUBLE_EQ(finite_double("1.5", "x").value(), 1.5);
  EXPECT_DOUBLE_EQ(finite_double("-2", "x").value(), -2.0);
  EXPECT_DOUBLE_EQ(finite_double("3e-2", "x").value(), 0.03);
  for (const char* bad : {"", "nan", "NaN", "inf", "-inf", "infinity", "1.5x", " 1", "1 ", "0x10", "1e400", "+"}) {
    const auto sut = finite_double(bad, "--flag");
    ASSERT_FALSE(sut.has_value()) << bad;
    EXPECT_EQ(sut.error(), "--flag '" + std::string(bad) + "' is not a finite number");
  }
}

TEST(NumberParse, RangesAreInclusiveAndNamedInTheError) {
  EXPECT_DOUBLE_EQ(double_in("0", "t", 0.0, 1.0).value(), 0.0);
  EXPECT_DOUBLE_EQ(double_in("1", "t", 0.0, 1.0).value(), 1.0);
  EXPECT_EQ(double_in("-0.5", "t", 0.0, 1.0).error(), "t '-0.5' must be in 0..1");
  EXPECT_EQ(integer_in("7", "n", 1, 7).value(), 7);
  EXPECT_EQ(integer_in("8", "n", 1, 7).error(), "n '8' must be in 1..7");
  for (const char* bad : {"", "3.0", "+3", "3x", " 3", "99999999999999999999"})
    EXPECT_EQ(integer_in(bad, "n", 1, 7).error(), "n '" + std::string(bad) + "' is not an integer") << bad;
}

TEST(NumberParse, VehicleIdsAreOneTo254) {
  EXPECT_EQ(vehicle_id("1", "id").value(), 1);
  EXPECT_EQ(vehicle_id("254", "id").value(), 254);
  EXPECT_EQ(vehicle_id("255", "id").error(), "id '255' must be in 1..254");
  EXPECT_EQ(vehicle_id("0", "id").error(), "id '0' must be in 1..254");
}

}  // namespace
}  // namespace flock::parse
