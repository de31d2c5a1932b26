#!/usr/bin/env bash
# The 7-vehicle swarm on the UDP-only profile (udp_only) whose transport drops DDS data messages
# every vehicle process sends (Fast DDS test_UDPv4Transport), issue 9 item 13: "Nothing unsafe at
# 10 %; at 30 % the vehicles hold or land rather than collide." Every vehicle counts (d_min over
# all pairs of all 7) and no process dies in either case.
source "$(dirname "$0")/lib.sh"
swarm() {  # swarm PERCENT DURATION_S
  "$BIN/flock-swarm" --vehicles 7 --preset paper-tuned --duration "$2" --out "$WORK/run" --domain $((118 + DOMAIN_SHIFT)) \
    --swarm it-loss --no-plot --log-level warn --dds-profile udp_only --dds-drop-data-percent "$1" \
    > "$WORK/swarm-$1.out" 2>&1 || fail "flock-swarm ($1 % loss) exited $?"
}
VEHICLES='["leader"] + ["agent-%d" % i for i in range(2, 8)]'
CASES=" ${LOSS_CASES:-30 10} "  # which loss cases to fly (dds.cmake registers 30 and 10 apart)

if [[ "$CASES" == *" 30 "* ]]; then
# 30 %: every vehicle holds (link-degraded), then lands; nobody collides on the way.
swarm 30 15
check 'all("dropping 30 % of the DDS data messages" in log(n) for n in ["sim"] + '"$VEHICLES"')' \
  "every vehicle process ran with the lossy transport"
check 's["vehicles"] == 7' "all 7 vehicles observed"
check 'sup["unexpected_exits"] == 0' "no process died"
check 'all(any(e.endswith("-> HOLD (link-degraded)") for e in events(n)) for n in '"$VEHICLES"')' \
  "every vehicle held for the degraded link"
check 'all("link degraded: " in log(n) and "state samples lost over the last" in log(n) for n in '"$VEHICLES"')' \
  "every vehicle logged the loss it measured"
check 'all(st(n)["mode"] in ("LANDING", "LANDED") and st(n)["reason"] == "link-degraded" for n in '"$VEHICLES"')' \
  "every vehicle landed for the degraded link by the end"
check 'min(pair_distances()) >= 0.24' "every pair of the 7 stays >= 0.24 m apart throughout (30 %)"
check 's["unsafe_steps"] == 0' "no unsafe step (30 %)"
check 'print("measured 30 %: d_min_m", s["d_min_m"], "loss at hold", [st(n)["link_degraded_hold_loss_fraction"] for n in '"$VEHICLES"'], "max loss", [st(n)["state_loss_fraction_max"] for n in '"$VEHICLES"']) or True' "report"
mv "$WORK/run" "$WORK/run-30"
fi

if [[ "$CASES" == *" 10 "* ]]; then
# 10 %: nothing unsafe (the issue's requirement), and the flock flies on: order after START >= 0.8
# and the link failsafe does not trip. Whether it also meets the formation criterion (order >= 0.95
# and d_max <= 1.5 d_t held for 5 s) within 40 s is reported, not gated: a fresh-clone run under
# load held order >= 0.95 for 7.5 s with d_max 0.81 m against 0.77 m, three quiet runs formed.
swarm 10 40
check 'all("dropping 10 % of the DDS data messages" in log(n) for n in ["sim"] + '"$VEHICLES"')' \
  "every vehicle process ran with the lossy transport"
check 's["vehicles"] == 7' "all 7 vehicles observed"
check 'sup["unexpected_exits"] == 0' "no process died"
check 'min(pair_distances()) >= 0.24' "every pair of the 7 stays >= 0.24 m apart throughout"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 'sum(float(r["order"]) for r in rows() if r["id"] == "1" and float(r["t_s"]) >= 10) / max(1, sum(1 for r in rows() if r["id"] == "1" and float(r["t_s"]) >= 10)) >= 0.8' \
  "the flock flies together despite the loss (mean order from 10 s on >= 0.8)"
check 'max(float(r["t_s"]) for r in rows()) >= 35' "the run lasted its duration"
check 'not any("link-degraded" in e for n in '"$VEHICLES"' for e in events(n))' "no link-degraded hold at 10 %"
check 'print("measured 10 %: formation_time_s", s["formation_time_s"], "order_mean", s["order_mean"], "d_min_m", s["d_min_m"], "unsafe", s["unsafe_steps"], "max loss", [st(n)["state_loss_fraction_max"] for n in '"$VEHICLES"']) or True' "report"
fi
