#!/usr/bin/python3
"""The tables of docs/DRIVE_QUALITY.md, from the outputs of studies/drive_quality/regenerate.sh.

  tables.py points RUN_DIR...      one row per controller of `enmpc run` result folders
  tables.py pulse  SWEEP_CSV...    each family's best feasible point near N = 5, 9, 15, 30
  tables.py versus SWEEP_CSV...    each feasible FCS-MPC point against FOC-SVPWM's and DTC's
                                   harmonic current at the same device switching frequency
  tables.py experiment RUN_DIR...  the paper's experiment (ramp from rest, load step): speed
                                   error, load dip and limits of each controller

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


def front(data, family):
    """A family's feasible points as (f_sw, I_h), the lowest I_h at each f_sw, by f_sw."""
    best = {}
    for r in data:
        if r["label"] != family or not feasible(r):
            continue
        f, i = num(r["steady_switching_hz"]), num(r["harmonic_current"])
        if math.isfinite(f) and math.isfinite(i) and f > 0 and i > 0:
            best[f] = min(best.get(f, math.inf), i)
    return sorted(best.items())


def at(points_, f):
    """I_h of a front at device frequency f, interpolated in log-log between its neighbours
    (the lower envelope of the family there); nan outside the front's range."""
    for (f0, i0), (f1, i1) in zip(points_, points_[1:]):
        if f0 <= f <= f1:
            if f1 == f0:
                return min(i0, i1)
            t = math.log(f / f0) / math.log(f1 / f0)
            return math.exp(math.log(i0) + t * (math.log(i1) - math.log(i0)))
    return math.nan


def versus(sweep_csvs):
    rows = [
        "| point | FCS-MPC λ_u [A²] | device f_sw [Hz] | N | I_h [A] | I_h / OPP "
        "| FOC-SVPWM I_h at f_sw [A] | FCS-MPC / FOC | DTC I_h at f_sw [A] | FCS-MPC / DTC |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for path in sweep_csvs:
        point = os.path.basename(os.path.dirname(os.path.abspath(path)))
        with open(path, newline="", encoding="utf-8") as f:
            data = list(csv.DictReader(f))
        foc, dtc = front(data, "FOC-SVPWM"), front(data, "DTC")
        mpc = [r for r in data if r["label"] == "FCS-MPC N 5" and feasible(r)]
        for r in sorted(mpc, key=lambda r: -num(r["steady_switching_hz"])):
            f, i = num(r["steady_switching_hz"]), num(r["harmonic_current"])
            i_foc, i_dtc = at(foc, f), at(dtc, f)
            rows.append(
                f"| {point} | {num(r['controller.switching_weight']):.3g} | {f:.0f} "
                f"| {num(r['pulse_number']):.1f} | {i:.2f} "
                f"| {num(r['harmonic_current_vs_opp']):.2f} | {fmt(i_foc, 2)} "
                f"| {fmt(i / i_foc, 2)} | {fmt(i_dtc, 2)} | {fmt(i / i_dtc, 2)} |")
    return "\n".join(rows) + "\n"


def experiment(run_dirs):
    rows = [
        "| experiment | controller | device f_sw [Hz] | rms speed error [m/s] "
        "| load dip [m/s] | lowest speed [m/s] | peak current [A] | peak flux [Wb] | violations |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for run in run_dirs:
        for name in sorted(os.listdir(run)):
            summary = os.path.join(run, name, "summary.json")
            if not os.path.isfile(summary):
                continue
            m = json.load(open(summary))
            rows.append(
                f"| {speed_label(run)} | {m.get('label', name)} "
                f"| {fmt(num(m.get('device_switching_hz')), 0)} "
                f"| {fmt(num(m.get('rms_speed_error_continuous')), 4)} "
                f"| {fmt(num(m.get('load_dip')), 4)} "
                f"| {fmt(num(m.get('min_speed')), 3)} | {fmt(num(m.get('max_current')), 1)} "
                f"| {fmt(num(m.get('max_flux')), 3)} | {fmt(num(m.get('constraint_violations')), 0)} |")
    return "\n".join(rows) + "\n"


def main(argv):
    modes = {"points": points, "pulse": pulse, "versus": versus, "experiment": experiment}
    if len(argv) < 3 or argv[1] not in modes:
        sys.exit(__doc__)
    sys.stdout.write(modes[argv[1]](argv[2:]))


if __name__ == "__main__":
    main(sys.argv)
