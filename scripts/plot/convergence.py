#!/usr/bin/env python3
"""Convergence with resolution and its cost (issue 10; scripts/studies/convergence.sh writes the CSV).

    python3 scripts/plot/convergence.py docs/data/convergence_runs.csv [--png PNG] [--no-png]

For each case (slump, lbox), concrete and quantity (slump: SF, t500, SL, time to rest; L-box:
h_I..h_IV, front, time to rest) the values at each spacing, coarse to fine. Reference value:
where the three finest spacings give differences of one sign, the Richardson-extrapolated value
f* of f(h) = f* + C h^p (p from the three levels by bisection, kept within 0.25 <= p <= 4; a
sequence that is not monotone or gives p outside that range has no extrapolation); else the finest
level's value ("vs finest"). Each level's error is |f - ref| / |ref|. A run that did not stop by its
rule has no time to rest. Prints one markdown table per case (value, error, wall time) and draws
the error of each quantity against wall time, log-log, one panel per case (PNG; Debian 12:
apt-get install python3-matplotlib).
"""
import csv
import math
import sys

QUANTITIES = {
    "slump": [("sf_mm", "SF (mm)"), ("t500_s", "t500 (s)"), ("slump_cm", "SL (cm)"), ("t_stop_s", "rest (s)")],
    "lbox": [("h1_mm", "h_I (mm)"), ("h2_mm", "h_II (mm)"), ("h3_mm", "h_III (mm)"), ("h4_mm", "h_IV (mm)"),
             ("front_mm", "front (mm)"), ("t_stop_s", "rest (s)")],
}
NAMES = {"slump": "slump flow", "lbox": "L-box SPMP"}


def fail(msg):
    sys.stderr.write("convergence.py: error: %s\n" % msg)
    sys.exit(1)


def value(row, key):
    try:
        v = float(row[key])
    except (KeyError, ValueError):
        return float("nan")
    if key == "t_stop_s" and row.get("stopped") != "rest":
        return float("nan")
    return v


def richardson(h, f):
    """f* and p of f = f* + C h^p from three levels (h descending), or None."""
    (h1, h2, h3), (f1, f2, f3) = h, f
    d1, d2 = f1 - f2, f2 - f3
    if any(map(math.isnan, f)) or d1 == 0 or d2 == 0 or (d1 > 0) != (d2 > 0):
        return None
    target = d1 / d2

    def g(p):
        return (h1 ** p - h2 ** p) / (h2 ** p - h3 ** p) - target

    lo, hi = 0.25, 4.0
    if g(lo) * g(hi) > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    p = 0.5 * (lo + hi)
    c = d2 / (h2 ** p - h3 ** p)
    return f3 - c * h3 ** p, p


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    path, png, draw = argv[0], None, True
    i = 1
    while i < len(argv):
        if argv[i] == "--png" and i + 1 < len(argv):
            png, i = argv[i + 1], i + 2
        elif argv[i] == "--no-png":
            draw, i = False, i + 1
        else:
            fail("unknown argument %r (usage: convergence.py CSV [--png PNG] [--no-png])" % argv[i])
    try:
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
    except OSError as e:
        fail("cannot read %s: %s" % (path, e))
    if not rows:
        fail("%s holds no runs" % path)
    groups = {}
    for r in rows:
        try:
            key = (r["case"], int(r["series"]))
            r["_h"] = float(r["spacing_mm"])
            r["_wall"] = float(r["wall_s"])
        except (KeyError, ValueError) as e:
            fail("%s: a row without case, series, spacing_mm or wall_s (%s)" % (path, e))
        groups.setdefault(key, {})[r["_h"]] = r  # a repeated run: the last row counts
    curves, walls = {}, {}
    for (case, series) in sorted(groups):
        levels = sorted(groups[(case, series)].values(), key=lambda r: -r["_h"])
        print("\n%s, concrete No. %d (%s)" % (NAMES.get(case, case), series, path))
        head = "| quantity | reference |" + "".join(" %g mm |" % r["_h"] for r in levels)
        print(head)
        print("|---|---|" + "---:|" * len(levels))
        for key, label in QUANTITIES.get(case, []):
            vals = [value(r, key) for r in levels]
            ref, how, ref_h = float("nan"), "-", None
            fin = [(r["_h"], v) for r, v in zip(levels, vals) if not math.isnan(v)]
            if len(fin) >= 3:
                rich = richardson([x[0] for x in fin[-3:]], [x[1] for x in fin[-3:]])
                if rich:
                    ref, how = rich[0], "Richardson %.4g (p = %.2f)" % rich
            if math.isnan(ref) and fin:
                ref, how, ref_h = fin[-1][1], "finest (%g mm) %.4g" % (fin[-1][0], fin[-1][1]), fin[-1][0]
            cells = []
            pts = []
            for r, v in zip(levels, vals):
                if math.isnan(v):
                    cells.append(" - |")
                    continue
                err = abs(v - ref) / abs(ref) if ref == ref and ref != 0 else float("nan")
                if r["_h"] == ref_h:
                    cells.append(" %.4g (ref) |" % v)
                    continue
                cells.append(" %.4g (%.1f %%) |" % (v, 100 * err))
                if err == err and err > 0:
                    pts.append((r["_wall"], err, r["_h"]))
            print("| %s | %s |%s" % (label, how, "".join(cells)))
            curves.setdefault(case, []).append((series, label, pts))
        walls.setdefault(case, []).extend(r["_wall"] for r in levels)
        print("| wall time (s) | - |" + "".join(" %.0f |" % r["_wall"] for r in levels))
        print("| stopped | - |" + "".join(" %s |" % r.get("stopped", "?") for r in levels))
    if not draw:
        return 0
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("matplotlib is missing (Debian: apt-get install python3-matplotlib); --no-png prints the tables only")
    cases = [c for c in ("slump", "lbox") if c in curves]
    fig, axes = plt.subplots(1, len(cases), figsize=(6.5 * len(cases), 4.8), squeeze=False)
    for ax, case in zip(axes[0], cases):
        # One colour per quantity, one line style and marker per concrete.
        labels = [q[1] for q in QUANTITIES[case]]
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for series, label, pts in curves[case]:
            if not pts:
                continue
            xs, ys = [p[0] for p in pts], [p[1] for p in pts]
            style = "o-" if series == 1 else "s--"
            line, = ax.loglog(xs, ys, style, color=colours[labels.index(label) % len(colours)],
                              label="No. %d %s" % (series, label))
            for x, y, h in pts:
                ax.annotate("%g" % h, (x, y), textcoords="offset points", xytext=(3, 3), fontsize=7,
                            color=line.get_color())
        lo, hi = min(walls[case]), max(walls[case])
        ax.set_xlim(lo / 1.6, hi * 1.6)  # every run's wall time, the reference runs' too
        ax.set_xlabel("wall time of the run (s; threads per run: docs/convergence.md)")
        ax.set_ylabel("|value - reference| / |reference|")
        ax.set_title("%s: difference from the reference against run time\n(labels: l0 in mm; the reference level itself is not drawn)" % NAMES.get(case, case), fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    out = png or path.rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=110)
    print("\nplot written to %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
