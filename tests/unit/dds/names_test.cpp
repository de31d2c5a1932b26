// DDS names of topics and types (issue 11, item 3): plain names as in idl/flock_msgs.idl with the
// swarm as partition; ROS 2 names as ROS 2 maps them (topic /<swarm>/state -> "rt/<swarm>/state",
// message flock_msgs/msg/UavState -> "flock_msgs::msg::dds_::UavState_", no partition). Expected
// strings are ROS 2's documented mapping, written out by hand.
#include "flock/common/dds/names.hpp"

#include <gtest/gtest.h>

namespace flock::dds {
namespace {

TEST(Names, PlainNamesAreTheIdlsAndTheSwarmIsThePartition) {
  const Naming plain{false, "it-swarm"};
  EXPECT_EQ(dds_topic_name("state", plain), "state");
  EXPECT_EQ(dds_topic_name("mission_command", plain), "mission_command");
  EXPECT_EQ(dds_type_name("flock::msg::UavState", plain), "flock::msg::UavState");
  EXPECT_EQ(dds_partition(plain), "it-swarm");
  EXPECT_TRUE(check_swarm_name(plain));
}

TEST(Names, Ros2NamesPrefixTopicsAndMangleTypes) {
  const Naming ros2{true, "flock"};
  EXPECT_EQ(dds_topic_name("state", ros2), "rt/flock/state");
  EXPECT_EQ(dds_topic_name("velocity_command", ros2), "rt/flock/velocity_command");
  EXPECT_EQ(dds_type_name("flock::msg::UavState", ros2), "flock_msgs::msg::dds_::UavState_");
  EXPECT_EQ(dds_type_name("flock::msg::MissionCommand", ros2), "flock_msgs::msg::dds_::MissionCommand_");
  EXPECT_EQ(dds_partition(ros2), "");
  EXPECT_TRUE(check_swarm_name(ros2));
  EXPECT_TRUE(check_swarm_name(Naming{true, "lab_2"}));
}

TEST(Names, Ros2NamesRefuseASwarmThatIsNoRos2NameAndSayWhich) {
  for (const char* bad : {"it-swarm", "2swarm", "a__b", "with space", "a/b"}) {
    const auto r = check_swarm_name(Naming{true, bad});
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().find(std::string("'") + bad + "'"), std::string::npos) << r.error();
  }
  EXPECT_FALSE(check_swarm_name(Naming{true, ""}));
  EXPECT_FALSE(check_swarm_name(Naming{false, ""}));
  EXPECT_TRUE(check_swarm_name(Naming{false, "it-swarm"}));  // plain names: any partition name
}

}  // namespace
}  // namespace flock::dds

namespace flock::dds {
TEST(Names, SpatialPartitionsDeriveFromTheSwarm) {
  const Naming plain{false, "lab"};
  EXPECT_EQ(cell_partition(plain, 3, -2), "lab.c.3.-2");
  EXPECT_EQ(cell_partition(plain, -1, 0), "lab.c.-1.0");
  EXPECT_EQ(leader_partition(plain), "lab.leader");
  EXPECT_EQ(every_cell_partition(plain), "lab.c.*");
}
}  // namespace flock::dds
