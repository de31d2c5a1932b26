#!/usr/bin/env bash
# The 7-vehicle swarm on the UDP-only profile (udp_only) whose transport drops 10 % of the DDS data
# messages every vehicle process sends (Fast DDS test_UDPv4Transport): nothing unsafe. Every
# vehicle counts (d_min over all pairs of all 7), no process dies, and the flock still forms.
source "$(dirname "$0")/lib.sh"
"$BIN/flock-swarm" --vehicles 7 --preset paper-tuned --duration 40 --out "$WORK/run" --domain $((118 + DOMAIN_SHIFT)) \
  --swarm it-loss --no-plot --log-level warn --dds-profile udp_only --dds-drop-data-percent 10 \
  > "$WORK/swarm.out" 2>&1 || fail "flock-swarm exited $?"
check 'all("dropping 10 % of the DDS data messages" in log(n) for n in ["sim", "leader"] + ["agent-%d" % i for i in range(2, 8)])' \
  "every vehicle process ran with the lossy transport"
check 's["vehicles"] == 7' "all 7 vehicles observed"
check 'sup["unexpected_exits"] == 0' "no process died"
check 'min(pair_distances()) >= 0.24' "every pair of the 7 stays >= 0.24 m apart throughout"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 's["formation_time_s"] is not None' "the flock forms despite the loss"
check 'max(float(r["t_s"]) for r in rows()) >= 35' "the run lasted its duration"
check 'print("measured: order_mean", s["order_mean"], "d_min_m", s["d_min_m"], "unsafe", s["unsafe_steps"], "deadline misses", sum(st("agent-%d" % i)["deadline_misses"] for i in range(2, 8)) + st("leader")["deadline_misses"]) or True' "report"
