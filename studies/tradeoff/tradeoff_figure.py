#!/usr/bin/python3
"""The figures of studies/tradeoff/README.md section 4 from the trade-off sweeps' stores.

  /usr/bin/python3 studies/tradeoff/tradeoff_figure.py --store out/tradeoff_high_speed --out studies/tradeoff/figures/high_speed_loss.png
  /usr/bin/python3 studies/tradeoff/tradeoff_figure.py --store out/tradeoff_low_speed --out studies/tradeoff/figures/low_speed_loss.png

Two panels over transitions/s, for the points that track (rms error <= 0.1 m/s): the
continuous-time ripple, and the copper loss (primary + secondary, from each trace; see
studies/tradeoff/tradeoff_study.py). ENMPC points are grouped by kind (the flux held low, the copper-loss
term, the paper's objective (13), the offline reference, the other trade-off families), DTC and
FOC are marked per point. The paper's operating point (objective (13), Nu 1, Ts 100 us, Pj 1)
lies among the objective-(13) triangles: the specs start at Pj = 10, which behaves as Pj = 1
(studies/tradeoff/README.md, section 2). Nothing is typed in.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tradeoff_study as S  # noqa: E402

KINDS = (  # (label prefix test, legend, marker, colour)
    (lambda l: "flux 0.04" in l, "ENMPC trade-off, flux held at 0.04 Wb (six-step)", "o", "tab:red"),
    (lambda l: "Q_i" in l, "ENMPC trade-off with copper-loss term Q_i", "s", "tab:green"),
    (lambda l: "paper objective" in l, "ENMPC paper objective (13)", "^", "tab:blue"),
    (lambda l: "offline" in l, "ENMPC offline (Nu 5, 3.3 ms)", "v", "tab:purple"),
    (lambda l: l.startswith("ENMPC"), "ENMPC trade-off, other families", ".", "tab:gray"),
)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--store", required=True, help="a sweep folder (results.csv, points/)")
    ap.add_argument("--out", required=True, help="the PNG to write (an SVG is written beside it)")
    a = ap.parse_args()
    every = S.store_rows(a.store, "continuous")  # reads every trace once
    remaining = [r for r in every if r[3]["rms_speed_error"] <= 0.1]
    speed = every[0][0]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 9), sharex=True)
    for test, legend, marker, colour in KINDS:
        pts = [m for _, label, _, m in remaining if test(label)]
        remaining = [r for r in remaining if not test(r[1])]  # each point in its first kind
        if not pts:
            continue
        for ax, key in ((top, "ripple_rms"), (bottom, "p_cu")):
            ax.scatter([m["transitions_per_s"] for m in pts], [m[key] for m in pts], s=18,
                       marker=marker, color=colour, label=legend, alpha=0.8)
    for _, label, setting, m in every:
        if label not in ("DTC", "FOC"):
            continue
        colour = "black" if label == "DTC" else "tab:orange"
        for ax, key in ((top, "ripple_rms"), (bottom, "p_cu")):
            ax.scatter(m["transitions_per_s"], m[key], s=60, marker="D" if label == "DTC" else "P",
                       color=colour)
            ax.annotate(setting, (m["transitions_per_s"], m[key]), fontsize=7,
                        xytext=(4, 4), textcoords="offset points")
    top.set_yscale("log")
    bottom.set_yscale("log")
    bottom.set_xscale("log")
    top.set_ylabel("ripple_rms_continuous [m/s]")
    bottom.set_ylabel("copper loss, primary + secondary [W]")
    bottom.set_xlabel("transitions/s [1/s]")
    top.set_title(f"0 -> {speed:g} m/s, load 350 -> 500 N: points that track (rms <= 0.1 m/s); "
                  "DTC diamonds, FOC crosses", fontsize=9)
    for ax in (top, bottom):
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = top.get_legend_handles_labels()
    seen = dict(zip(labels, handles))
    top.legend(seen.values(), seen.keys(), fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    fig.savefig(os.path.splitext(a.out)[0] + ".svg")


if __name__ == "__main__":
    main()
