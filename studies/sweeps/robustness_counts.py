#!/usr/bin/python3
"""The robustness counts of README.md here from the results.csv of robustness_plant.toml.

  /usr/bin/python3 studies/sweeps/robustness_counts.py RESULTS_CSV

Per controller: the plants drawn, the valid ones (status ok), those it tracks on (rms speed
error below 0.05 m/s) and those it runs without a constraint violation (no period with the
flux or current over its limit); then the Spearman rank correlation of the first controller's
rms error with each perturbed parameter's factor and with the plant's leakage sigma, over its
valid plants. Nothing is typed in.
"""
import csv
import sys

from scipy.stats import spearmanr

TRACKING = 0.05  # m/s: the rms error below which a plant counts as tracked


def main():
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    labels = list(dict.fromkeys(row["label"] for row in rows))
    print(f"| controller | plants | valid | tracks (rms < {TRACKING:g} m/s) | no constraint "
          "violation |")
    print("|---|---|---|---|---|")
    for label in labels:
        mine = [r for r in rows if r["label"] == label]
        ok = [r for r in mine if r["status"] == "ok"]
        tracks = sum(float(r["rms_speed_error"]) < TRACKING for r in ok)
        clean = sum(float(r["constraint_violations"]) == 0 for r in ok)
        print(f"| {label} | {len(mine)} | {len(ok)} | {tracks} | {clean} |")
    ok = [r for r in rows if r["label"] == labels[0] and r["status"] == "ok"]
    rms = [float(r["rms_speed_error"]) for r in ok]
    factors = [k for k in rows[0] if k.startswith("mc.")]
    cells = []
    for key in factors + ["plant.sigma"]:
        rho = spearmanr([float(r[key]) for r in ok], rms).statistic
        name = "sigma" if key == "plant.sigma" else key[3:]
        cells.append((name, rho))
    print()
    print(f"Spearman correlation of {labels[0]}'s rms error with each factor ({len(ok)} plants):")
    print()
    print("| " + " | ".join(name for name, _ in cells) + " |")
    print("|" + "---|" * len(cells))
    print("| " + " | ".join(f"{rho:+.2f}" for _, rho in cells) + " |")


if __name__ == "__main__":
    main()
