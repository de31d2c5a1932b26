#!/usr/bin/env python3
"""System benchmark of the DDS swarm (not a ctest test; run by hand, a few minutes).

For each swarm size it runs `flock-swarm` (sim, leader and N-1 agent processes on loopback DDS)
and, in the same run and on the same domain (another partition), `flock-dds-ping` for the raw
Fast DDS round trip on the same types and profile. It samples CPU (utime+stime over the steady
window) and RSS (VmRSS) of every agent process from /proc, and takes the pose->command latency
p50/p99 and the deadline misses from the run's summary.json. One control cycle hop by hop comes
from the status files: per agent, pose stamp -> pose received -> step started -> step done ->
command written (each agent's whole-run p50/p99/p99.9; reported as the median of the agents' p50
and the worst agent's p99 and p99.9), and at the sim, command stamp -> command received and pose
stamp -> command received (end to end, over every command of the run, with iRobot
ros2-performance's late (> min(0.2 period, 5 ms)) and too-late (> period) counts). Traffic per
agent: the samples and bytes each agent received on `state` and `pose` (every id, before its
own-id filter; bytes = CDR size) over the steady window, from its status file's counters read at
both ends of the window, as the median over the agents. --set section.key=value is passed to
flock-swarm (e.g. --set dds.cell_size_m=0: spatial partitions off, to compare). Results go to
one JSON file.

Targets (issue 14): end-to-end p99 <= 2 ms and <= 3x the raw round trip at 7 vehicles, no
too-late sample at 20, no deadline miss at 50, agent CPU <= 1 % of a core at 7, RSS <= 40 MB.

Discovery: the loopback profile's simple discovery has every participant announce itself to the
120 well-known ports of the domain every 0.5 s and match every other participant's endpoints
(O(N^2) discovery traffic); above --server-above N vehicles (default 30) every process is instead a
client of one Fast DDS Discovery Server on 127.0.0.1:11811 (fast-discovery-server, fastdds-tools;
the loopback_discovery_client profile), which sends each client only what it must match.

usage: system_bench.py BIN_DIR [--sizes 7 20 50 100] [--duration 30] [--server-above 30] [--set K=V]... [--out FILE]
"""
import argparse, json, os, re, subprocess, sys, tempfile, time

HZ = os.sysconf("SC_CLK_TCK")
SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def children(pid):
    try:
        out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    except OSError:
        return []
    return [int(x) for x in out.split()]


def proc_sample(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        cpu_s = (int(fields[11]) + int(fields[12])) / HZ
        with open(f"/proc/{pid}/status") as f:
            rss_kb = int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))
        with open(f"/proc/{pid}/cmdline") as f:
            cmd = f.read().split("\0")
        return cpu_s, rss_kb, cmd
    except (OSError, AttributeError, IndexError):
        return None


def bench_preset(n, tmp, box_per_sqrt_n=0.9):
    """paper-tuned with a start box of side box_per_sqrt_n * sqrt(n) m (at least 3 m; 0.9: wide
    enough for n vehicles at 0.6 m spacing; a fixed factor keeps the start density fixed)."""
    lines = open(os.path.join(SRC, "config", "presets", "paper-tuned.conf")).read().splitlines()
    keep, section = [], ""
    for line in lines:
        s = line.strip()
        if s.startswith("["):
            section = s.strip("[]")
        key = s.split("=")[0].strip()
        if section == "scenario" and key in ("init_box_m", "init_min_spacing_m"):
            continue
        keep.append(line)
    box = max(3.0, box_per_sqrt_n * n ** 0.5)
    keep += ["", "[scenario]", f"init_box_m = {box:.2f}", "init_min_spacing_m = 0.6"]
    path = os.path.join(tmp, f"bench-{n}.conf")
    open(path, "w").write("\n".join(keep) + "\n")
    return path


RX_KEYS = ("state_rx_samples", "pose_rx_samples", "state_rx_bytes", "pose_rx_bytes")


def rx_counters(status_dir):
    """Each agent's received-sample counters now: {agent name: {key: value}}."""
    out = {}
    for name in os.listdir(status_dir) if os.path.isdir(status_dir) else []:
        if not name.startswith("agent-"):
            continue
        try:
            s = json.load(open(os.path.join(status_dir, name)))
        except (OSError, json.JSONDecodeError):
            continue
        out[name[:-5]] = {k: s.get(k) for k in RX_KEYS}
    return out


def run_size(bin_dir, n, duration, domain, tmp, server, secure=False, udp_only=False, sets=(), box_per_sqrt_n=0.9,
             shm=False):
    out_dir = os.path.join(tmp, f"swarm-{n}")
    preset = bench_preset(n, tmp, box_per_sqrt_n)
    common = ["--domain", str(domain), "--log-level", "warn"]
    ds = None
    if server:
        ds = subprocess.Popen(["fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", "11811"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.0)  # not a synchronisation: clients retry the server until it answers
        common += ["--dds-profile", "loopback_discovery_client"]
    # --secure: DDS-Security with a throwaway keystore (flock-swarm --secure), UDP only so that
    # shared memory carries nothing past the security plugins (docs/security.md); the raw round
    # trip is then measured on the same UDP-only profile, without security.
    swarm_extra = ["--secure"] if secure else []
    if secure or udp_only:
        common += ["--dds-profile", "udp_only"]
    elif shm:
        common += ["--dds-profile", "shm"]
    swarm = subprocess.Popen([os.path.join(bin_dir, "flock-swarm"), "--vehicles", str(n), "--preset", preset,
                              "--duration", str(duration), "--out", out_dir, "--no-plot", "--start-timeout-s", "120",
                              "--swarm", "bench"] + swarm_extra + [a for kv in sets for a in ("--set", kv)] + common, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    pong = subprocess.Popen([os.path.join(bin_dir, "flock-dds-ping"), "--pong", "--swarm", "bench-ping"] + common,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    lines = []
    t_start = None
    while swarm.poll() is None:
        line = swarm.stdout.readline()
        if not line:
            break
        lines.append(line)
        if t_start is None and line.startswith("t="):  # first progress line: START was sent
            t_start = time.time()
            break
    # Steady window: from 5 s after START to 5 s before the end.
    time.sleep(5)
    ping = subprocess.Popen([os.path.join(bin_dir, "flock-dds-ping"), "--swarm", "bench-ping", "--rate-hz", "20",
                             "--duration", str(max(5, duration - 14))] + common, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)
    status_dir = os.path.join(out_dir, "status")
    before = {p: proc_sample(p) for p in children(swarm.pid)}
    rx_before = rx_counters(status_dir)
    t0 = time.time()
    time.sleep(max(5, duration - 12))
    after = {p: proc_sample(p) for p in children(swarm.pid)}
    rx_after = rx_counters(status_dir)
    window = time.time() - t0
    ping_out, _ = ping.communicate(timeout=60)
    rest, _ = swarm.communicate(timeout=duration + 120)
    lines.append(rest)
    pong.terminate()
    pong.wait(timeout=10)
    if ds:
        ds.terminate()
        ds.wait(timeout=10)
    agents = []
    for p, a in after.items():
        b = before.get(p)
        if not a or not b or "flock-agent" not in a[2][0]:
            continue
        agents.append({"cpu_pct": 100.0 * (a[0] - b[0]) / window, "rss_mb": a[1] / 1024.0})
    try:
        summary = json.load(open(os.path.join(out_dir, "summary.json")))
    except (OSError, json.JSONDecodeError) as e:
        tail = "".join(lines)[-2000:]
        return {"vehicles": n, "failed": f"no summary.json ({e}); flock-swarm exited {swarm.returncode}: {tail}"}
    try:
        raw = json.loads(ping_out.strip().splitlines()[-1])
    except (IndexError, json.JSONDecodeError):
        raw = {}
    mean = lambda xs: sum(xs) / len(xs) if xs else None
    statuses = {}
    for name in os.listdir(status_dir):
        try:
            statuses[name[:-5]] = json.load(open(os.path.join(status_dir, name)))
        except (OSError, json.JSONDecodeError):
            pass
    agent_status = [s for k, s in statuses.items() if k.startswith("agent-")]
    sim = statuses.get("sim", {})

    def median(xs):
        xs = sorted(x for x in xs if x is not None)
        return xs[len(xs) // 2] if xs else None

    # Per agent over the steady window (the status files are rewritten every second, so each end is
    # up to 1 s old: the rates are over the window, to about 1 s in 20).
    rx = {k: [] for k in RX_KEYS}
    for name, b in rx_before.items():
        a = rx_after.get(name)
        if not a:
            continue
        for k in RX_KEYS:
            if a.get(k) is not None and b.get(k) is not None:
                rx[k].append((a[k] - b[k]) / window)
    hops = {}
    for hop in ("pose_rx_delay_us", "wake_delay_us", "step_us", "command_write_us"):
        hops[hop] = {"p50": median([s.get(hop + "_p50") for s in agent_status]),
                     "p99": max([s[hop + "_p99"] for s in agent_status if s.get(hop + "_p99") is not None], default=None),
                     "p999": max([s[hop + "_p999"] for s in agent_status if s.get(hop + "_p999") is not None], default=None)}
    for hop in ("command_transport_us", "pose_to_command_us"):
        hops[hop] = {q: sim.get(f"{hop}_{q}") for q in ("p50", "p99", "p999", "samples", "late", "too_late")
                     if sim.get(f"{hop}_{q}") is not None}
    return {
        "vehicles": n,
        "agent_processes": n - 1,
        "discovery": "discovery server" if server else "simple (loopback profile)",
        "secure": secure,
        "transport": "UDP only" if secure or udp_only else ("shared memory only (shm profile)" if shm
                                                           else "shared memory and UDP (loopback profile)"),
        "dt_s": summary.get("dt_s"),
        "duration_s": duration,
        "latency_us_p50": summary.get("latency_us_p50"),
        "latency_us_p99": summary.get("latency_us_p99"),
        "latency_samples": summary.get("latency_samples"),
        "raw_dds_rtt_us_p50": raw.get("rtt_us_p50"),
        "raw_dds_rtt_us_p99": raw.get("rtt_us_p99"),
        "raw_dds_one_way_us_p50": raw.get("one_way_us_p50"),
        "hops": hops,
        "end_to_end_us_p99_over_raw_rtt_p99": (hops["pose_to_command_us"].get("p99") / raw["rtt_us_p99"])
        if hops["pose_to_command_us"].get("p99") and (raw.get("rtt_us_p99") or 0) > 0 else None,
        "discovery_s": summary.get("discovery_s"),
        "deadline_misses": summary.get("deadline_misses"),
        "samples_rejected": summary.get("samples_rejected"),
        "order_mean": summary.get("order_mean"),
        "d_min_m": summary.get("d_min_m"),
        "unsafe_steps": summary.get("unsafe_steps"),
        "agent_cpu_pct_mean": mean([a["cpu_pct"] for a in agents]),
        "agent_cpu_pct_max": max([a["cpu_pct"] for a in agents], default=None),
        "agent_rss_mb_mean": mean([a["rss_mb"] for a in agents]),
        "agent_rss_mb_max": max([a["rss_mb"] for a in agents], default=None),
        "agents_sampled": len(agents),
        "sets": list(sets),
        "init_box_m": round(max(3.0, box_per_sqrt_n * n ** 0.5), 2),
        "rx_per_agent_median": {k.replace("_samples", "_samples_per_s").replace("_bytes", "_bytes_per_s"): median(v)
                                for k, v in rx.items()},
        "rx_per_agent_max": {k.replace("_samples", "_samples_per_s").replace("_bytes", "_bytes_per_s"): max(v, default=None)
                             for k, v in rx.items()},
        "load_avg_1min_end": os.getloadavg()[0],
    }


def write_results(path, results):
    doc = {"machine": {"cpus": os.cpu_count(), "uname": " ".join(os.uname())},
           "targets": {"end_to_end_us_p99_at_7": 2000, "end_to_end_p99_over_raw_rtt_p99_at_7": 3.0,
                       "too_late_at_20": 0, "deadline_misses_at_50": 0, "agent_cpu_pct_at_7": 1.0,
                       "rss_mb_per_agent": 40},
           "runs": results}
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bin_dir")
    ap.add_argument("--sizes", type=int, nargs="+", default=[7, 20, 50, 100])
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--domain", type=int, default=140)
    ap.add_argument("--secure", action="store_true", help="DDS-Security (flock-swarm --secure, udp_only profile)")
    ap.add_argument("--udp-only", action="store_true", help="the udp_only profile (the plain baseline of --secure)")
    ap.add_argument("--shm", action="store_true", help="the shm profile (shared memory only, no UDP; simple discovery over SHM)")
    ap.add_argument("--server-above", type=int, default=30,
                    help="use a Discovery Server for swarms larger than this")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="SECTION.KEY=VALUE",
                    help="passed to flock-swarm, e.g. dds.cell_size_m=0 (spatial partitions off) or scenario.init_box_m=12")
    ap.add_argument("--box-per-sqrt-n", type=float, default=0.9,
                    help="start box side = this x sqrt(N) m (at least 3 m): a fixed start density")
    ap.add_argument("--out", default="system_bench.json")
    a = ap.parse_args()
    results = []
    with tempfile.TemporaryDirectory(prefix="flock-bench-") as tmp:
        for n in a.sizes:
            print(f"swarm of {n} vehicles ({n - 1} agent processes) for {a.duration:.0f} s ...", flush=True)
            r = run_size(a.bin_dir, n, a.duration, a.domain, tmp,
                         n > a.server_above and not (a.secure or a.udp_only or a.shm),
                         a.secure, a.udp_only, a.sets, a.box_per_sqrt_n, a.shm)
            print(json.dumps(r), flush=True)
            results.append(r)
            write_results(a.out, results)  # after every size: a later failure loses nothing
    print("wrote", a.out)


if __name__ == "__main__":
    sys.exit(main())
