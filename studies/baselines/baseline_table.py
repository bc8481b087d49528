#!/usr/bin/python3
"""The tuned-baselines table of studies/baselines/README.md, from `enmpc run scenarios/baselines/tuned.toml`.

  /usr/bin/python3 studies/baselines/baseline_table.py OUT_2MS [OUT_0.1MS ...]

Per controller: transitions/s, rms_speed_error, ripple_rms, load_dip, load_recovery_time (from
summary.json), and from trace.csv over 0.25-1 s (after the ramp's corner): the rms primary
current, the mean secondary-flux magnitude |lambda_r| (the plant's) and the mean primary-flux
magnitude |lambda_s| = |sigma Ls i_s + (Lm/Lr) lambda_r| (eqs 1-5; what DTC regulates).
Nothing is typed in.
"""
import csv
import json
import math
import os
import sys

FROM = 0.25  # s


def trace_figures(path, model):
    sigma_ls = model["sigma"] * model["Ls"]
    kr = model["Lm"] / model["Lr"]
    n = 0
    i2 = lr = ls = 0.0
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if float(row["t"]) < FROM:
                continue
            ia, ib = float(row["i_alpha"]), float(row["i_beta"])
            la, lb = float(row["lambda_alpha"]), float(row["lambda_beta"])
            i2 += ia * ia + ib * ib
            lr += math.hypot(la, lb)
            ls += math.hypot(sigma_ls * ia + kr * la, sigma_ls * ib + kr * lb)
            n += 1
    return math.sqrt(i2 / n), lr / n, ls / n


def recovery_ms(summary):
    t = summary["load_recovery_time"]
    return "–" if t is None else f"{t * 1e3:.1f}"  # null: never recovered (docs/metrics.md)


def main(dirs):
    print("| speed [m/s] | baseline | transitions/s | rms [m/s] | ripple_rms [m/s] | load_dip [m/s] "
          "| load_recovery [ms] | rms current [A] | mean \\|λr\\| [Wb] | mean \\|λs\\| [Wb] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for d in dirs:
        manifest = sorted(e for e in os.listdir(d) if os.path.isdir(os.path.join(d, e)))
        runs = []
        for e in manifest:
            s = json.load(open(os.path.join(d, e, "summary.json")))
            runs.append(s)
        # Scenario order: DTC by period, then FOC by carrier.
        runs.sort(key=lambda s: (s["controller"]["type"],
                                 s["controller"].get("Ts", 0),
                                 s["controller"].get("carrier_frequency", 0)))
        for s in runs:
            folder = os.path.join(d, next(e for e in manifest if json.load(
                open(os.path.join(d, e, "summary.json")))["label"] == s["label"]))
            irms, lr, ls = trace_figures(os.path.join(folder, "trace.csv"), s["controller"]["model"])
            speed = s["reference_breakpoints"][-1][1]
            print(f"| {speed:g} | {s['label']} | {s['transitions_per_s']:.0f} "
                  f"| {s['rms_speed_error']:.4f} | {s['ripple_rms']:.4f} | {s['load_dip']:.4f} "
                  f"| {recovery_ms(s)} | {irms:.2f} | {lr:.3f} | {ls:.3f} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
