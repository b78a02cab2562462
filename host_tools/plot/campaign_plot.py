#!/usr/bin/python3
"""Distributions of a robustness campaign side by side, one panel per figure, one box per controller.

sigma: true pose minus reference (as in Table 1); sigma seen: the pose the controller measured (odometry over
the bus) minus reference, i.e. without the odometry's drift.

Usage: /usr/bin/python3 host_tools/plot/campaign_plot.py runs.csv campaign.png

runs.csv is the per-run CSV of `diffbot-sim --campaign FILE --csv runs.csv`. Boxes span the quartiles,
whiskers the 5th and 95th percentiles, dots the runs beyond them; failed runs are counted in the titles.
Runs with a non-finite figure are left out of that figure's box (and counted as failures).
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [
    ("std_x", "sigma x [m]", True),
    ("std_y", "sigma y [m]", True),
    ("std_theta", "sigma theta [rad]", True),
    ("seen_std_x", "sigma x seen [m]", True),
    ("seen_std_y", "sigma y seen [m]", True),
    ("seen_std_theta", "sigma theta seen [rad]", True),
    ("saturation_fraction", "saturated ticks [%]", False),
    ("mean_abs_du", "mean |du| [V]", True),
    ("goal_error", "goal error [m]", True),
]


def read_runs(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    if not rows:
        fail(f"{path} has no runs")
    missing = [k for k, _, _ in PANELS if k not in rows[0]] + [k for k in ("controller", "failed") if k not in rows[0]]
    if missing:
        fail(f"{path} lacks the columns {', '.join(missing)}")
    return rows


def fail(message):
    print(f"campaign_plot: {message}", file=sys.stderr)
    sys.exit(2)


def main(argv):
    if len(argv) != 3:
        print("usage: campaign_plot.py runs.csv campaign.png", file=sys.stderr)
        return 2
    rows = read_runs(argv[1])
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    failures = {c: sum(1 for r in rows if r["controller"] == c and r["failed"] == "1") for c in controllers}
    runs = {c: sum(1 for r in rows if r["controller"] == c) for c in controllers}

    cols = (len(PANELS) + 1) // 2
    fig, axes = plt.subplots(2, cols, figsize=(3.0 * cols, 7.5))
    axes = axes.flatten()
    for ax in axes[len(PANELS):]:
        ax.axis("off")
    for ax, (key, label, log) in zip(axes, PANELS):
        data = []
        for c in controllers:
            v = [float(r[key]) for r in rows if r["controller"] == c]
            v = [x for x in v if math.isfinite(x)]
            if key == "saturation_fraction":
                v = [100.0 * x for x in v]
            if log:
                v = [max(x, 1e-12) for x in v]
            data.append(v)
        ax.boxplot(data, labels=controllers, whis=(5, 95), sym=".", widths=0.6)
        if log:
            ax.set_yscale("log")
        ax.set_title(label, fontsize=10)
        ax.grid(True, axis="y", alpha=0.3)
        ax.tick_params(axis="x", labelrotation=0, labelsize=9)
    summary = ", ".join(f"{c} {failures[c]}/{runs[c]}" for c in controllers)
    fig.suptitle(f"Robustness campaign: {runs[controllers[0]]} runs per controller; failures: {summary}", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
