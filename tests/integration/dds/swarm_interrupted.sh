#!/usr/bin/env bash
# SIGTERM of flock-swarm mid-run (issue 9, item 9): every process it started is stopped before the
# plots are drawn, summary.json (written atomically) says the run was interrupted, and a second run
# into the same --out is refused unless --force.
source "$(dirname "$0")/lib.sh"
D=$((115 + DOMAIN_SHIFT))
N=3
OUT="$WORK/run"
# A stand-in for python3 + plot_run.py: it records the processes still running under flock-swarm.
cat > "$WORK/fake_plot.sh" <<'SH'
#!/usr/bin/env bash
swarm=$(awk '{print $4}' /proc/$PPID/stat)
for s in /proc/[0-9]*/stat; do
  read -r pid comm _ ppid _ < "$s" 2>/dev/null || continue
  [ "$ppid" = "$swarm" ] && [ "$pid" != "$PPID" ] && echo "$pid $comm"
done > "$FAKE_PLOT_SAW"
touch "$FAKE_PLOT_SAW.done"
SH
chmod +x "$WORK/fake_plot.sh"
FLOCK_PYTHON="$WORK/fake_plot.sh" FAKE_PLOT_SAW="$WORK/plot_saw.txt" \
  "$BIN/flock-swarm" --vehicles $N --preset paper-tuned --duration 60 --out "$OUT" --domain $D \
  --swarm it-interrupted --log-level info > "$WORK/swarm.out" 2>&1 &
SWARM=$!
PIDS+=($SWARM)
for _ in $(seq 300); do grep -q "^t= *4.0 s" "$WORK/swarm.out" 2>/dev/null && break; sleep 0.1; done
grep -q "^t= *4.0 s" "$WORK/swarm.out" || fail "no progress line t=4.0 s: $(tail -5 "$WORK/swarm.out")"
kill -TERM $SWARM
rc=0
wait $SWARM || rc=$?
[ $rc -eq 0 ] || fail "flock-swarm exited $rc after SIGTERM: $(tail -5 "$WORK/swarm.out")"
[ -e "$WORK/plot_saw.txt.done" ] || fail "the plot step did not run"
[ ! -s "$WORK/plot_saw.txt" ] || fail "processes still ran while the plots were drawn: $(cat "$WORK/plot_saw.txt")"
echo "ok:   no started process was running when the plots were drawn"
check 's["interrupted"] is True' "summary.json says the run was interrupted"
check 'sup["interrupted"] is True' "supervisor.json says the run was interrupted"
check 'all(c["last_exit"] == "exit 0" for c in sup["children"]) and len(sup["children"]) == 1 + '$N \
  "sim and every vehicle ended cleanly on the supervisor's SIGTERM"
check 'max(float(r["t_s"]) for r in rows()) >= 3.0 and {r["id"] for r in rows()} == {str(i) for i in range(1, '$N' + 1)}' \
  "timeseries.csv holds the run up to the stop, every vehicle"
check 'not any(f.endswith(".tmp") for f in os.listdir(run))' "no temporary file left in the run folder"

# The folder now holds a run: a second one is refused, naming the folder, and changes nothing.
before=$(md5sum "$OUT/summary.json" "$OUT/timeseries.csv")
rc=0
timeout 20 "$BIN/flock-swarm" --vehicles $N --preset paper-tuned --duration 5 --out "$OUT" --domain $D \
  --swarm it-interrupted --no-plot > "$WORK/second.out" 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "a second run into the same --out exited $rc (expected 2)"
grep -q "run folder '$OUT' holds an earlier run" "$WORK/second.out" || fail "no clear refusal: $(cat "$WORK/second.out")"
[ "$before" = "$(md5sum "$OUT/summary.json" "$OUT/timeseries.csv")" ] || fail "the refused run changed the folder"
echo "ok:   a second run into the same --out is refused (exit 2) and leaves it as it was"
# --force replaces it (an attached monitor of nobody, which --allow-missing 2 lets start: no process, 1 s).
timeout 30 "$BIN/flock-swarm" --attach --vehicles 2 --start-timeout-s 1 --allow-missing 2 --duration 1 --out "$OUT" --domain $D \
  --swarm it-interrupted-nobody --no-plot --force > "$WORK/forced.out" 2>&1 || fail "--force run failed: $(cat "$WORK/forced.out")"
check 's["interrupted"] is False and s["vehicles"] == 0' "--force replaced the earlier run's summary"
check 'len(rows()) == 0' "--force replaced the earlier run's time series"
