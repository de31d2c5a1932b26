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

# expect NAME CODE TEXT CMD...: CMD (up to 30 s) exits CODE and prints TEXT; its output is kept in
# WORK/NAME.txt. For start-up errors, which must name the bad value.
expect() {
  local name="$1" code="$2" text="$3"
  shift 3
  set +e
  timeout 30 "$@" > "$WORK/$name.txt" 2>&1
  local rc=$?
  set -e
  grep -qF -- "$text" "$WORK/$name.txt" || { cat "$WORK/$name.txt"; fail "$name: no message '$text'"; }
  [ "$rc" -eq "$code" ] || { cat "$WORK/$name.txt"; fail "$name: exit $rc, expected $code"; }
  echo "ok:   $name: exit $rc, '$text'"
}

# json FILE KEY: prints a top-level value of a JSON file.
json() { python3 -c 'import json,sys; v=json.load(open(sys.argv[1])).get(sys.argv[2]); print("null" if v is None else v)' "$1" "$2"; }

# check PYTHON_EXPR MESSAGE: evaluates with `s` = summary.json, `sup` = supervisor.json,
# `st(name)` = status/NAME.json, `events(name)`, `log(name)` = logs/NAME.log, `fs` = failsafe
# params of the preset, `mtime(name)` = when status/NAME.json was last rewritten (wall s),
# `out(name)` = the text of WORK/NAME (a process's captured output).
check() { _evaluate check 0 "$1" "$2"; }
# value PYTHON_EXPR: prints its value (as in check), or None if a file it reads is not there yet.
value() { _evaluate value 0 "$1" ""; }

# wait_for PYTHON_EXPR TIMEOUT_S MESSAGE: polls PYTHON_EXPR (as in check) every 0.1 s until it is
# true; after TIMEOUT_S fails with MESSAGE and what it waited for. A file that is missing or not
# yet written counts as false while waiting.
wait_for() { echo "wait: $3 (up to $2 s, at ${SECONDS} s)"; _evaluate wait "$2" "$1" "$3"; }

# wait_rewritten NAME...: waits (up to 10 s) until every status/NAME.json has been rewritten after
# this call (the processes rewrite theirs twice a second), so a check reads a state from after
# what the test just did, not one written before it.
wait_rewritten() {
  local t names
  t=$(date +%s.%N)
  names=$(printf "'%s'," "$@")
  wait_for "all(mtime(n) > $t for n in ($names))" 10 "status files rewritten after now: $*"
}

# wait_flocking NAME... TIMEOUT_S: waits until the status file of every NAME (leader, agent-N)
# shows FLOCKING: the swarm flies its mission, which a test's fault or command must meet.
wait_flocking() {
  local timeout_s="${*: -1}" names
  names=$(printf "'%s'," "${@:1:$#-1}")
  wait_for "all(st(n)['mode'] == 'FLOCKING' for n in ($names))" "$timeout_s" "every vehicle flocks: ${*:1:$#-1}"
}

# wait_assembled (../common/assembly.sh), shared with the lab tests.
source "$SRC/tests/integration/common/assembly.sh"

# wait_mission_t T_S TIMEOUT_S: waits for flock-swarm's progress line t=T_S s in WORK/swarm.out:
# T_S s of mission since START, the moment a test's fault or command is designed to meet (a
# formed flock, a travelling leader). Not a guess at readiness: the mission time is the parameter.
wait_mission_t() {
  wait_for "any(float(t) >= $1 for t in re.findall(r'^t= *([0-9.]+) s', out('swarm.out'), re.M))" "$2" "the mission reached t = $1 s (flock-swarm's progress line)"
}

# assert_no_error_lines PATH...: fails, printing them, if a file under PATH (a folder of logs, a
# captured output) holds an error line: spdlog's "[error]" or "[critical]", or Fast DDS's
# "[<CATEGORY> Error]" (its log consumer writes these to the process's stdout, which flock-swarm
# puts in logs/NAME.log). A normal run logs none: an error line is only for a real error.
assert_no_error_lines() {
  local p hits
  for p in "$@"; do [ -e "$p" ] || fail "assert_no_error_lines: no $p"; done
  hits=$(grep -rIHnE '\[(error|critical)\]| Error\]' "$@" | cut -c1-400) || true
  if [ -n "$hits" ]; then
    echo "error lines in a normal run ($(wc -l <<< "$hits") in all, the first 40):" >&2
    head -n 40 <<< "$hits" >&2
    fail "a normal run logged error lines (under $*)"
  fi
  echo "ok:   no error line in $*"
}

_evaluate() {
  FLOCK_BIN="$BIN" python3 - "$WORK/run" "$SRC" "$1" "$2" "$3" "$4" <<'PY'
import json, math, os, re, sys, time
run, src, how, timeout_s, expr, msg = sys.argv[1:7]
def load(p):
    with open(p) as f: return json.load(f)
def opt(p): return load(p) if os.path.exists(p) else {}
def st(name): return load(os.path.join(run, "status", name + ".json"))
def mtime(name): return os.stat(os.path.join(run, "status", name + ".json")).st_mtime
def events(name): return [e["text"] for e in st(name)["events"]]
def log(name): return open(os.path.join(run, "logs", name + ".log")).read()
def out(name): return open(os.path.join(os.path.dirname(run), name)).read()  # WORK/NAME
# Failsafe times as the processes resolve them (the preset over the defaults): flock-ctl config.
fs = {}
if "fs[" in expr:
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
def commands(name):
    """Velocity commands a `flock-ctl echo velocity_command > WORK/NAME` printed: (id, mode, v)."""
    import re
    pat = re.compile(r"command id (\d+) (\S+) v\* \(([^)]*)\)")
    return [(int(m.group(1)), m.group(2), tuple(float(x) for x in m.group(3).split(",")))
            for m in map(pat.match, open(os.path.join(os.path.dirname(run), name))) if m]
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
if how == "value":
    try:
        s, sup = opt(os.path.join(run, "summary.json")), opt(os.path.join(run, "supervisor.json"))
        print(eval(expr))
    except (OSError, ValueError, KeyError, TypeError):
        print(None)
    sys.exit(0)
if how == "check":
    s, sup = opt(os.path.join(run, "summary.json")), opt(os.path.join(run, "supervisor.json"))
    ok = eval(expr)
    print(("ok:   " if ok else "FAIL: ") + msg + "   [" + expr + "]")
    sys.exit(0 if ok else 1)
end = time.monotonic() + float(timeout_s)
while True:
    try:
        s, sup = opt(os.path.join(run, "summary.json")), opt(os.path.join(run, "supervisor.json"))
        if eval(expr): sys.exit(0)
    except (OSError, ValueError, KeyError, TypeError):
        pass  # not written yet
    if time.monotonic() >= end:
        print("FAIL: " + msg + " (waited " + timeout_s + " s for: " + expr + ")", file=sys.stderr)
        sys.exit(1)
    time.sleep(0.1)  # the poll period of a bounded wait
PY
}
