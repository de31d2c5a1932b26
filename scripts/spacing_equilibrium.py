#!/usr/bin/python3
"""Where the pair potentials alone would put the flock, under both neighbour rules.

Each follower descends the gradient of its own summed attraction-repulsion energy
sum_j Psi_a(|p_i - p_j|) over its neighbour set (recomputed every iteration); the leader stays
put. No input, velocity or alignment cost takes part, so this is the spacing the potentials ask
for. Experiment table (a 8, b 10, k_a 1.5 m, k_r 0.27 m, k = 2, 5 vehicles) by default; seeded
random starts in a 3 m box. Prints d_avg (mean nearest-neighbour distance, the paper's d^avg) per start.

  /usr/bin/python3 scripts/spacing_equilibrium.py [--table experiment|sim] [--starts N]
--table sim uses the simulation table (k_r 0.2 m, k = 3, 7 vehicles).
"""
import argparse
import math

import numpy as np

A, B, K_A = 8.0, 10.0, 1.5
K_R = 0.27  # experiment table; --table sim sets 0.2


def slope(d):
    """dPsi_a/dd: > 0 attracts, < 0 repels."""
    return A / K_A * np.exp(-d / K_A) - B / K_R * np.exp(-d / K_R)


def neighbours(p, i, k, leader_within_k):
    d = np.linalg.norm(p - p[i], axis=1)
    d[i] = d[0] = np.inf  # self and the leader are not among the k nearest followers
    followers = list(np.argsort(d)[: (k - 1 if leader_within_k else k)])
    return followers + [0]


def settle(p, k, leader_within_k, iterations=20000, step=0.01):
    p = p.copy()
    for _ in range(iterations):
        g = np.zeros_like(p)
        for i in range(1, len(p)):
            for j in neighbours(p, i, k, leader_within_k):
                r = p[j] - p[i]
                d = np.linalg.norm(r)
                g[i] += slope(d) * r / d
        p += step * g
    return p


def d_avg(p):
    d = np.linalg.norm(p[:, None] - p[None], axis=2)
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1).mean()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=6)
    ap.add_argument("--table", choices=("experiment", "sim"), default="experiment")
    args = ap.parse_args()
    global K_R
    K_R, args.vehicles, args.k = (0.27, 5, 2) if args.table == "experiment" else (0.2, 7, 3)
    D_T = math.log((B / K_R) / (A / K_A)) / (1 / K_R - 1 / K_A)
    rng = np.random.default_rng(0)
    starts = [rng.uniform(-1.5, 1.5, (args.vehicles, 2)) for _ in range(args.starts)]
    for p in starts:
        p[0] = 0.0
    print("%s table: d_t = %.4f m, %d vehicles, k = %d" % (args.table, D_T, args.vehicles, args.k))
    for rule, within in (("k nearest followers + the leader (spec)", False),
                         ("the leader within the k (paper's wording)", True)):
        values = [d_avg(settle(p, args.k, within)) for p in starts]
        print("%-42s d_avg %s m  (mean %.3f, d_t - mean %.1f cm)" % (
            rule, " ".join("%.3f" % v for v in values), np.mean(values), 100 * (D_T - np.mean(values))))


if __name__ == "__main__":
    main()
