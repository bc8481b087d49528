#!/usr/bin/python3
"""Independent reference for the harmonic current of docs/metrics.md ("Drive quality").

Runs tests' plant_points tool (every RK4 sub-step point of a run), trims the steady window to
whole periods of the flux angle by its own unwrapping, resamples the current's space vector
i_alpha + j i_beta uniformly and takes its FFT: I_1 the phase rms of the fundamental's bin,
I_h that of every other bin (Parseval). Prints them beside the figures of
the run's summary.json; with --check TOL, exits 1 when I_h differs by more than TOL (relative).

    /usr/bin/python3 tools/harmonic_reference.py --points-tool build/test/tests/plant_points
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

# The operating point of docs/metrics.md's table: 2 m/s, 350 N throughout, steady from 0.5 s.
RUNS = [
    ("ENMPC (default)", ["controller=enmpc"]),
    ("FOC-SVPWM 2 kHz", ["controller=foc", "controller.carrier_frequency=2000"]),
    ("FOC-SVPWM 5 kHz", ["controller=foc", "controller.carrier_frequency=5000"]),
]
COMMON = ["load.initial=350", "load.step=350", "analysis.steady_from=0.5"]


def reference(points, start, end):
    """(f1, I_1, I_h) by FFT over whole flux periods inside [start, end]."""
    t = points["t"]
    # Each segment's end point repeats as the next one's start: keep one of each time.
    keep = np.concatenate(([True], np.diff(t) > 0))
    t = t[keep]
    z = points["i_alpha"][keep] + 1j * points["i_beta"][keep]
    angle = np.unwrap(np.arctan2(points["flux_beta"][keep], points["flux_alpha"][keep]))
    inside = (t >= start) & (t <= end)
    t, z, angle = t[inside], z[inside], angle[inside] - angle[inside][0]
    turns = np.floor(np.abs(angle[-1]) / (2 * np.pi))
    # The end of the last whole turn, interpolated in the angle.
    t_end = np.interp(turns * 2 * np.pi, np.abs(angle), t)
    n = 1 << 20
    grid = t[0] + (t_end - t[0]) * np.arange(n) / n
    x = np.interp(grid, t, z.real) + 1j * np.interp(grid, t, z.imag)
    # The complex (space-vector) spectrum: bin +k turns forward k times in the window, -k
    # backward; amplitude-invariant, so a bin's phase rms is its amplitude / sqrt 2.
    spectrum = np.fft.fft(x) / n
    k1 = int(turns) if angle[-1] > 0 else -int(turns)
    i1 = np.abs(spectrum[k1]) / np.sqrt(2)
    rms = np.sqrt(np.mean(np.abs(x) ** 2) / 2)
    ih = np.sqrt(max(0.0, rms**2 - i1**2))
    return turns / (t_end - t[0]), i1, ih


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points-tool", required=True, help="tests' plant_points executable")
    ap.add_argument("--check", type=float, help="fail when I_h differs by more than this (relative)")
    args = ap.parse_args()
    worst = 0.0
    print("| run | f1 [Hz] | I_1 FFT [A] | I_1 enmpc [A] | I_h FFT [A] | I_h enmpc [A] | diff |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for label, keys in RUNS:
            csv, summary = os.path.join(tmp, "points.csv"), os.path.join(tmp, "summary.json")
            subprocess.run([args.points_tool, csv, summary] + keys + COMMON, check=True)
            s = json.load(open(summary))
            points = np.genfromtxt(csv, delimiter=",", names=True)
            w = s["analysis"]
            f1, i1, ih = reference(points, w["steady_from"], w["steady_until"])
            diff = ih / s["harmonic_current"] - 1
            worst = max(worst, abs(diff))
            print(f"| {label} | {f1:.2f} | {i1:.4f} | {s['fundamental_current']:.4f} | "
                  f"{ih:.4f} | {s['harmonic_current']:.4f} | {100 * diff:+.2f} % |")
    if args.check is not None and worst > args.check:
        print(f"I_h differs by {100 * worst:.2f} % > {100 * args.check:.2f} %", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
