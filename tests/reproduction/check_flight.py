#!/usr/bin/env python3
"""Checks a `flock-experiment compare --scenario paper-flight --preset experiment` run against the
paper's flight figures as the issue "Hardware bridges" states them, on every seed (not only on
the mean): the flock forms, order >= 0.8 after formation, d_min >= 0.2 m, no unsafe step, and
|d_avg - d_t| <= 5 cm with d_t = 0.6381 m. Reads OUT/mrf-seed*/summary.json.
Usage: check_flight.py OUT [MIN_ORDER]; MIN_ORDER (default 0.8) raises the order bound, e.g. 0.95
for issue 9 item 12 (1 mm of mocap noise: form, order >= 0.95 after formation)."""
import glob
import json
import os
import sys

D_T_M = 0.6381  # the d_t for the experiment table
MIN_ORDER = float(sys.argv[2]) if len(sys.argv) > 2 else 0.8
runs = sorted(glob.glob(os.path.join(sys.argv[1], "mrf-seed*", "summary.json")))
if not runs:
    print(f"FAIL no mrf-seed*/summary.json under {sys.argv[1]}")
    sys.exit(1)
failed = 0
for path in runs:
    s = json.load(open(path))
    formed = s["formation_time_s"] is not None and s["formation_time_s"] >= 0
    checks = [
        ("formed", formed, s["formation_time_s"]),
        ("d_t = 0.6381 m", abs(s["desired_distance_m"] - D_T_M) < 5e-4, s["desired_distance_m"]),
        (f"order >= {MIN_ORDER}", formed and s["order_mean"] >= MIN_ORDER, s["order_mean"]),
        ("d_min >= 0.2 m", s["d_min_m"] >= 0.2, s["d_min_m"]),
        ("no unsafe step", s["unsafe_steps"] == 0, s["unsafe_steps"]),
        ("|d_avg - d_t| <= 5 cm", formed and s["distance_error_m"] <= 0.05, s["distance_error_m"]),
    ]
    bad = [f"{name} ({value})" for name, ok, value in checks if not ok]
    seed = s["seed"]
    print(("FAIL " if bad else "ok   ") + f"seed {seed}: order {s['order_mean']:.3f}, d_min {s['d_min_m']:.3f} m, "
          f"|d_avg - d_t| {100 * s['distance_error_m']:.1f} cm, unsafe {s['unsafe_steps']}"
          + (": " + ", ".join(bad) if bad else ""))
    failed += 1 if bad else 0
print(f"{len(runs) - failed} of {len(runs)} seeds meet the flight figures")
sys.exit(1 if failed else 0)
