#!/usr/bin/env python3
"""Checks a comparison.json from `flock-experiment compare` against the paper's claims as the
issue states them (algorithm.md §10): MRF order_mean >= 0.98, every seed formed, d_min >= 0.24 m
and no unsafe step for both controllers on every seed, effort ratio >= 4.3."""
import json
import sys

data = json.load(open(sys.argv[1]))
c = data["controllers"]
checks = [
    ("MRF order_mean >= 0.98", c["mrf"]["order_mean"] >= 0.98, c["mrf"]["order_mean"]),
    ("MRF: every seed forms", c["mrf"]["seeds_formed"] == c["mrf"]["seeds"], c["mrf"]["seeds_formed"]),
    ("Vasarhelyi: every seed forms", c["vasarhelyi"]["seeds_formed"] == c["vasarhelyi"]["seeds"],
     c["vasarhelyi"]["seeds_formed"]),
    ("MRF d_min >= 0.24 m on every seed", c["mrf"]["worst_d_min_m"] >= 0.24, c["mrf"]["worst_d_min_m"]),
    ("Vasarhelyi d_min >= 0.24 m on every seed", c["vasarhelyi"]["worst_d_min_m"] >= 0.24,
     c["vasarhelyi"]["worst_d_min_m"]),
    ("MRF: no unsafe step", c["mrf"]["max_unsafe_steps"] == 0, c["mrf"]["max_unsafe_steps"]),
    ("Vasarhelyi: no unsafe step", c["vasarhelyi"]["max_unsafe_steps"] == 0, c["vasarhelyi"]["max_unsafe_steps"]),
    ("effort ratio Vasarhelyi/MRF >= 4.3", data["effort_ratio_vasarhelyi_over_mrf"] >= 4.3,
     data["effort_ratio_vasarhelyi_over_mrf"]),
]
failed = 0
for name, ok, value in checks:
    print(("ok   " if ok else "FAIL ") + f"{name}: {value}")
    failed += 0 if ok else 1
print(f"{len(checks) - failed} passed, {failed} failed")
sys.exit(1 if failed else 0)
