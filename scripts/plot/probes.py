#!/usr/bin/env python3
"""Time plots of a probe series (the CSV that scene:run{probes = {csv = ...}} writes).

    python3 scripts/plot/probes.py out/lbox_spmp_1_heights.csv [--out PNG] [--columns a,b,...]
                                  [--title TEXT] [--size W H]

The first column is the time (t, s); every other column is plotted against it, one panel each
(NaN rows leave a gap: no concrete at a probe yet). The L-box series (columns h_I..h_IV and front,
scripts/cases/lbox_spmp.lua) get two panels: the heights at I-IV in mm, and the flow front in m.
--columns picks the columns (comma separated, in that order). Default output: the CSV's path with
.png. Debian 12: apt-get install python3-matplotlib.
"""
import csv
import math
import os
import sys


LBOX_HEIGHTS = ["h_I", "h_II", "h_III", "h_IV"]
UNITS = {"t": "s", "front": "m", "spread": "m", "height": "m", "kinetic_energy": "J",
         "max_speed": "m/s", "yielded": "particles"}


def fail(msg):
    sys.stderr.write("probes.py: error: %s\n" % msg)
    sys.exit(1)


def parse(argv):
    o = {"csv": None, "out": None, "columns": None, "title": None, "size": (8.0, 5.0)}
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("-h", "--help"):
            print(__doc__)
            sys.exit(0)
        elif a in ("--out", "--columns", "--title"):
            if i + 1 >= len(argv):
                fail("%s: expected a value" % a)
            o[a[2:]] = argv[i + 1]
            i += 1
        elif a == "--size":
            if i + 2 >= len(argv):
                fail("--size: expected W H in inches")
            try:
                o["size"] = (float(argv[i + 1]), float(argv[i + 2]))
            except ValueError:
                fail("--size: expected two numbers, got '%s %s'" % (argv[i + 1], argv[i + 2]))
            i += 2
        elif a.startswith("--"):
            fail("unknown option '%s' (see --help)" % a)
        elif o["csv"] is None:
            o["csv"] = a
        else:
            fail("more than one CSV given ('%s', '%s')" % (o["csv"], a))
        i += 1
    if o["csv"] is None:
        fail("expected a probe CSV file (see --help)")
    return o


def read_series(path):
    """Column name -> list of floats (nan where the file says nan or the cell is empty)."""
    try:
        f = open(path, newline="")
    except OSError as e:
        fail("cannot open '%s': %s" % (path, e.strerror))
    with f:
        rows = list(csv.reader(f))
    if not rows:
        fail("%s: empty file (expected a header line)" % path)
    header = rows[0]
    cols = {name: [] for name in header}
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            fail("%s:%d: expected %d values, got %d" % (path, n, len(header), len(row)))
        for name, cell in zip(header, row):
            try:
                cols[name].append(float(cell) if cell.strip() else math.nan)
            except ValueError:
                fail("%s:%d: column %s: expected a number, got '%s'" % (path, n, name, cell))
    return header, cols


def pyplot():
    """matplotlib without a display (imported once the input is known to be good: errors come fast)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker  # noqa: F401
    return matplotlib, plt


def main():
    o = parse(sys.argv[1:])
    header, cols = read_series(o["csv"])
    tname = header[0]
    t = cols[tname]
    if not t:
        fail("%s: no rows after the header" % o["csv"])
    if o["columns"]:
        names = [c.strip() for c in o["columns"].split(",") if c.strip()]
        for c in names:
            if c not in cols:
                fail("--columns: no column '%s' in %s (it has: %s)" % (c, o["csv"], ", ".join(header)))
    else:
        names = header[1:]
    title = o["title"] or os.path.basename(o["csv"])

    lbox = all(c in names for c in LBOX_HEIGHTS)
    if lbox:  # heights I-IV together (mm), then the front and the other columns asked for
        panels = [LBOX_HEIGHTS] + [[c] for c in names if c not in LBOX_HEIGHTS]
        if not o["columns"]:
            panels = [LBOX_HEIGHTS] + ([["front"]] if "front" in cols else [])
    else:
        panels = [[c] for c in names]
    if not panels:
        fail("%s: no columns to plot besides %s" % (o["csv"], tname))

    _, plt = pyplot()
    fig, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False,
                             figsize=(o["size"][0], max(o["size"][1], 2.2 * len(panels))))
    for ax, panel in zip(axes[:, 0], panels):
        if panel == LBOX_HEIGHTS:
            for c, label in zip(LBOX_HEIGHTS, ["I", "II", "III", "IV"]):
                ax.plot(t, [v * 1000 for v in cols[c]], label=label)
            ax.set_ylabel("height (mm)")
            ax.legend(title="position", loc="best", fontsize="small")
        else:
            c = panel[0]
            ax.plot(t, cols[c])
            unit = UNITS.get(c)
            ax.set_ylabel("%s (%s)" % (c, unit) if unit else c)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("%s (s)" % tname if tname in ("t", "time") else tname)
    axes[0, 0].set_title(title)
    fig.tight_layout()
    out = o["out"] or os.path.splitext(o["csv"])[0] + ".png"
    if os.path.dirname(out):
        os.makedirs(os.path.dirname(out), exist_ok=True)
    fig.savefig(out, dpi=100)
    last = {c: cols[c][-1] for c in names}
    print("%s: %d rows, t = %g .. %g s, columns %s -> %s" % (o["csv"], len(t), t[0], t[-1], ", ".join(names), out))
    print("  last row: " + ", ".join("%s = %.4g" % (c, v) for c, v in last.items()))


main()
