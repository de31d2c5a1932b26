#!/usr/bin/env python3
"""Soak of secure swarms under load (a benchmark writing JSON, not a ctest test; docs/security.md).

With two busy loops loading both cores for the whole run:
  starts:   --starts secure 7-vehicle swarms (flock-swarm --secure, every process started at once,
            no stagger, as drones booting on a LAN), each flown 5 s. A start is *assembled* when
            flock-swarm sent START with every vehicle hearing every other (it exits 1 naming the
            vehicles otherwise). Reported per start: assembled, the time from the last process
            spawned to START (flock-swarm's discovery_s), and the participants re-created to heal
            a stalled handshake (the processes' 'dds_recoveries' plus the monitor's, from its log).
  restarts: one secure 7-vehicle swarm in flight in which agents 3 and 5 are SIGKILLed at the
            same moment and restarted together 2 s later, --restarts times, RESTART_EVERY_S apart
            (two drone computers rebooting together). A restart has *rejoined* when both new
            processes report FLOCKING and hear the 6 other vehicles; reported: the time from the
            restart to that, and the recoveries of the run.
Any process that aborts (Fast DDS 2.9's assertion in PDP::check_remote_participant_liveliness
aborts a peer that sees a participant leave) shows as an unexpected exit in supervisor.json.

usage: secure_soak.py BIN_DIR [--starts 20] [--restarts 10] [--out tests/bench/results/secure_soak.json]
"""
import argparse, glob, json, os, re, shutil, statistics, subprocess, sys, tempfile, time

RESTART_EVERY_S = 30.0
FIRST_RESTART_S = 10.0
REJOIN_WAIT_S = 28.0  # a restart not rejoined by then counts as not rejoined


def busy_loops(n):
    return [subprocess.Popen(["sh", "-c", "while :; do :; done"]) for _ in range(n)]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def recoveries(run):
    n = 0
    for f in glob.glob(os.path.join(run, "status", "*.json")):
        d = load(f) or {}
        n += int(d.get("dds_recoveries", 0) or 0)
    return n


def monitor_recoveries(out_text):
    return len(re.findall(r"re-creating this process's DDS participant", out_text))


def swarm_cmd(bin_dir, run, domain, swarm, duration_s, extra=()):
    return [os.path.join(bin_dir, "flock-swarm"), "--secure", "--vehicles", "7", "--preset", "paper-tuned",
            "--duration", str(duration_s), "--out", run, "--domain", str(domain), "--swarm", swarm,
            "--dds-profile", "udp_only", "--no-plot", "--log-level", "info", "--start-timeout-s", "90", *extra]


def one_start(bin_dir, work, i):
    run = os.path.join(work, f"start-{i:02d}")
    t0 = time.monotonic()
    p = subprocess.run(swarm_cmd(bin_dir, run, 170 + i % 20, f"soak{i}", 5), capture_output=True, text=True)
    out = p.stdout + p.stderr
    summary = load(os.path.join(run, "summary.json")) or {}
    sup = load(os.path.join(run, "supervisor.json")) or {}
    assembled = p.returncode == 0 and "starting without" not in out and "START" in out
    not_assembled = re.findall(r"not assembled: (.*)", out)
    return {
        "start": i,
        "exit_code": p.returncode,
        "assembled": assembled,
        "start_to_assembled_s": summary.get("discovery_s"),
        "recoveries": recoveries(run) + monitor_recoveries(out),
        "unexpected_exits": sup.get("unexpected_exits"),
        "unsafe_steps": summary.get("unsafe_steps"),
        "wall_s": round(time.monotonic() - t0, 1),
        "not_assembled": not_assembled,
    }


def mission_t(text):
    ts = re.findall(r"^t= *([0-9.]+) s", text, re.M)
    return float(ts[-1]) if ts else None


def restarts(bin_dir, work, n):
    run = os.path.join(work, "restarts")
    faults = []
    for k in range(n):
        t = FIRST_RESTART_S + k * RESTART_EVERY_S
        faults += ["--fault", f"{t - 2:g}:kill:3", "--fault", f"{t - 2:g}:kill:5",
                   "--fault", f"{t:g}:restart:3", "--fault", f"{t:g}:restart:5"]
    duration_s = FIRST_RESTART_S + n * RESTART_EVERY_S
    out_path = os.path.join(work, "restarts.out")
    with open(out_path, "w") as out_f:
        p = subprocess.Popen(swarm_cmd(bin_dir, run, 190, "soakr", duration_s, faults), stdout=out_f,
                             stderr=subprocess.STDOUT, text=True)
        results = []
        k = 0
        pending = None  # (k, wall time of the restart, steps of the old processes)
        while p.poll() is None:
            time.sleep(0.2)
            text = open(out_path).read()
            t = mission_t(text)
            st = {a: load(os.path.join(run, "status", a + ".json")) for a in ("agent-3", "agent-5")}
            if pending is None and k < n and t is not None and t >= FIRST_RESTART_S + k * RESTART_EVERY_S - 2:
                # the kill: the killed processes' last step counts, then the restart 2 s later
                old = {a: (s or {}).get("steps", 0) for a, s in st.items()}
                while (mission_t(open(out_path).read()) or 0) < FIRST_RESTART_S + k * RESTART_EVERY_S:
                    time.sleep(0.05)
                pending = (k, time.monotonic(), old)
                k += 1
            if pending is None:
                continue
            kk, t_restart, old_steps = pending
            fresh = all(s is not None and s.get("steps", 0) < old_steps[a] for a, s in st.items())
            back = fresh and all(s.get("mode") == "FLOCKING" and len(s.get("others_alive_ids", [])) == 6
                                 for s in st.values())
            waited = time.monotonic() - t_restart
            if back or waited > REJOIN_WAIT_S:
                results.append({"restart": kk + 1, "rejoined": bool(back),
                                 "restart_to_flocking_s": round(waited, 1) if back else None})
                pending = None
        text = open(out_path).read()
    summary = load(os.path.join(run, "summary.json")) or {}
    sup = load(os.path.join(run, "supervisor.json")) or {}
    return {
        "exit_code": p.returncode,
        "restarts": results,
        "recoveries": recoveries(run) + monitor_recoveries(text),
        "unexpected_exits": sup.get("unexpected_exits"),
        "unsafe_steps": summary.get("unsafe_steps"),
        "d_min_m": summary.get("d_min_m"),
    }


def med(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bin_dir")
    ap.add_argument("--starts", type=int, default=20)
    ap.add_argument("--restarts", type=int, default=10)
    ap.add_argument("--busy-loops", type=int, default=2)
    ap.add_argument("--keep", action="store_true", help="keep the run folders (printed), else they are removed")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "results",
                                                  "secure_soak.json"))
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="flock-soak-")
    loops = busy_loops(a.busy_loops)
    t0 = time.time()
    try:
        starts = []
        for i in range(1, a.starts + 1):
            r = one_start(a.bin_dir, work, i)
            starts.append(r)
            print(f"start {i:2d}: assembled {r['assembled']}, {r['start_to_assembled_s']} s, "
                  f"{r['recoveries']} recoveries, exit {r['exit_code']}", flush=True)
        rs = restarts(a.bin_dir, work, a.restarts) if a.restarts > 0 else None
        if rs:
            for r in rs["restarts"]:
                print(f"restart {r['restart']:2d}: rejoined {r['rejoined']}, {r['restart_to_flocking_s']} s", flush=True)
    finally:
        for p in loops:
            p.kill()
            p.wait()
    ok_starts = [s for s in starts if s["assembled"]]
    result = {
        "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(t0)),
        "duration_s": round(time.time() - t0, 1),
        "busy_loops": a.busy_loops,
        "cpus": os.cpu_count(),
        "starts": {
            "runs": len(starts),
            "assembled": len(ok_starts),
            "start_to_assembled_s_median": med([s["start_to_assembled_s"] for s in ok_starts]),
            "start_to_assembled_s_max": max((s["start_to_assembled_s"] for s in ok_starts), default=None),
            "recoveries_per_start": [s["recoveries"] for s in starts],
            "unexpected_exits": sum(int(s["unexpected_exits"] or 0) for s in starts),
            "unsafe_steps": sum(int(s["unsafe_steps"] or 0) for s in starts),
            "each": starts,
        },
        "restarts": None if rs is None else {
            "runs": len(rs["restarts"]),
            "rejoined": sum(1 for r in rs["restarts"] if r["rejoined"]),
            "restart_to_flocking_s_median": med([r["restart_to_flocking_s"] for r in rs["restarts"]]),
            "restart_to_flocking_s_max": max((r["restart_to_flocking_s"] for r in rs["restarts"]
                                              if r["restart_to_flocking_s"] is not None), default=None),
            **{k: v for k, v in rs.items() if k != "restarts"},
            "each": rs["restarts"],
        },
    }
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    if a.keep:
        print(f"run folders kept in {work}")
    else:
        shutil.rmtree(work, ignore_errors=True)
    print(f"starts: {result['starts']['assembled']}/{result['starts']['runs']} assembled; "
          + ("" if rs is None else f"restarts: {result['restarts']['rejoined']}/{result['restarts']['runs']} rejoined; ")
          + f"written to {a.out}")


if __name__ == "__main__":
    sys.exit(main())
