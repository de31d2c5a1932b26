#pragma once
// Starts the swarm's processes (posix_spawn of the binaries next to flock-swarm: no fork of a
// process whose Fast DDS threads hold locks), redirects each one's stdout/stderr to
// LOGDIR/NAME.log, and reaps them: a child that exits is reported once, with its exit code or
// signal and the last error line of its log, unless the supervisor itself stopped it. A binary that cannot be executed is an error of
// start(), naming it. Children get SIGTERM when the supervisor dies (FLOCK_STOP_WITH_PARENT_PID,
// see run_shell.hpp), with default signal dispositions and an empty signal mask. stop_all() sends
// SIGTERM, waits, then SIGKILLs.

#include <spdlog/logger.h>

#include <sys/types.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace flock::swarm {

struct ChildSpec {
  std::string name;               ///< "sim", "leader", "agent-3"
  std::string binary;             ///< file name in the bin dir
  std::vector<std::string> args;
};

struct ChildRecord {
  ChildSpec spec;
  pid_t pid = -1;
  bool running = false;
  bool expected_exit = false;     ///< stopped or killed on purpose
  std::string last_exit;          ///< "exit 0", "signal 9", …
  std::string reason;             ///< the last error line of its log when it died unexpectedly
  int exit_code = -1;             ///< the last exit's code; -1: running, never ran, or killed by a signal
  int starts = 0;
};

class Supervisor {
 public:
  Supervisor(std::string bin_dir, std::string log_dir, std::shared_ptr<spdlog::logger> log);
  ~Supervisor();
  bool start(const ChildSpec& spec);
  /// Starts a child and waits up to timeout_s for it to end (a tool, not a node): its exit code, or
  /// -1 if it could not start, was killed by a signal or timed out (then it is killed).
  int run_to_end(const ChildSpec& spec, double timeout_s);
  /// Restarts a stopped child with its original arguments.
  bool restart(const std::string& name);
  /// SIGKILL (fault injection): the exit is expected.
  bool kill(const std::string& name);
  /// Reaps exited children; returns how many exited unexpectedly since the last call.
  int reap();
  void stop_all(double grace_s = 3.0);
  int unexpected_exits() const { return unexpected_; }
  const std::map<std::string, ChildRecord>& children() const { return children_; }

 private:
  std::string bin_dir_, log_dir_;
  std::shared_ptr<spdlog::logger> log_;
  std::map<std::string, ChildRecord> children_;
  int unexpected_ = 0;
};

/// Directory of the running executable (/proc/self/exe).
std::string self_dir();

}  // namespace flock::swarm
