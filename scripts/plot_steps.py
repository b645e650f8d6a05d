#!/usr/bin/python3
"""Stress-strain curves of quasi-static runs: S_load against E_load from one or
more steps.csv files (several files may make one curve, e.g. a run and its
restart: join them with '+'), one PNG.
usage: plot_steps.py --out FIG.png [--title T] [--xmax E] LABEL=STEPS.csv[+MORE.csv] ...
Each curve's peak and its last point are marked; the legend gives the number
of steps and the end stress over the peak."""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_curve(paths):
    """E_load, S_load of the rows of the files in order (a later file's rows
    replace the earlier rows from the same step on)."""
    rows = {}
    for path in paths:
        with open(path) as f:
            for r in csv.DictReader(f):
                step = int(r["step"])
                for k in [k for k in rows if k >= step]:
                    del rows[k]
                rows[step] = (float(r["E_load"]), float(r["S_load"]))
    if not rows:
        sys.exit(f"plot_steps.py: no steps in {'+'.join(paths)}")
    steps = sorted(rows)
    return [rows[s][0] for s in steps], [rows[s][1] for s in steps]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--xmax", type=float, default=None)
    ap.add_argument("curves", nargs="+", metavar="LABEL=STEPS.csv")
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for spec in a.curves:
        if "=" not in spec:
            sys.exit(f"plot_steps.py: expected LABEL=STEPS.csv, got '{spec}'")
        label, files = spec.rsplit("=", 1)  # labels may hold "=", file names not
        e, s = read_curve(files.split("+"))
        k = max(range(len(s)), key=lambda i: s[i])
        line, = ax.plot(e, s, lw=1.2, label=f"{label} ({len(s)} steps, end {s[-1] / s[k]:.1%} of peak)")
        ax.plot([e[k]], [s[k]], "o", color=line.get_color(), ms=4)
        ax.plot([e[-1]], [s[-1]], "x", color=line.get_color(), ms=6)
    ax.set_xlabel("E_load (driven strain)")
    ax.set_ylabel("S_load (stress, units of k_N)")
    if a.xmax:
        ax.set_xlim(0, a.xmax)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if a.title:
        ax.set_title(a.title, fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=130)
    print(a.out)


if __name__ == "__main__":
    main()
