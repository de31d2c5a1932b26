#pragma once
// flock-swarm: the one-command local swarm. It starts flock-sim, flock-leader and N−1 flock-agent
// processes on this host (loopback DDS unless told otherwise), waits until every vehicle
// publishes its state, sends START, prints progress once a second (time, mode counts, order,
// d_min), executes scheduled faults (--fault T:kill:ID, T:restart:ID, T:drop-pose:ID), and after
// --duration seconds (or SIGINT/SIGTERM) stops every child, then writes the run folder through
// common::RunRecorder: timeseries.csv (streamed during the run, flushed before each progress
// line), summary.json (atomic; deadline_misses, samples_rejected, latency_us_p50/p99,
// interrupted), supervisor.json (children, exits, faults), then the plots. An --out folder that
// holds an earlier run (timeseries.csv, summary.json or supervisor.json) is refused unless
// --force, which first deletes that run's files. --secure runs every process with its own
// DDS-Security enclave of a throwaway keystore (docs/security.md).

#include "flock/common/dds/cli.hpp"
#include "flock/common/app/run_shell.hpp"

#include <string>
#include <vector>

namespace flock::swarm {

struct Fault {
  double t_s = 0.0;
  std::string action;  ///< kill | restart | drop-pose
  int id = 0;
  bool done = false;
};

struct SwarmOptions {
  dds::CommonOptions common;
  int vehicles = 7;
  double duration_s = 60.0;
  std::string out_dir = "runs/swarm";
  unsigned seed = 1;
  bool plot = true;
  std::string controller;
  double pose_rate_hz = 0.0;
  /// Wait this long for every vehicle before START: long enough for a stalled secure handshake to
  /// be healed by either side (Participant: 2.5 × the stall time, then discovery again).
  double start_timeout_s = 60.0;
  /// Start anyway with at most this many vehicles missing (named in the log); 0: every vehicle.
  int allow_missing = 0;
  /// Seconds between two processes' starts (0: all at once, as drones booting on a LAN).
  double start_stagger_s = 0.0;
  std::string bin_dir;  ///< empty: next to flock-swarm
  std::vector<std::string> faults;
  std::vector<std::string> agent_args;  ///< extra flags for every agent
  std::vector<std::string> vehicle_args;  ///< "N=FLAG": an extra flag for vehicle N alone
  bool force = false;   ///< --out may hold an earlier run: delete its files first
  bool attach = false;  ///< monitor only: the processes run elsewhere (other hosts, by hand)
  /// DDS-Security for a local run: a throwaway keystore (scripts/keystore.sh) in a temporary
  /// folder, one enclave per child and one (operator) for the monitor; removed at the end.
  bool secure = false;
  int view_port = 0;  ///< > 0: start flock-view beside the run on this port (loopback)
  std::vector<std::string> view_args;  ///< extra flags for flock-view
  std::string keystore_dir;  ///< with secure: make the keystore here (a new folder) and keep it; empty: a temporary one
};

/// Parses "T:ACTION:ID".
std::expected<Fault, std::string> parse_fault(const std::string& text);

int run_swarm(const SwarmOptions& options, app::StopSignal& stop);

}  // namespace flock::swarm
