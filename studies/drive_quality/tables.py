#!/usr/bin/python3
"""The tables of docs/DRIVE_QUALITY.md, from the outputs of studies/drive_quality/regenerate.sh.

  tables.py points RUN_DIR...      one row per controller of `enmpc run` result folders
  tables.py pulse  SWEEP_CSV...    each family's best feasible point near N = 5, 9, 15, 30

Nothing is typed in: every number is read from summary.json or a sweep's results.csv.
A point is feasible when it tracks (rms_speed_error_continuous <= FEASIBLE_RMS, no constraint
violation, status ok) and its steady window gave the figures (not null).
"""
import csv
import json
import math
import os
import sys

FEASIBLE_RMS = 0.01  # [m/s] speed tracking as the constraint of the yardstick
PULSE_NUMBERS = (5, 9, 15, 30)
# A point counts for the N whose band holds its pulse number: the bands meet at the geometric
# means of neighbouring N and reach as far again beyond the first and the last.
EDGES = ([PULSE_NUMBERS[0] ** 1.5 / PULSE_NUMBERS[1] ** 0.5] +
         [math.sqrt(a * b) for a, b in zip(PULSE_NUMBERS, PULSE_NUMBERS[1:])] +
         [PULSE_NUMBERS[-1] ** 1.5 / PULSE_NUMBERS[-2] ** 0.5])


def num(value):
    if value is None or value == "" or value == "null":
        return math.nan
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def fmt(value, digits):
    return "–" if not math.isfinite(value) else f"{value:.{digits}f}"


def speed_label(path):
    return os.path.basename(os.path.normpath(path))


def points(run_dirs):
    out = []
    for run in run_dirs:
        for name in sorted(os.listdir(run)):
            summary = os.path.join(run, name, "summary.json")
            if not os.path.isfile(summary):
                continue
            s = json.load(open(summary))
            m = s
            out.append((speed_label(run), s.get("label", name), m))
    rows = [
        "| point | controller | device f_sw [Hz] | N | I_1 [A] | I_h [A] | TDD [%] "
        "| harmonic copper loss [W] | I_h / OPP | total loss [W] | efficiency [%] | rms speed error [m/s] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for point, label, m in out:
        rows.append(
            f"| {point} | {label} | {fmt(num(m.get('steady_switching_hz')), 0)} "
            f"| {fmt(num(m.get('pulse_number')), 1)} | {fmt(num(m.get('fundamental_current')), 2)} "
            f"| {fmt(num(m.get('harmonic_current')), 2)} | {fmt(num(m.get('current_tdd')), 1)} "
            f"| {fmt(num(m.get('harmonic_copper_loss')), 0)} "
            f"| {fmt(num(m.get('harmonic_current_vs_opp')), 2)} | {fmt(num(m.get('total_loss')), 0)} "
            f"| {fmt(num(m.get('efficiency')), 1)} "
            f"| {fmt(num(m.get('rms_speed_error_continuous')), 4)} |")
    return "\n".join(rows) + "\n"


def feasible(row):
    return (row.get("status") == "ok" and num(row.get("constraint_violations")) == 0
            and num(row.get("rms_speed_error_continuous")) <= FEASIBLE_RMS
            and math.isfinite(num(row.get("harmonic_current_vs_opp"))))


def pulse(sweep_csvs):
    header = "| point | controller | " + " | ".join(f"N ≈ {n}" for n in PULSE_NUMBERS) + " |"
    rows = [header, "|---|---|" + "---|" * len(PULSE_NUMBERS)]
    for path in sweep_csvs:
        point = os.path.basename(os.path.dirname(os.path.abspath(path)))
        with open(path, newline="", encoding="utf-8") as f:
            data = list(csv.DictReader(f))
        families = []
        for row in data:
            if row["label"] not in families:
                families.append(row["label"])
        for family in families:
            cells = []
            for i, n in enumerate(PULSE_NUMBERS):
                near = [r for r in data if r["label"] == family and feasible(r)
                        and EDGES[i] <= num(r["pulse_number"]) < EDGES[i + 1]]
                if not near:
                    cells.append("–")
                    continue
                best = min(near, key=lambda r: num(r["harmonic_current_vs_opp"]))
                cells.append(f"{num(best['harmonic_current_vs_opp']):.2f} × "
                             f"({num(best['total_loss']):.0f} W, N {num(best['pulse_number']):.1f})")
            rows.append(f"| {point} | {family} | " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n"


def main(argv):
    if len(argv) < 3 or argv[1] not in ("points", "pulse"):
        sys.exit(__doc__)
    sys.stdout.write(points(argv[2:]) if argv[1] == "points" else pulse(argv[2:]))


if __name__ == "__main__":
    main(sys.argv)
