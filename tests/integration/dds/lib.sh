# Shared helpers of the DDS integration tests (sourced). Each test runs real processes on
# loopback DDS in its own domain and asserts on the files they write (summary.json, status/*.json,
# supervisor.json, logs). Expected values come from the issue and the architecture, not the code.
set -euo pipefail
BIN="${1:?usage: $0 BIN_DIR WORK_DIR}"
WORK="${2:?usage: $0 BIN_DIR WORK_DIR}"
SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
# Each test has its own domain (101..); FLOCK_TEST_DOMAIN_SHIFT moves them all, so that two
# checkouts can run the suite side by side on one machine without hearing each other.
DOMAIN_SHIFT="${FLOCK_TEST_DOMAIN_SHIFT:-0}"
rm -rf "$WORK"
mkdir -p "$WORK"
PIDS=()
# cleanup: SIGTERM to every process, then SIGKILL (named on stderr) to any still running 5 s
# later, so one process that hangs in shutdown shows up in the log instead of as a test timeout.
cleanup() {
  local p end=$((SECONDS + 5))
  for p in "${PIDS[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null || true; done
  for p in "${PIDS[@]:-}"; do
    [ -n "$p" ] || continue
    while kill -0 "$p" 2>/dev/null && [ $SECONDS -lt $end ]; do sleep 0.1; done
    if kill -0 "$p" 2>/dev/null; then
      echo "cleanup: pid $p ($(tr '\0' ' ' < /proc/$p/cmdline 2>/dev/null | cut -c1-80)) still running 5 s after SIGTERM: killed" >&2
      kill -9 "$p" 2>/dev/null || true
    fi
  done
  wait 2>/dev/null || true
}
trap cleanup EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

# json FILE KEY: prints a top-level value of a JSON file.
json() { python3 -c 'import json,sys; v=json.load(open(sys.argv[1])).get(sys.argv[2]); print("null" if v is None else v)' "$1" "$2"; }

# check PYTHON_EXPR MESSAGE: evaluates with `s` = summary.json, `sup` = supervisor.json,
# `st(name)` = status/NAME.json, `fs` = failsafe params of the preset.
check() {
  FLOCK_BIN="$BIN" python3 - "$WORK/run" "$SRC" "$1" "$2" <<'PY'
import json, os, sys
run, src, expr, msg = sys.argv[1:5]
def load(p):
    with open(p) as f: return json.load(f)
s = load(os.path.join(run, "summary.json")) if os.path.exists(os.path.join(run, "summary.json")) else {}
sup = load(os.path.join(run, "supervisor.json")) if os.path.exists(os.path.join(run, "supervisor.json")) else {}
def st(name): return load(os.path.join(run, "status", name + ".json"))
def events(name): return [e["text"] for e in st(name)["events"]]
def log(name): return open(os.path.join(run, "logs", name + ".log")).read()
# Failsafe times as the processes resolve them (the preset over the defaults): flock-ctl config.
import subprocess
_keys = ["pose_timeout_s", "land_after_s", "leader_timeout_s", "neighbour_timeout_s"]
_out = subprocess.run([os.path.join(os.environ["FLOCK_BIN"], "flock-ctl"), "config", "--preset",
                       os.environ.get("PRESET", "paper-tuned")] + [a for k in _keys for a in ("--get", "failsafe." + k)],
                      check=True, capture_output=True, text=True).stdout.split()
fs = {k: float(v) for k, v in zip(_keys, _out)}
def rows():
    import csv
    with open(os.path.join(run, "timeseries.csv")) as f: return list(csv.DictReader(f))
def pair_distances(exclude=(), until_t=float("inf")):
    import collections, math
    frames = collections.defaultdict(list)
    for r in rows():
        if float(r["t_s"]) <= until_t and int(r["id"]) not in exclude:
            frames[r["t_s"]].append((float(r["px_m"]), float(r["py_m"]), float(r["pz_m"])))
    out = [math.dist(a, b) for f in frames.values() for i, a in enumerate(f) for b in f[i + 1:]]
    return out or [float("inf")]
def echoed(name):
    """Samples a `flock-ctl echo pose|state > WORK/NAME` printed, in arrival order: dicts with id,
    stamp_s, p (x, y, z) and, for states, mode and v."""
    import re
    out = []
    pat = re.compile(r"(pose|state) id (\d+) (?:\S+ (\S+) )?stamp (-?\d+) p \(([^)]*)\)(?: v \(([^)]*)\))?")
    for line in open(os.path.join(os.path.dirname(run), name)):
        m = pat.match(line)
        if not m: continue
        d = {"id": int(m.group(2)), "mode": m.group(3), "stamp_s": int(m.group(4)) * 1e-9,
             "p": tuple(float(x) for x in m.group(5).split(","))}
        if m.group(6): d["v"] = tuple(float(x) for x in m.group(6).split(","))
        out.append(d)
    return out
LANDED_Z_M = 0.15  # a pose this low is an airframe on the ground (docs/failsafes.md)
def pose_pairs(name="pose.txt"):
    """(stamp_s, distance, id_a, id_b) of every pair of airborne vehicles (z > LANDED_Z_M) in each
    burst of poses the sim published (one burst per pose tick: a new burst starts when an id repeats)."""
    import math
    out, burst = [], {}
    def close():
        f = [(i, q) for i, q in burst.items() if q["p"][2] > LANDED_Z_M]
        for k, (i, a) in enumerate(f):
            for j, b in f[k + 1:]:
                out.append((a["stamp_s"], math.dist(a["p"], b["p"]), i, j))
    for q in echoed(name):
        if q["id"] in burst:
            close()
            burst = {}
        burst[q["id"]] = q
    close()
    return out
ok = eval(expr)
print(("ok:   " if ok else "FAIL: ") + msg + "   [" + expr + "]")
sys.exit(0 if ok else 1)
PY
}
