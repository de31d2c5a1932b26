#!/usr/bin/env python3
"""The literal reading of the table (t_p = 0.15 s) stalls (algorithm.md §7): MRF followers keep
u = 0, so no seed forms a flock and their effort stays near zero. Checked on comparison.json."""
import json
import sys

m = json.load(open(sys.argv[1]))["controllers"]["mrf"]
checks = [
    ("no seed forms a flock", m["seeds_formed"] == 0, m["seeds_formed"]),
    ("followers barely move: effort < 0.002 m/s^2", m["effort_mean_mps2"] < 0.002, m["effort_mean_mps2"]),
    ("trajectory length < 2 m in 120 s", m["path_length_mean_m"] < 2.0, m["path_length_mean_m"]),
]
failed = 0
for name, ok, value in checks:
    print(("ok   " if ok else "FAIL ") + f"{name}: {value}")
    failed += 0 if ok else 1
print(f"{len(checks) - failed} passed, {failed} failed")
sys.exit(1 if failed else 0)
