// HoverWatchdog on loopback: a loop that keeps feeding it sends nothing; a loop that stops
// (issue 9 item 7: "a watchdog thread that hovers every drone if the main loop stalls") gets
// `rc 0 0 0 0` to every armed drone within the stall time, again while the stall lasts, and no
// more once it is fed again. Its guardian process hovers every armed drone when the bridge is
// killed (SIGKILL: no destructor, no thread left), and stays silent when the bridge shuts down.
// A drone not armed (it has not acknowledged `command`: not in SDK mode) hears nothing from either:
// the first datagram a drone gets is `command` (Tello SDK 2.0).

#include "flock/tello/hover_watchdog.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <thread>
#include <vector>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

namespace flock::tello {
namespace {

constexpr std::uint32_t kLoopback = 0x7F000001;
using Clock = std::chrono::steady_clock;

struct Drone {
  udp::UdpSocket socket = udp::UdpSocket::open(udp::Endpoint{kLoopback, 0}).value();
  std::array<std::byte, 256> buffer{};
  /// The next datagram within timeout_ms, or "" if none.
  std::string next(int timeout_ms) {
    auto got = socket.receive(buffer, timeout_ms).value();
    if (!got) return "";
    return std::string(reinterpret_cast<const char*>(buffer.data()), got->bytes);
  }
};

TEST(HoverWatchdog, AFedLoopSendsNothing) {
  Drone a;
  auto sut = HoverWatchdog::create({{a.socket.local_endpoint()}, "127.0.0.1", 0.2, 0.5}).value();
  ASSERT_TRUE(sut->arm(a.socket.local_endpoint()));
  sut->start();
  const auto end = Clock::now() + std::chrono::milliseconds(800);
  while (Clock::now() < end) {
    sut->feed();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(a.next(0), "");
  EXPECT_EQ(sut->stalls(), 0U);
}

TEST(HoverWatchdog, AStalledLoopHoversEveryDroneThenAgainUntilFed) {
  Drone a;
  Drone b;
  constexpr double kStall_s = 0.2;
  constexpr double kResend_s = 0.3;
  auto sut =
      HoverWatchdog::create({{a.socket.local_endpoint(), b.socket.local_endpoint()}, "127.0.0.1", kStall_s, kResend_s})
          .value();
  ASSERT_TRUE(sut->arm(a.socket.local_endpoint()));
  ASSERT_TRUE(sut->arm(b.socket.local_endpoint()));
  const auto t0 = Clock::now();
  sut->start();  // and no feed() after it: the loop "hangs"

  EXPECT_EQ(a.next(1000), "rc 0 0 0 0");
  const double first_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(b.next(1000), "rc 0 0 0 0");
  EXPECT_GE(first_s, kStall_s - 0.01);
  EXPECT_LE(first_s, kStall_s + 0.25);  // a loaded machine's scheduling slack
  EXPECT_EQ(a.next(1000), "rc 0 0 0 0");  // the stall lasts: hover again
  EXPECT_EQ(sut->stalls(), 1U);

  const auto end = Clock::now() + std::chrono::milliseconds(200);
  while (Clock::now() < end) {  // fed again; what was sent before the first feed may still arrive
    sut->feed();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  while (!a.next(0).empty()) {
  }
  for (int i = 0; i < 60; ++i) {
    sut->feed();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(a.next(0), "");
  EXPECT_EQ(sut->stalls(), 1U);
}

TEST(HoverWatchdog, AStallHoversOnlyTheDronesArmedSoFar) {
  Drone a;  // never acknowledged `command`
  Drone b;
  auto sut =
      HoverWatchdog::create({{a.socket.local_endpoint(), b.socket.local_endpoint()}, "127.0.0.1", 0.1, 0.1}).value();
  ASSERT_TRUE(sut->arm(b.socket.local_endpoint()));
  ASSERT_TRUE(sut->arm(b.socket.local_endpoint()));  // again: nothing changes
  sut->start();  // and no feed(): stalled

  EXPECT_EQ(b.next(1000), "rc 0 0 0 0");
  EXPECT_EQ(b.next(1000), "rc 0 0 0 0");
  EXPECT_EQ(a.next(300), "");
  EXPECT_TRUE(sut->armed(b.socket.local_endpoint()));
  EXPECT_FALSE(sut->armed(a.socket.local_endpoint()));
}

TEST(HoverWatchdog, AStallBeforeAnyDroneIsArmedSendsNothing) {
  Drone a;
  auto sut = HoverWatchdog::create({{a.socket.local_endpoint()}, "127.0.0.1", 0.05, 0.05}).value();
  sut->start();  // never fed

  EXPECT_EQ(a.next(500), "");
  EXPECT_GE(sut->stalls(), 1U) << "the stall was seen";
  EXPECT_EQ(sut->hovers_sent(), 0U);
}

TEST(HoverWatchdog, ArmingADroneItDoesNotKnowIsRefused) {
  Drone a;
  Drone other;
  auto sut = HoverWatchdog::create({{a.socket.local_endpoint()}, "127.0.0.1", 5.0, 5.0}).value();

  EXPECT_FALSE(sut->arm(other.socket.local_endpoint()));
  EXPECT_FALSE(sut->armed(other.socket.local_endpoint()));
}

// A stand-in for flock-tello-bridge in a child process: makes a watchdog (and so its guardian)
// for the given drones, arms `armed` of them, then either dies by SIGKILL or shuts down through
// the destructor.
pid_t fork_bridge(std::vector<udp::Endpoint> drones, std::vector<udp::Endpoint> armed, bool killed) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  {
    auto wd = HoverWatchdog::create({std::move(drones), "127.0.0.1", 5.0, 5.0});
    if (!wd) ::_exit(3);
    for (const auto& d : armed) {
      if (!(*wd)->arm(d)) ::_exit(4);
    }
    if (killed) ::kill(::getpid(), SIGKILL);
  }
  ::_exit(0);
}

int wait_exit(pid_t pid) {
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  return status;
}

TEST(HoverWatchdog, AKilledBridgeLeavesEveryArmedDroneHovering) {
  Drone a;
  Drone b;
  const std::vector<udp::Endpoint> both{a.socket.local_endpoint(), b.socket.local_endpoint()};
  const pid_t bridge = fork_bridge(both, both, true);
  const int status = wait_exit(bridge);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the stand-in bridge did not die by SIGKILL";
  const auto t0 = Clock::now();
  EXPECT_EQ(a.next(1000), "rc 0 0 0 0");
  EXPECT_EQ(b.next(1000), "rc 0 0 0 0");
  // The stall thread (5 s) cannot have sent it: the guardian did, at once.
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
}

TEST(HoverWatchdog, AKilledBridgeHoversOnlyTheDronesThatAcknowledgedCommand) {
  Drone a;  // armed
  Drone b;  // never acknowledged `command`
  const pid_t bridge =
      fork_bridge({a.socket.local_endpoint(), b.socket.local_endpoint()}, {a.socket.local_endpoint()}, true);
  const int status = wait_exit(bridge);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the stand-in bridge did not die by SIGKILL";
  EXPECT_EQ(a.next(1000), "rc 0 0 0 0");
  EXPECT_EQ(b.next(500), "");
}

TEST(HoverWatchdog, AKilledBridgeWithNoDroneArmedSendsNothing) {
  Drone a;
  const pid_t bridge = fork_bridge({a.socket.local_endpoint()}, {}, true);
  const int status = wait_exit(bridge);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the stand-in bridge did not die by SIGKILL";
  EXPECT_EQ(a.next(500), "");
}

TEST(HoverWatchdog, ABridgeThatShutsDownReleasesItsGuardianSilently) {
  Drone a;
  const pid_t bridge = fork_bridge({a.socket.local_endpoint()}, {a.socket.local_endpoint()}, false);
  const int status = wait_exit(bridge);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  EXPECT_EQ(a.next(500), "");
}

TEST(HoverWatchdog, TheGuardianOutlivesATermSignalAndIsReapedByTheDestructor) {
  Drone a;
  auto sut = HoverWatchdog::create({{a.socket.local_endpoint()}, "127.0.0.1", 5.0, 5.0}).value();
  ASSERT_TRUE(sut->arm(a.socket.local_endpoint()));  // so a guardian that wrongly hovered would be heard
  const pid_t guardian = sut->guardian_pid();
  ASSERT_GT(guardian, 0);
  ASSERT_EQ(::kill(guardian, SIGTERM), 0);  // a Ctrl-C / SIGTERM to the process group reaches it too
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(::kill(guardian, 0), 0) << "the guardian died of SIGTERM";
  EXPECT_EQ(::waitpid(guardian, nullptr, WNOHANG), 0);
  sut.reset();
  EXPECT_EQ(::kill(guardian, 0), -1) << "the guardian outlived the watchdog";
  EXPECT_EQ(a.next(300), "");
}

TEST(HoverWatchdog, MoreDronesThanTheGuardianCanTellApartAreRefusedWithTheCount) {
  const std::vector<udp::Endpoint> drones(HoverWatchdog::kMaxDrones + 1, udp::Endpoint{kLoopback, 9});
  const auto sut = HoverWatchdog::create({drones, "127.0.0.1", 0.3, 0.5, false});
  ASSERT_FALSE(sut.has_value());
  EXPECT_NE(sut.error().find("256 drones"), std::string::npos) << sut.error();
}

TEST(HoverWatchdog, NonPositiveTimesAreRefusedByName) {
  const auto sut = HoverWatchdog::create({{}, "127.0.0.1", 0.0, 0.5});
  ASSERT_FALSE(sut.has_value());
  EXPECT_NE(sut.error().find("stall_after_s"), std::string::npos);
}

}  // namespace
}  // namespace flock::tello
