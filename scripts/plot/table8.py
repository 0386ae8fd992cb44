#!/usr/bin/env python3
"""Table 8 (CA segregation in the L-box) against the two-phase runs (issue 7).

    python3 scripts/plot/table8.py docs/data/table8_runs.csv [--measured docs/data/paper_table8.csv]
        [--spacing 10] [--out docs/img/table8.png]

Three panels (zones' total, upper and lower layer), zones A-D along x: the measured CA volume
fraction of Table 8 (mean of the three tests, the bar from the smallest to the largest test), and
for each method of the registry (scripts/studies/table8.sh writes it; one row per run that ended)
every run at the spacing given (mm) as a point and, with two or more, their mean as a line. Runs
that ended at t_end instead of at rest are drawn hollow. Prints what it drew and each run's R_e
(Eq. 20). Debian 12: apt-get install python3-matplotlib.
"""
import argparse
import csv
import math
import sys

ZONES = ["A", "B", "C", "D"]
LAYERS = [("total", "total"), ("upper", "upper layer"), ("lower", "lower layer")]
STYLE = {"si_dpmp": ("SI/DPMP", "tab:blue", "o"), "dpmp": ("DPMP", "tab:orange", "s")}


def fail(msg):
    sys.stderr.write("table8.py: error: %s\n" % msg)
    sys.exit(1)


def read_csv(path, required):
    try:
        with open(path, newline="") as fh:
            rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
    except OSError as e:
        fail("%s: %s" % (path, e.strerror))
    if not rows:
        fail("%s: no rows" % path)
    missing = [c for c in required if c not in rows[0]]
    if missing:
        fail("%s: no column %s" % (path, ", ".join("'%s'" % c for c in missing)))
    return rows


def number(row, key, path):
    try:
        return float(row[key])
    except (TypeError, ValueError):
        fail("%s: %s: expected a number, got '%s'" % (path, key, row[key]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", help="the registry CSV (docs/data/table8_runs.csv)")
    ap.add_argument("--measured", default="docs/data/paper_table8.csv", help="Table 8 as CSV")
    ap.add_argument("--spacing", type=float, default=10.0, help="the runs' spacing in mm (default 10)")
    ap.add_argument("--out", default="table8.png", help="PNG to write")
    a = ap.parse_args()

    cols = ["method", "seed", "spacing_mm", "state", "R_e"] + ["%s_%s" % (z, l) for z in ZONES for l, _ in LAYERS]
    runs = [r for r in read_csv(a.runs, cols) if abs(number(r, "spacing_mm", a.runs) - a.spacing) < 1e-9]
    for r in runs:
        if r["method"] not in STYLE:
            fail("%s: method '%s': expected si_dpmp or dpmp" % (a.runs, r["method"]))
    meas = {}
    for r in read_csv(a.measured, ["zone", "layer", "test1", "test2", "test3", "mean"]):
        tests = [number(r, k, a.measured) for k in ("test1", "test2", "test3")]
        meas[(r["zone"], r["layer"])] = (number(r, "mean", a.measured), min(tests), max(tests))
    for z in ZONES:
        for l, _ in LAYERS:
            if (z, l) not in meas:
                fail("%s: no row for zone %s, %s" % (a.measured, z, l))
    if not runs:
        fail("%s: no run at %g mm" % (a.runs, a.spacing))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(12, 4), sharey=True)
    methods = [m for m in STYLE if any(r["method"] == m for r in runs)]
    for ax, (layer, title) in zip(axes, LAYERS):
        xs = range(len(ZONES))
        m = [meas[(z, layer)] for z in ZONES]
        ax.errorbar([x - 0.2 for x in xs], [v[0] for v in m],
                    yerr=[[v[0] - v[1] for v in m], [v[2] - v[0] for v in m]],
                    fmt="D", color="black", capsize=4, label="Table 8 (measured, mean and range of 3 tests)")
        for k, method in enumerate(methods):
            name, colour, marker = STYLE[method]
            mine = [r for r in runs if r["method"] == method]
            dx = 0.05 + 0.2 * k  # beside the measured point, one column per method
            for r in mine:
                ys = [number(r, "%s_%s" % (z, layer), a.runs) for z in ZONES]
                rest = r["state"] == "at rest"
                ax.plot([x + dx for x in xs], ys, marker, color=colour, linestyle="none",
                        markerfacecolor=colour if rest else "none", markersize=7)
            if len(mine) >= 2:
                mean = [sum(number(r, "%s_%s" % (z, layer), a.runs) for r in mine) / len(mine) for z in ZONES]
                for x, y in zip(xs, mean):
                    ax.plot([x + dx - 0.08, x + dx + 0.08], [y, y], color=colour, linewidth=2)
            ax.plot([], [], marker, color=colour, linestyle="none",
                    label="%s, %d run(s) at %g mm" % (name, len(mine), a.spacing))
        ax.set_xticks(list(xs))
        ax.set_xticklabels(["zone %s" % z for z in ZONES])
        ax.set_title(title)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("CA volume fraction (%)")
    axes[0].legend(loc="lower left", fontsize=8)
    fig.suptitle("L-box, concrete No. 1: CA fraction per zone after the flow (hollow: ended at t_end, not at rest)")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    for r in runs:
        print("%s seed %s (%s): R_e %s %%" % (STYLE[r["method"]][0], r["seed"], r["state"], r["R_e"]))
    print("%d run(s) at %g mm drawn: %s" % (len(runs), a.spacing, a.out))


if __name__ == "__main__":
    main()
