// flock-swarm: sim, leader and N−1 agents as separate processes, supervised and monitored.
#include "flock/swarm/swarm_app.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"flock-swarm: a whole simulated swarm on this host, one process per vehicle"};
  flock::swarm::SwarmOptions o;
  flock::dds::add_common_options(app, o.common);
  app.add_option("--vehicles", o.vehicles, "Vehicles, leader included")->capture_default_str()->check(CLI::Range(2, 200));
  app.add_option("--duration", o.duration_s, "Seconds of flight after START")
      ->capture_default_str()->check(flock::app::finite_in(0.1, 86400.0));
  app.add_option("--out", o.out_dir, "Run folder")->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of the start positions")->capture_default_str();
  app.add_option("--controller", o.controller, "mrf or vasarhelyi (default: the preset's)");
  app.add_option("--pose-rate-hz", o.pose_rate_hz, "Sim pose rate (0: one per control period)")
      ->check(flock::app::finite_in(0.0, 1000.0));
  app.add_option("--start-timeout-s", o.start_timeout_s,
                 "Wait this long for every vehicle before START; then name each missing one and why, and exit 1")
      ->capture_default_str()->check(flock::app::finite_in(0.1, 600.0));
  app.add_option("--allow-missing", o.allow_missing,
                 "Send START after --start-timeout-s with at most this many vehicles missing (named in the log)")
      ->capture_default_str()->check(CLI::Range(0, 199));
  app.add_option("--start-stagger-s", o.start_stagger_s, "Seconds between two processes' starts (0: all at once)")
      ->capture_default_str()->check(flock::app::finite_in(0.0, 10.0));
  app.add_option("--bin-dir", o.bin_dir, "Where flock-sim/-leader/-agent live (default: next to flock-swarm)");
  app.add_option("--fault", o.faults, "Fault injection T:kill:ID, T:restart:ID or T:drop-pose:ID (T s after START)");
  app.add_option("--agent-arg", o.agent_args, "Extra flag passed to every agent (repeatable)");
  app.add_option("--vehicle-arg", o.vehicle_args,
                 "N=FLAG: an extra flag for vehicle N alone, e.g. 3=--log-level=debug (repeatable)");
  app.add_flag("--attach", o.attach, "Start no process: monitor a swarm started elsewhere, send START, record");
  app.add_flag("--secure", o.secure,
               "DDS-Security: a throwaway keystore for this run (deleted at the end), an enclave per process "
               "(docs/security.md)");
  app.add_option("--keystore", o.keystore_dir,
                 "With --secure: make the keystore in this new folder and keep it (enclaves monitor, sim, leader, "
                 "agent-N), e.g. for flock-ctl --security DIR/enclaves/monitor");
  app.add_flag("--force", o.force, "--out may hold an earlier run: delete its files first");
  bool view = false;
  app.add_flag("--view", view, "Start flock-view beside the run and print its URL (http://127.0.0.1:8765/)");
  app.add_option("--view-port", o.view_port, "Port of --view (default 8765)")->check(CLI::Range(1, 65535));
  app.add_option("--view-arg", o.view_args, "Extra flag passed to flock-view (repeatable)");
  bool no_plot = false;
  app.add_flag("--no-plot", no_plot, "Skip the plots (CSV and JSON only)");
  if (auto rc = flock::app::parse_command_line(app, argc, argv)) return *rc;
  flock::app::StopSignal stop;  // before the node: it outlives the node's callbacks
  flock::app::install_stop_handlers(stop);  // before any thread
  o.plot = !no_plot;
  if (view && o.view_port == 0) o.view_port = 8765;
  return flock::swarm::run_swarm(o, stop);
}
