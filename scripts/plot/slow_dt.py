#!/usr/bin/env python3
"""Error against run time for the L-box's slow-phase time step (docs/benchmarks.md, session 22).

Reads docs/data/lbox_slow_dt.csv (one row per run: processor seconds per second of flow and the
heights I-IV and the front at 40 and 65 s, mm) and plots, for every run but the 1 ms reference,
the largest height difference from the 1 ms run (I, II and IV; III moves in steps of a particle)
and the front's difference, at 65 s, against the processor time.
    python3 scripts/plot/slow_dt.py [--csv docs/data/lbox_slow_dt.csv] [--out docs/img/lbox_slow_dt.png]
"""
import argparse
import csv

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", default="docs/data/lbox_slow_dt.csv")
    ap.add_argument("--out", default="docs/img/lbox_slow_dt.png")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    ref = next(r for r in rows if r["run"] == "1 ms")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for r in rows:
        if r is ref:
            continue
        cpu = float(r["cpu_s_per_s_flow"])
        dh = max(abs(float(r[k + "_65"]) - float(ref[k + "_65"])) for k in ("h_I", "h_II", "h_IV"))
        df = abs(float(r["front_65"]) - float(ref["front_65"]))
        ax.plot(cpu, dh, "o", color="C0")
        ax.plot(cpu, df, "s", color="C1", mfc="none")
        ax.annotate(r["run"], (cpu, dh), textcoords="offset points", xytext=(5, 4), fontsize=8)
    ax.plot([], [], "o", color="C0", label="largest |h - h(1 ms)|, I, II, IV")
    ax.plot([], [], "s", color="C1", mfc="none", label="|front - front(1 ms)|")
    ax.axvline(float(ref["cpu_s_per_s_flow"]), color="gray", ls=":", lw=1)
    ax.text(float(ref["cpu_s_per_s_flow"]), ax.get_ylim()[1] * 0.95, " 1 ms", color="gray", fontsize=8, va="top")
    ax.set_xlabel("processor seconds per second of flow (1 thread)")
    ax.set_ylabel("difference from the 1 ms run at t = 65 s (mm)")
    ax.set_title("L-box, concrete No. 1, 25 mm: the slow phase's time step (from t = 10 s)", fontsize=10)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
