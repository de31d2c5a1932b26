// VirtualLab (emulated Motive + emulated Tellos) with the bridges' client side in-process: the
// whole flight path sim -> NatNet -> pose -> velocity -> rc -> Tello -> sim on loopback.

#include "flock/lab/virtual_lab.hpp"
#include "flock/natnet/body_map.hpp"
#include "flock/natnet/natnet_client.hpp"
#include "flock/tello/tello_driver.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace flock::lab {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::uint16_t free_port(std::uint32_t ip) {
  auto probe = udp::UdpSocket::open(udp::Endpoint{ip, 0}).value();
  return probe.local_endpoint().port;
}

TEST(VirtualLabLoopback, FlightPathRunsFromPoseToCommandedVelocity) {
  VirtualLabConfig lc;
  lc.vehicle_ids = {2, 3};
  lc.natnet.command_port = 0;
  lc.natnet.unicast = true;
  lc.tello_port = free_port(0x7F000102);
  lc.state_port = free_port(0x7F000001);
  lc.tello.takeoff_s = 0.1;
  auto lab = VirtualLab::create(lc).value();
  natnet::NatNetClientConfig cc;
  cc.local_ip = "127.0.0.1";
  cc.command_port = lab.natnet_command_endpoint().port;
  cc.unicast = true;
  auto mocap = natnet::NatNetClient::create(cc).value();
  natnet::BodyMap bodies;
  ASSERT_TRUE(bodies.add({2, 2}).has_value());
  ASSERT_TRUE(bodies.add({3, 3}).has_value());
  tello::TelloDriverConfig tc;
  tc.drones = {tello::DroneAddress{2, lab.tello_ip(2), std::nullopt}, tello::DroneAddress{3, lab.tello_ip(3), std::nullopt}};
  tc.tello_port = lc.tello_port;
  tc.state_port = lc.state_port;
  tc.local_ip = "127.0.0.1";
  tc.link.speed_cm_s = 50;
  auto driver = tello::TelloDriver::create(tc).value();
  const natnet::Quatd yaw90{0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)};
  std::optional<natnet::VehiclePose> seen2;
  std::size_t seen3 = 0;

  driver.start(now_s());
  driver.request(0, tello::Mission::takeoff, now_s());
  const double end = now_s() + 1.5;
  while (now_s() < end) {
    const double t = now_s();
    ASSERT_TRUE(lab.publish_poses({LabVehiclePose{2, {1.0, 2.0, 1.0}, yaw90, true},
                                   LabVehiclePose{3, {0.0, 0.0, 1.0}, {}, false}},
                                  t)
                    .has_value());
    ASSERT_TRUE(lab.poll(t, 1).has_value());
    auto polled = mocap.poll(t, 1).value();
    for (const auto& frame : polled.frames) {
      for (const auto& pose : natnet::extract_poses(frame, bodies, natnet::UpAxis::y).poses) {
        if (pose.vehicle_id == 2) seen2 = pose;
        if (pose.vehicle_id == 3) ++seen3;
      }
    }
    if (seen2) {
      driver.set_velocity(2, tello::WorldVelocity{0.2, 0.0, 0.0, 0.0}, natnet::yaw_enu_rad(seen2->orientation_enu), t);
    }
    ASSERT_TRUE(driver.poll(t, 1).has_value());
  }

  ASSERT_TRUE(seen2.has_value());
  EXPECT_NEAR(seen2->position_enu_m.x, 1.0, 1e-6);
  EXPECT_NEAR(seen2->position_enu_m.y, 2.0, 1e-6);
  EXPECT_EQ(seen3, 0U) << "an untracked body gives no pose";
  EXPECT_EQ(lab.flight(2), tello::EmulatedFlight::flying);
  const auto v = lab.commanded_velocity(2, std::acos(-1.0) / 2.0);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(v->vx_enu_mps, 0.2, 1e-9);
  EXPECT_NEAR(v->vy_enu_mps, 0.0, 1e-9);
  EXPECT_NE(lab.bridge_flags().find("--drone 3=127.0.1.3"), std::string::npos);
}

}  // namespace
}  // namespace flock::lab
