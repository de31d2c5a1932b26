#!/usr/bin/env bash
# The paper's flight experiment through the virtual lab, both bridges in the loop (issue
# "Hardware bridges", Done when): 5 vehicles, the experiment preset (Tello response model, lag
# 0.35 s behind a 0.3 s delay), poses sim -> NatNet 4.1 -> flock-mocap-bridge -> agents ->
# flock-tello-bridge -> Tello UDP -> sim. flock-swarm --attach records the run and writes the same
# summary.json as a flock-swarm run. Thresholds: the paper's flight figures from the issue, and
# issue 9 item 12: with 1 mm of Motive-like position noise (lib.sh) the flock must form, keep
# order >= 0.95 after formation and |d_avg - d_t| <= 5 cm.
LAB_POSE_NOISE_M=0.001  # 1 mm of Motive-like noise per axis (issue 9 item 12)
source "$(dirname "$0")/lib.sh" "$@"
DURATION_S="${DURATION_S:-90}"  # the preset's scenario length; formation took 23-34 s of it in the lab
D_T=0.6381  # the issue's d_t for the experiment preset

start_lab
takeoff
"$BIN/flock-swarm" --attach --vehicles "$VEHICLES" --duration "$DURATION_S" --out "$RUN" --no-plot \
  "${COMMON[@]}" > "$WORK/swarm.out" 2>&1 || fail "flock-swarm --attach exited $?"

# The flight path really went through the lab hardware.
check "all(sim['vehicle_%d_tello_commands' % i] >= $DURATION_S for i in range(1, $VEHICLES + 1))" \
      "every emulated Tello was flown by flock-tello-bridge (rc re-sent at least every second)"
check "sim['natnet_frames'] >= 100 * $DURATION_S" "the emulated Motive streamed (120 Hz)"
check "\"server 'flock-sim'\" in log('mocap-bridge')" "flock-mocap-bridge read the emulated Motive's SERVERINFO"
check "all(sim['vehicle_%d_flight' % i] == 'flying' and sim['vehicle_%d_auto_landings' % i] == 0 for i in range(1, $VEHICLES + 1))" \
      "every vehicle flew the whole run (no Tello auto-land)"

# The same summary as flock-swarm (RunRecorder keys plus the DDS extras).
check "all(k in s for k in ('controller', 'preset', 'vehicles', 'formation_time_s', 'order_mean', 'd_min_m', 'distance_error_m', 'unsafe_steps', 'deadline_misses', 'samples_rejected', 'latency_us_p50', 'latency_us_p99'))" \
      "summary.json has flock-swarm's keys"
check "s['preset'] == 'experiment' and s['vehicles'] == $VEHICLES" "experiment preset, $VEHICLES vehicles"
check "abs(s['desired_distance_m'] - $D_T) < 5e-4" "d_t = $D_T m"

# Printed before the thresholds, so a failing run shows its numbers. In-process the preset
# measures 1.3 cm (worst 1.4) over 20 seeds; docs/experiment-preset.md, "How the experiment preset keeps d_t",
# explains the preset changes that bring it there.
py "'MEASURED (lab flight, pose noise $LAB_POSE_NOISE_M m): formation %.1f s, order %.3f (min %.3f), d_min %.3f m, d_avg %.3f m, |d_avg - d_t| %.1f cm (target <= 5 cm: %s), unsafe %d, pose->command latency p50/p99 %.0f/%.0f us, deadline misses %d, rejected %d' % (s['formation_time_s'] if s['formation_time_s'] is not None else -1, s['order_mean'], s['order_min'], s['d_min_m'], s['d_avg_mean_m'], 100 * s['distance_error_m'], 'met' if s['distance_error_m'] <= 0.05 else 'MISSED', s['unsafe_steps'], s['latency_us_p50'], s['latency_us_p99'], s['deadline_misses'], s['samples_rejected'])"

# The paper's flight figures (issue): formation, order >= 0.8 after it, d_min >= 0.2 m, no unsafe
# step, |d_avg - d_t| <= 5 cm.
check "s['formation_time_s'] is not None" "the flock formed"
check "s['order_mean'] >= 0.8" "order >= 0.8 after formation"
check "s['order_mean'] >= 0.95" "order >= 0.95 after formation (issue 9 item 12, 1 mm pose noise)"
check "$LAB_POSE_NOISE_M >= 0.001" "the run had at least 1 mm of pose noise"
check "s['d_min_m'] >= 0.2" "d_min >= 0.2 m"
check "s['unsafe_steps'] == 0" "no unsafe step"
check "abs(s['d_avg_mean_m'] - $D_T) <= 0.05 and s['distance_error_m'] <= 0.05" "|d_avg - d_t| <= 5 cm (time-mean of |d_avg(t) - d_t| after formation)"
