// core::make_controller and the controller names: every kind by its name, unknown names listing
// the known ones, bad parameters naming the controller and the field.
#include "flock/core/controller_factory.hpp"

#include <gtest/gtest.h>

#include <string>

namespace flock::core {
namespace {

TEST(ControllerKind, NamesAreTheConfigSpellingAndParseBack) {
  EXPECT_EQ(to_string(ControllerKind::kMrf), "mrf");
  EXPECT_EQ(to_string(ControllerKind::kVasarhelyi), "vasarhelyi");
  EXPECT_EQ(to_string(ControllerKind::kOlfatiSaber), "olfati-saber");
  for (const auto kind : kControllerKinds) {
    const auto sut = parse_controller_kind(to_string(kind));
    ASSERT_TRUE(sut.has_value()) << to_string(kind);
    EXPECT_EQ(*sut, kind);
  }
}

TEST(ControllerKind, AnUnknownNameIsNamedAndTheKnownOnesListed) {
  const auto sut = parse_controller_kind("boids");
  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error(), "unknown controller 'boids' (expected mrf, vasarhelyi or olfati-saber)");
  EXPECT_FALSE(parse_controller_kind("MRF").has_value());           // exact spelling only
  EXPECT_FALSE(parse_controller_kind("olfati_saber").has_value());
  EXPECT_FALSE(parse_controller_kind("").has_value());
}

TEST(MakeController, BuildsEveryKindWithItsParameters) {
  ControllerParams params;
  params.mrf.max_speed_mps = 0.3;
  params.vasarhelyi.max_speed_mps = 0.4;
  params.olfati.max_speed_mps = 0.5;
  const double expected_vmax[] = {0.3, 0.4, 0.5};
  for (std::size_t i = 0; i < kControllerKinds.size(); ++i) {
    const auto kind = kControllerKinds[i];
    const auto sut = make_controller(kind, params);
    ASSERT_TRUE(sut.has_value()) << to_string(kind) << ": " << sut.error().message;
    EXPECT_EQ((*sut)->name(), to_string(kind));
    EXPECT_DOUBLE_EQ((*sut)->max_speed_mps(), expected_vmax[i]);
  }
}

TEST(MakeController, ABadParameterNamesTheControllerAndTheField) {
  ControllerParams params;
  params.mrf.max_speed_mps = -1.0;
  const auto sut = make_controller(ControllerKind::kMrf, params);
  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().field, "max_speed_mps");
  EXPECT_EQ(sut.error().message.rfind("mrf: ", 0), 0u) << sut.error().message;
  EXPECT_NE(sut.error().message.find("-1"), std::string::npos) << sut.error().message;
  // The other controllers' parameters are not read.
  EXPECT_TRUE(make_controller(ControllerKind::kVasarhelyi, params).has_value());
}

}  // namespace
}  // namespace flock::core
