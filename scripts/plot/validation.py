#!/usr/bin/env python3
"""Error against wall time for each validation case (results/validation.csv, docs/validation.md).

    python3 scripts/plot/validation.py [results/validation.csv] [--out PNG] [--all] [--title TEXT]

Each row of the CSV (case,resolution,dt,error,wall_time_s; scripts/scc/validation.lua appends
them) is one point, log-log; the points of one case are joined in order of resolution and labelled
with it, so a case run at several resolutions shows what accuracy costs. A case run again appends
rows: by default the last row of each (case, resolution, dt) is drawn, --all draws every row.
Default output: the CSV's path with .png. Debian 12: apt-get install python3-matplotlib.
"""
import csv
import os
import sys


COLUMNS = ["case", "resolution", "dt", "error", "wall_time_s"]


def fail(msg):
    sys.stderr.write("validation.py: error: %s\n" % msg)
    sys.exit(1)


def parse(argv):
    o = {"csv": None, "out": None, "all": False, "title": None}
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("-h", "--help"):
            print(__doc__)
            sys.exit(0)
        elif a in ("--out", "--title"):
            if i + 1 >= len(argv):
                fail("%s: expected a value" % a)
            o[a[2:]] = argv[i + 1]
            i += 1
        elif a == "--all":
            o["all"] = True
        elif a.startswith("--"):
            fail("unknown option '%s' (see --help)" % a)
        elif o["csv"] is None:
            o["csv"] = a
        else:
            fail("more than one CSV given ('%s', '%s')" % (o["csv"], a))
        i += 1
    o["csv"] = o["csv"] or "results/validation.csv"
    return o


def read_rows(path):
    try:
        f = open(path, newline="")
    except OSError as e:
        fail("cannot open '%s': %s (run the validation scripts first: docs/validation.md)" % (path, e.strerror))
    with f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            fail("%s: missing column(s) %s (expected %s)" % (path, ", ".join(missing), ",".join(COLUMNS)))
        rows = []
        for n, r in enumerate(reader, start=2):
            try:
                rows.append({"case": r["case"], "resolution": float(r["resolution"]), "dt": float(r["dt"]),
                             "error": float(r["error"]), "wall": float(r["wall_time_s"])})
            except ValueError:
                fail("%s:%d: expected numbers in resolution, dt, error, wall_time_s" % (path, n))
    if not rows:
        fail("%s: no rows" % path)
    return rows


def pyplot():
    """matplotlib without a display (imported once the input is known to be good: errors come fast)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker  # noqa: F401
    return matplotlib, plt


def main():
    o = parse(sys.argv[1:])
    rows = read_rows(o["csv"])
    if not o["all"]:  # the last row of each (case, resolution, dt)
        last = {}
        for r in rows:
            last[(r["case"], r["resolution"], r["dt"])] = r
        rows = list(last.values())
    cases = []
    for r in rows:
        if r["case"] not in cases:
            cases.append(r["case"])

    matplotlib, plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 6))
    markers = "osD^v<>pP*Xh"
    for k, case in enumerate(cases):
        pts = sorted((r for r in rows if r["case"] == case), key=lambda r: (r["resolution"], r["wall"]))
        xs = [max(r["wall"], 1e-3) for r in pts]
        ys = [max(r["error"], 1e-12) for r in pts]
        line, = ax.plot(xs, ys, marker=markers[k % len(markers)], linestyle="-", label=case)
        for r, x, y in zip(pts, xs, ys):
            ax.annotate("%g" % r["resolution"], (x, y), textcoords="offset points", xytext=(4, 4),
                        fontsize=7, color=line.get_color())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.LogFormatter(labelOnlyBase=False, minor_thresholds=(2, 0.4)))
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("relative error")
    ax.set_title(o["title"] or "validation cases: error against wall time (labels: resolution)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small", loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    out = o["out"] or os.path.splitext(o["csv"])[0] + ".png"
    if os.path.dirname(out):
        os.makedirs(os.path.dirname(out), exist_ok=True)
    fig.savefig(out, dpi=100)
    print("%s: %d rows, %d cases -> %s" % (o["csv"], len(rows), len(cases), out))
    for case in cases:
        pts = sorted((r for r in rows if r["case"] == case), key=lambda r: r["resolution"])
        print("  %-24s " % case + "; ".join("res %g: error %.3g in %.3g s" % (r["resolution"], r["error"], r["wall"])
                                            for r in pts))


main()
