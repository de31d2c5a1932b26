// flock-swarm's supervisor (issue 9 item 8): children are started with posix_spawn, so a file that
// cannot be executed is an error of start() that names it (a fork would "start" it and report a
// death later); a child gets an empty signal mask although this process blocks SIGINT/SIGTERM
// (run shell), and learns its supervisor's pid so that it stops with it.

#include "flock/common/app/run_shell.hpp"
#include "flock/swarm/supervisor.hpp"
#include "../scratch_dir.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace flock::swarm {
namespace {

namespace fs = std::filesystem;

struct Folder {
  test::ScratchDir scratch{"supervisor"};
  fs::path dir = scratch.path();
  Folder() { fs::create_directories(dir / "logs"); }
  void executable(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    fs::permissions(dir / name, fs::perms::owner_all);
  }
};

std::shared_ptr<spdlog::logger> logger(std::ostringstream& out) {
  return std::make_shared<spdlog::logger>("supervisor-test", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
}

TEST(Supervisor, AFileThatCannotBeExecutedIsAnErrorOfStartNamingIt) {
  Folder f;
  f.executable("flock-garbage", std::string("\x7f" "ELF not really an executable\n"));
  std::ostringstream out;
  Supervisor sut(f.dir.string(), (f.dir / "logs").string(), logger(out));

  EXPECT_FALSE(sut.start(ChildSpec{"garbage", "flock-garbage", {}}));
  EXPECT_NE(out.str().find("flock-garbage"), std::string::npos) << out.str();
  EXPECT_EQ(sut.children().count("garbage"), 0U);
}

TEST(Supervisor, AChildGetsAnEmptySignalMaskAndItsSupervisorsPid) {
  app::StopSignal stop;
  app::install_stop_handlers(stop);  // blocks SIGINT/SIGTERM here, as in flock-swarm
  Folder f;
  f.executable("flock-probe", "#!/bin/sh\ngrep SigBlk /proc/self/status\necho \"parent=$FLOCK_STOP_WITH_PARENT_PID\"\n");
  std::ostringstream out;
  Supervisor sut(f.dir.string(), (f.dir / "logs").string(), logger(out));

  ASSERT_TRUE(sut.start(ChildSpec{"probe", "flock-probe", {}})) << out.str();
  for (int i = 0; i < 250 && sut.children().at("probe").running; ++i) {
    sut.reap();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(sut.children().at("probe").running);
  EXPECT_EQ(sut.children().at("probe").last_exit, "exit 0");
  std::ifstream log(f.dir / "logs" / "probe.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("SigBlk:\t0000000000000000"), std::string::npos) << text;
  EXPECT_NE(text.find("parent=" + std::to_string(::getpid())), std::string::npos) << text;
}

}  // namespace
}  // namespace flock::swarm
