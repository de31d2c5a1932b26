#include "flock/swarm/supervisor.hpp"

#include "flock/common/app/run_shell.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <thread>
#include <utility>

namespace flock::swarm {

std::string self_dir() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

Supervisor::Supervisor(std::string bin_dir, std::string log_dir, std::shared_ptr<spdlog::logger> log)
    : bin_dir_(std::move(bin_dir)), log_dir_(std::move(log_dir)), log_(std::move(log)) {}

Supervisor::~Supervisor() { stop_all(1.0); }

bool Supervisor::start(const ChildSpec& spec) {
  const std::string exe = bin_dir_ + "/" + spec.binary;
  if (::access(exe.c_str(), X_OK) != 0) {
    log_->error("cannot start {}: {} is not an executable", spec.name, exe);
    return false;
  }
  const std::string log_path = log_dir_ + "/" + spec.name + ".log";
  std::vector<std::string> argv_s{exe};
  argv_s.insert(argv_s.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child stops with this process (run_shell.hpp): PR_SET_PDEATHSIG cannot be set through
  // posix_spawn, so the child sets it itself on this variable.
  std::vector<std::string> env_s;
  const std::string stop_with = std::string(app::kStopWithParentEnv) + "=";
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::string_view(*e).starts_with(stop_with)) continue;
    env_s.emplace_back(*e);
  }
  env_s.push_back(stop_with + std::to_string(::getpid()));
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  // "ae": O_APPEND | O_CLOEXEC; the dup2 below gives the child its own inheritable copies.
  std::FILE* log_file = std::fopen(log_path.c_str(), "ae");
  if (log_file == nullptr) {
    log_->error("cannot start {}: cannot open {}: {}", spec.name, log_path, std::strerror(errno));
    return false;
  }
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_adddup2(&files, ::fileno(log_file), STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&files, ::fileno(log_file), STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  sigset_t defaults;
  sigemptyset(&defaults);
  for (int sig : {SIGINT, SIGTERM, SIGPIPE}) sigaddset(&defaults, sig);
  posix_spawnattr_setsigmask(&attr, &none);  // this process blocks SIGINT/SIGTERM (run_shell.hpp)
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  const int err = ::posix_spawn(&pid, exe.c_str(), &files, &attr, argv.data(), envp.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&files);
  std::fclose(log_file);
  if (err != 0) {
    log_->error("cannot start {}: {}: {}", spec.name, exe, std::strerror(err));
    return false;
  }
  auto& rec = children_[spec.name];
  rec.spec = spec;
  rec.pid = pid;
  rec.running = true;
  rec.expected_exit = false;
  rec.exit_code = -1;
  ++rec.starts;
  log_->info("started {} (pid {}), log {}", spec.name, pid, log_path);
  return true;
}

int Supervisor::run_to_end(const ChildSpec& spec, double timeout_s) {
  if (!start(spec)) return -1;
  ChildRecord& rec = children_.at(spec.name);
  rec.expected_exit = true;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (rec.running && std::chrono::steady_clock::now() < until) {
    reap();
    if (rec.running) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!rec.running) return rec.exit_code;
  log_->error("{} (pid {}) still running after {:.0f} s: SIGKILL", spec.name, rec.pid, timeout_s);
  ::kill(rec.pid, SIGKILL);
  while (rec.running) {
    reap();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

bool Supervisor::restart(const std::string& name) {
  auto it = children_.find(name);
  if (it == children_.end() || it->second.running) return false;
  return start(it->second.spec);
}

bool Supervisor::kill(const std::string& name) {
  auto it = children_.find(name);
  if (it == children_.end() || !it->second.running) return false;
  it->second.expected_exit = true;
  log_->warn("fault injection: SIGKILL {} (pid {})", name, it->second.pid);
  return ::kill(it->second.pid, SIGKILL) == 0;
}

namespace {
/// The last line of a child's log that reports an error (spdlog's "[error]"), else its last two
/// non-empty lines (a message printed before logging started, such as CLI11's "The following
/// argument was not expected: --x" and "Run with --help ..."); empty when there are none.
std::string last_error_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, before_last, last, last_error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    before_last = std::exchange(last, line);
    if (line.find("[error]") != std::string::npos || line.find("[critical]") != std::string::npos) last_error = line;
  }
  if (!last_error.empty()) return last_error;
  return before_last.empty() ? last : before_last + " " + last;
}
}  // namespace

int Supervisor::reap() {
  int unexpected = 0;
  int status = 0;
  pid_t pid;
  while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
    for (auto& [name, rec] : children_) {
      if (rec.pid != pid || !rec.running) continue;
      rec.running = false;
      rec.last_exit = WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                        : "signal " + std::to_string(WTERMSIG(status));
      rec.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      if (rec.expected_exit) {
        log_->info("{} (pid {}) ended: {}", name, pid, rec.last_exit);
      } else {
        ++unexpected;
        ++unexpected_;
        rec.reason = last_error_line(log_dir_ + "/" + name + ".log");
        log_->error("{} (pid {}) died: {}{}{}; see {}/{}.log", name, pid, rec.last_exit, rec.reason.empty() ? "" : ": ",
                    rec.reason, log_dir_, name);
      }
    }
  }
  return unexpected;
}

void Supervisor::stop_all(double grace_s) {
  bool any = false;
  for (auto& [name, rec] : children_) {
    if (!rec.running) continue;
    rec.expected_exit = true;
    ::kill(rec.pid, SIGTERM);
    any = true;
  }
  if (!any) return;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (std::chrono::steady_clock::now() < until) {
    reap();
    bool running = false;
    for (const auto& [name, rec] : children_) running = running || rec.running;
    if (!running) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& [name, rec] : children_) {
    if (!rec.running) continue;
    log_->warn("{} (pid {}) ignored SIGTERM: SIGKILL", name, rec.pid);
    ::kill(rec.pid, SIGKILL);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  reap();
}

}  // namespace flock::swarm
