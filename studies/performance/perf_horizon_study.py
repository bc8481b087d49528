#!/usr/bin/env python3
"""Horizon study (studies/performance/README.md): what a longer control horizon Nu buys.

For Nu = 1..5 at 2 m/s and 0.1 m/s (the paper's experiments, `enmpc run` defaults otherwise):
  - at the paper's weights (Q = 1e6, Pi = 500, K = 150, Pj = 1);
  - at weights tuned for equal tracking error: Pj (every j) found by bisection on log Pj so
    that the RMS speed error after the ramp equals a common target per speed.
Writes studies/performance/figures/perf_horizon.dat, prints a Markdown table, and runs gnuplot
(studies/performance/perf_horizon.gp) to draw studies/performance/figures/perf_horizon.png.

Usage: /usr/bin/python3 studies/performance/perf_horizon_study.py [--enmpc build/release/apps/enmpc/enmpc]
"""
import argparse
import json
import math
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TARGET_RMS = {2.0: 0.008, 0.1: 0.006}  # [m/s] common tracking error for the tuned weights


def run(enmpc, nu, speed, pj):
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([enmpc, "run", "--quiet", "--nu", str(nu), "--speed", str(speed),
                        "--pj", repr(pj), "--out", out], check=True)
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
    return s["transitions_per_s"], s["rms_speed_error"]


def tune(enmpc, nu, speed, target, iterations=9):
    """Smallest-error-crossing Pj in [1e3, 1e6] with rms(Pj) ~ target (bisection on log Pj)."""
    lo, hi = 3.0, 6.0  # log10 Pj: below 1e3 switching barely registers, 1e6 stops the drive
    best = None
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        pj = 10 ** mid
        transitions, rms = run(enmpc, nu, speed, pj)
        if best is None or abs(rms - target) < abs(best[2] - target):
            best = (pj, transitions, rms)
        if rms < target:
            lo = mid
        else:
            hi = mid
    return best


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--enmpc", default=os.path.join(ROOT, "build/release/apps/enmpc/enmpc"))
    args = parser.parse_args()
    rows = []
    for speed in (2.0, 0.1):
        for nu in range(1, 6):
            t, e = run(args.enmpc, nu, speed, 1.0)
            rows.append(("paper", speed, nu, 1.0, t, e))
            pj, t, e = tune(args.enmpc, nu, speed, TARGET_RMS[speed])
            rows.append(("tuned", speed, nu, pj, t, e))
    figures = os.path.join(HERE, "figures")
    os.makedirs(figures, exist_ok=True)
    dat = os.path.join(figures, "perf_horizon.dat")
    with open(dat, "w") as f:
        f.write("# weights speed[m/s] nu pj transitions_per_s rms_speed_error[m/s]\n")
        for block in (("paper", 2.0), ("paper", 0.1), ("tuned", 2.0), ("tuned", 0.1)):
            for r in rows:
                if (r[0], r[1]) == block:
                    f.write(f"{r[0]} {r[1]} {r[2]} {r[3]:.6g} {r[4]:.1f} {r[5]:.6g}\n")
            f.write("\n\n")
    print("| weights | speed [m/s] | Nu | Pj | transitions/s | RMS speed error [m/s] |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]:.3g} | {r[4]:.0f} | {r[5]:.5f} |")
    subprocess.run(["gnuplot", os.path.join(HERE, "perf_horizon.gp")], check=True,
                   cwd=ROOT)


if __name__ == "__main__":
    main()
