#!/usr/bin/env python3
"""Free-surface profiles of a run at chosen times, read from its HDF5 file (docs/output.md).

    python3 scripts/plot/surface.py out/lbox_spmp_1.h5 [--time T ...] [--axis x] [--band LO HI]
                                    [--out PNG] [--title TEXT]

For each frame nearest to a time T (default: 5 frames spread over the run), the fluid particles
(material >= 0) are binned along --axis (x, y or z; default x) in bins of one particle spacing l0
(/meta spacing), and the profile is the highest particle of each bin plus l0/2 (as the
surface_height probe reads it). "Up" is z in 3D and y in 2D runs (/meta dim). --band LO HI keeps
only the particles whose third coordinate lies in [LO, HI] (e.g. --band 0.075 0.125 for the
L-box centre line, y = 0.1 m). Default output: the .h5 path with _surface.png.
Debian 12: apt-get install python3-matplotlib python3-h5py.
"""
import math
import os
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")  # no display
import matplotlib.pyplot as plt  # noqa: E402


def fail(msg):
    sys.stderr.write("surface.py: error: %s\n" % msg)
    sys.exit(1)


def parse(argv):
    o = {"h5": None, "times": None, "axis": "x", "band": None, "out": None, "title": None}
    i = 0

    def number(s, what):
        try:
            return float(s)
        except ValueError:
            fail("%s: expected a number, got '%s'" % (what, s))

    while i < len(argv):
        a = argv[i]
        if a in ("-h", "--help"):
            print(__doc__)
            sys.exit(0)
        elif a == "--time":
            ts = []
            while i + 1 < len(argv) and not argv[i + 1].startswith("--"):
                ts.append(number(argv[i + 1], a))
                i += 1
            if not ts:
                fail("--time: expected one or more times (s)")
            o["times"] = ts
        elif a == "--axis":
            if i + 1 >= len(argv) or argv[i + 1] not in ("x", "y", "z"):
                fail("--axis: expected x, y or z")
            o["axis"] = argv[i + 1]
            i += 1
        elif a == "--band":
            if i + 2 >= len(argv):
                fail("--band: expected LO HI (m)")
            o["band"] = (number(argv[i + 1], a), number(argv[i + 2], a))
            i += 2
        elif a in ("--out", "--title"):
            if i + 1 >= len(argv):
                fail("%s: expected a value" % a)
            o[a[2:]] = argv[i + 1]
            i += 1
        elif a.startswith("--"):
            fail("unknown option '%s' (see --help)" % a)
        elif o["h5"] is None:
            o["h5"] = a
        else:
            fail("more than one run given ('%s', '%s')" % (o["h5"], a))
        i += 1
    if o["h5"] is None:
        fail("expected a run's .h5 file (see --help)")
    return o


def main():
    o = parse(sys.argv[1:])
    try:
        f = h5py.File(o["h5"], "r")
    except OSError as e:
        fail("cannot open '%s' as HDF5: %s" % (o["h5"], e))
    with f:
        meta = f["meta"].attrs
        l0, dim = float(meta["spacing"]), int(meta["dim"])
        case = meta.get("case", os.path.basename(o["h5"]))
        case = case.decode() if isinstance(case, bytes) else str(case)
        names = sorted(f["frames"])
        if not names:
            fail("%s: no frames" % o["h5"])
        times = np.array([float(f["frames"][n].attrs["time"]) for n in names])
        if o["times"]:
            for t in o["times"]:
                if t < times[0] - 1e-9 or t > times[-1] + 1e-9:
                    fail("--time %g: the run has frames from %g to %g s only" % (t, times[0], times[-1]))
            picks = [int(np.argmin(abs(times - t))) for t in o["times"]]
        else:
            picks = sorted(set(int(round(k)) for k in np.linspace(0, len(names) - 1, min(5, len(names)))))
        along = "xyz".index(o["axis"])
        up = 2 if dim == 3 else 1
        if along == up:
            fail("--axis %s: that is the up axis of this %dD run" % (o["axis"], dim))
        third = ({0, 1, 2} - {along, up}).pop()

        fig, ax = plt.subplots(figsize=(9, 4.5))
        for k in picks:
            g = f["frames"][names[k]]
            x = g["position"][...]
            keep = g["material"][...] >= 0 if "material" in g else g["kind"][...] == 0
            if o["band"] and dim == 3:
                keep &= (x[:, third] >= o["band"][0]) & (x[:, third] <= o["band"][1])
            x = x[keep]
            if len(x) == 0:
                continue
            b = np.floor(x[:, along] / l0).astype(int)
            lo = b.min()
            top = np.full(b.max() - lo + 1, -math.inf)
            np.maximum.at(top, b - lo, x[:, up])
            centres = (np.arange(len(top)) + lo + 0.5) * l0
            h = np.where(np.isfinite(top), top + l0 / 2, np.nan)
            ax.step(centres, h, where="mid", label="t = %.2f s" % times[k])
            print("t = %.3f s: %d particles, surface from %s = %.3f to %.3f m, highest %.3f m"
                  % (times[k], len(x), o["axis"], centres[0] - l0 / 2, centres[-1] + l0 / 2, np.nanmax(h)))
        ax.set_xlabel("%s (m)" % o["axis"])
        ax.set_ylabel("%s of the free surface (m)" % "xyz"[up])
        band = " (%s in [%g, %g] m)" % ("xyz"[third], o["band"][0], o["band"][1]) if o["band"] and dim == 3 else ""
        ax.set_title(o["title"] or "%s: free surface along %s%s" % (case, o["axis"], band))
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
        fig.tight_layout()
        out = o["out"] or os.path.splitext(o["h5"])[0] + "_surface.png"
        if os.path.dirname(out):
            os.makedirs(os.path.dirname(out), exist_ok=True)
        fig.savefig(out, dpi=100)
        print("-> %s" % out)


main()
