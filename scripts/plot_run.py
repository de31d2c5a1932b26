#!/usr/bin/env python3
"""Paper-style figures for one run folder (timeseries.csv written by flock-experiment or
flock-swarm): trajectories with neighbour links, order, d_min/d_avg/d_max against d_t, control
effort and trajectory lengths. Uses Debian's python3-matplotlib; writes PNGs beside the CSV."""
import argparse
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    steps = defaultdict(dict)  # t -> id -> row
    metrics = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t = float(row["t_s"])
            vid = int(row["id"])
            steps[t][vid] = row
            metrics[t] = row
    return steps, metrics


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("run_dir")
    ap.add_argument("--dt-target", type=float, default=None, help="desired distance d_t in m")
    args = ap.parse_args()
    csv_path = os.path.join(args.run_dir, "timeseries.csv")
    if not os.path.exists(csv_path):
        sys.exit(f"plot_run.py: no timeseries.csv in {args.run_dir}")
    steps, metrics = load(csv_path)
    times = sorted(steps)
    if not times:
        sys.exit("plot_run.py: timeseries.csv has no rows")
    ids = sorted({vid for t in times for vid in steps[t]})
    leader_ids = {vid for t in times for vid, r in steps[t].items() if r["role"] == "leader"}
    colors = plt.cm.tab10.colors

    # Trajectories with neighbour links at a few instants.
    fig, ax = plt.subplots(figsize=(8, 6))
    for k, vid in enumerate(ids):
        xs = [float(steps[t][vid]["px_m"]) for t in times if vid in steps[t]]
        ys = [float(steps[t][vid]["py_m"]) for t in times if vid in steps[t]]
        style = "-" if vid not in leader_ids else "--"
        ax.plot(xs, ys, style, color=colors[k % 10], lw=1.2, label=f"UAV {vid}" + (" (leader)" if vid in leader_ids else ""))
    snapshots = [times[int(i * (len(times) - 1) / 4)] for i in range(5)]
    for t in snapshots:
        frame = steps[t]
        for vid, row in frame.items():
            px, py = float(row["px_m"]), float(row["py_m"])
            ax.plot(px, py, "o", color=colors[ids.index(vid) % 10], ms=4)
            for nb in filter(None, row["neighbours"].split("|")):
                nb = int(nb)
                if nb in frame:
                    ax.plot([px, float(frame[nb]["px_m"])], [py, float(frame[nb]["py_m"])], "-", color="0.6", lw=0.5)
        ax.annotate(f"t={t:.0f}s", (float(frame[ids[0]]["px_m"]), float(frame[ids[0]]["py_m"]) + 0.3), fontsize=7)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=7, loc="best")
    ax.set_title("Trajectories; neighbour links at five instants")
    fig.tight_layout()
    fig.savefig(os.path.join(args.run_dir, "trajectories.png"), dpi=120)
    plt.close(fig)

    # Order.
    fig, ax = plt.subplots(figsize=(8, 3))
    ax.plot(times, [float(metrics[t]["order"]) for t in times], lw=1)
    ax.set_ylim(min(0.0, min(float(metrics[t]["order"]) for t in times)), 1.05)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("order")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.run_dir, "order.png"), dpi=120)
    plt.close(fig)

    # Distances.
    fig, ax = plt.subplots(figsize=(8, 3))
    for key, label in (("d_min_m", "d_min"), ("d_avg_m", "d_avg"), ("d_max_m", "d_max")):
        ax.plot(times, [float(metrics[t][key]) for t in times], lw=1, label=label)
    if args.dt_target:
        ax.axhline(args.dt_target, color="k", ls=":", lw=1, label=f"d_t = {args.dt_target:.4f} m")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("distance (m)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.run_dir, "distances.png"), dpi=120)
    plt.close(fig)

    # Control effort of the followers.
    fig, ax = plt.subplots(figsize=(8, 3))
    followers = [vid for vid in ids if vid not in leader_ids]
    means = []
    for vid in followers:
        u = [math.hypot(float(steps[t][vid]["ux_mps2"]), float(steps[t][vid]["uy_mps2"]), float(steps[t][vid]["uz_mps2"]))
             for t in times if vid in steps[t]]
        means.append(sum(u) / max(1, len(u)))
        ax.plot([t for t in times if vid in steps[t]], u, lw=0.6, color=colors[ids.index(vid) % 10], label=f"UAV {vid}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|u| (m/s²)")
    if means:
        ax.set_title(f"control effort; followers' mean u_avg = {sum(means) / len(means):.4f} m/s²")
    ax.legend(fontsize=6, ncol=3)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.run_dir, "effort.png"), dpi=120)
    plt.close(fig)

    # Trajectory lengths.
    fig, ax = plt.subplots(figsize=(6, 3))
    lengths = []
    for vid in ids:
        pts = [(float(steps[t][vid]["px_m"]), float(steps[t][vid]["py_m"]), float(steps[t][vid]["pz_m"]))
               for t in times if vid in steps[t]]
        lengths.append(sum(math.dist(a, b) for a, b in zip(pts, pts[1:])))
    ax.bar([str(v) for v in ids], lengths, color=[colors[ids.index(v) % 10] for v in ids])
    ax.set_xlabel("UAV")
    ax.set_ylabel("trajectory length (m)")
    fig.tight_layout()
    fig.savefig(os.path.join(args.run_dir, "path_length.png"), dpi=120)
    plt.close(fig)
    print(f"plot_run.py: wrote 5 figures into {args.run_dir}")


if __name__ == "__main__":
    main()
