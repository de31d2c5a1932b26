// The run shell (issue 9 item 8): SIGINT/SIGTERM are taken by a sigwait thread (no handler runs in
// signal context), a destroyed StopSignal is no longer reachable from a signal, a process whose
// supervising parent is already gone stops at once, and the systemd notify protocol.

#include "flock/common/app/run_shell.hpp"
#include "../scratch_dir.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

namespace flock::app {
namespace {

TEST(RunShell, StopSignalsAreTakenByAThreadNotByAHandler) {
  StopSignal sut;
  install_stop_handlers(sut);

  struct sigaction action{};
  ASSERT_EQ(::sigaction(SIGTERM, nullptr, &action), 0);
  EXPECT_EQ(action.sa_handler, SIG_DFL) << "a handler would run in signal context";
  sigset_t blocked;
  ASSERT_EQ(::pthread_sigmask(SIG_BLOCK, nullptr, &blocked), 0);
  EXPECT_EQ(sigismember(&blocked, SIGTERM), 1);
  EXPECT_EQ(sigismember(&blocked, SIGINT), 1);

  ASSERT_EQ(::kill(::getpid(), SIGTERM), 0);
  EXPECT_TRUE(sut.wait_for(std::chrono::seconds(5)));
}

TEST(RunShell, ASignalAfterTheStopSignalIsGoneReachesOnlyTheLiveOne) {
  {
    StopSignal gone;
    install_stop_handlers(gone);
  }
  ASSERT_EQ(::kill(::getpid(), SIGINT), 0);  // must not touch `gone`
  StopSignal sut;
  EXPECT_FALSE(sut.wait_for(std::chrono::milliseconds(200)));
  install_stop_handlers(sut);
  ASSERT_EQ(::kill(::getpid(), SIGINT), 0);
  EXPECT_TRUE(sut.wait_for(std::chrono::seconds(5)));
}

TEST(RunShell, AProcessWhoseSupervisorIsAlreadyGoneStopsAtOnce) {
  const pid_t not_my_parent = ::getppid() + 1;
  ::setenv(kStopWithParentEnv, std::to_string(not_my_parent).c_str(), 1);
  StopSignal sut;
  install_stop_handlers(sut);
  EXPECT_TRUE(sut.stopped());
  EXPECT_EQ(std::getenv(kStopWithParentEnv), nullptr) << "not passed on to this process's own children";
}

TEST(RunShell, AProcessWhoseSupervisorLivesRuns) {
  ::setenv(kStopWithParentEnv, std::to_string(::getppid()).c_str(), 1);
  StopSignal sut;
  install_stop_handlers(sut);
  EXPECT_FALSE(sut.stopped());
}

TEST(RunShell, SdNotifySendsOneDatagramToNotifySocket) {
  const test::ScratchDir scratch("notify");
  const auto path = scratch.path() / "notify.sock";
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);

  EXPECT_TRUE(sd_notify("WATCHDOG=1"));
  char buf[64] = {};
  const ssize_t got = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
  EXPECT_EQ(std::string(buf, got > 0 ? static_cast<std::size_t>(got) : 0), "WATCHDOG=1");

  ::unsetenv("NOTIFY_SOCKET");
  EXPECT_FALSE(sd_notify("WATCHDOG=1"));
  ::close(fd);
}

TEST(RunShell, SdWatchdogPeriodIsWatchdogUsecForThisProcessOnly) {
  ::unsetenv("WATCHDOG_PID");
  ::unsetenv("WATCHDOG_USEC");
  EXPECT_FALSE(sd_watchdog_period_s().has_value());
  ::setenv("WATCHDOG_USEC", "1500000", 1);
  ASSERT_TRUE(sd_watchdog_period_s().has_value());
  EXPECT_DOUBLE_EQ(*sd_watchdog_period_s(), 1.5);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);
  EXPECT_FALSE(sd_watchdog_period_s().has_value());
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  EXPECT_TRUE(sd_watchdog_period_s().has_value());
}

}  // namespace
}  // namespace flock::app
