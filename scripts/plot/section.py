#!/usr/bin/env python3
"""A vertical section through the last frame of two-phase runs: CA particles (EPs of rigid bodies)
and mortar particles within a slab |y - y0| < half_width, plotted x against z, one panel per run.

    python3 scripts/plot/section.py RUN.h5 [RUN2.h5 ...] --out PNG [--y0 0.4] [--half-width 0.015]
                                    [--titles "A|B"] [--xlim 0 0.8] [--zlim 0 0.12]
                                    [--time T] [--panel-height 1.9]

--time T: the frame nearest to T s in each run (default: the last); --panel-height: inches per
panel (the L-box's 0.6 m of height wants about 4).

Reads the HDF5 frames that scene:run writes (frames/NNNNN/position, kind, body; body > 0 marks a
CA's EP; a single-phase run, without the field, is drawn as one concrete). Debian 12: apt-get install
python3-matplotlib python3-h5py.
"""
import sys


def fail(msg):
    sys.stderr.write("section.py: error: %s\n" % msg)
    sys.exit(1)


def parse(argv):
    o = {"runs": [], "out": None, "y0": 0.4, "half": 0.015, "titles": None, "xlim": None, "zlim": None,
         "time": None, "height": 1.9}
    i = 0
    while i < len(argv):
        a = argv[i]

        def take(n):
            if i + n >= len(argv):
                fail("%s: expected %d value(s)" % (a, n))
            return argv[i + 1:i + 1 + n]
        try:
            if a == "--out":
                o["out"] = take(1)[0]; i += 2
            elif a == "--y0":
                o["y0"] = float(take(1)[0]); i += 2
            elif a == "--half-width":
                o["half"] = float(take(1)[0]); i += 2
            elif a == "--titles":
                o["titles"] = take(1)[0].split("|"); i += 2
            elif a == "--xlim":
                o["xlim"] = [float(v) for v in take(2)]; i += 3
            elif a == "--zlim":
                o["zlim"] = [float(v) for v in take(2)]; i += 3
            elif a == "--time":
                o["time"] = float(take(1)[0]); i += 2
            elif a == "--panel-height":
                o["height"] = float(take(1)[0]); i += 2
            elif a in ("-h", "--help"):
                print(__doc__); sys.exit(0)
            elif a.startswith("--"):
                fail("unknown option '%s' (see --help)" % a)
            else:
                o["runs"].append(a); i += 1
        except ValueError:
            fail("%s: expected a number" % a)
    if not o["runs"]:
        fail("expected at least one RUN.h5 (see --help)")
    if not o["out"]:
        fail("--out PNG is required")
    if o["titles"] and len(o["titles"]) != len(o["runs"]):
        fail("--titles: %d titles for %d runs" % (len(o["titles"]), len(o["runs"])))
    return o


def main():
    o = parse(sys.argv[1:])
    import h5py
    import numpy
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(o["runs"]), 1, figsize=(10, o["height"] * len(o["runs"])), squeeze=False)
    for k, run in enumerate(o["runs"]):
        try:
            frames = h5py.File(run, "r")["frames"]
        except (OSError, KeyError) as e:
            fail("%s: not a sccflow run (%s)" % (run, e))
        names = sorted(frames.keys())
        if not names:
            fail("%s: the run holds no frames" % run)
        if o["time"] is None:
            last = frames[names[-1]]
        else:
            last = min((frames[n] for n in names), key=lambda g: abs(float(g.attrs["time"]) - o["time"]))
        x, kind = last["position"][:], last["kind"][:]
        # A single-phase (SPMP) run writes no body field: its fluid is the concrete itself.
        two_phase = "body" in last
        body = last["body"][:] if two_phase else numpy.zeros(len(kind), dtype=int)
        t = float(last.attrs.get("time", float("nan")))
        sel = (kind == 0) & (abs(x[:, 1] - o["y0"]) < o["half"])
        ca, mortar = sel & (body > 0), sel & (body <= 0)
        ax = axes[k][0]
        ax.scatter(x[mortar, 0], x[mortar, 2], s=9, c="#7b6ca8",
                   label="%s (%d)" % ("mortar" if two_phase else "concrete (SPMP)", mortar.sum()))
        if two_phase:
            ax.scatter(x[ca, 0], x[ca, 2], s=9, c="#e8b400", label="CA EPs (%d)" % ca.sum())
        title = o["titles"][k] if o["titles"] else run
        ax.set_title("%s, t = %.2f s, |y - %.3g| < %.3g m" % (title, t, o["y0"], o["half"]), fontsize=10)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        if o["xlim"]:
            ax.set_xlim(*o["xlim"])
        if o["zlim"]:
            ax.set_ylim(*o["zlim"])
        ax.set_aspect("equal")
        ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(o["out"], dpi=110)
    print("section.py: wrote %s" % o["out"])


if __name__ == "__main__":
    main()
