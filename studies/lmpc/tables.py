#!/usr/bin/python3
"""docs/lmpc.md's carrier and horizon tables, from `enmpc run studies/lmpc/lmpc_study.toml`.

  /usr/bin/python3 studies/lmpc/tables.py carrier|horizons OUT_2MS OUT_0.1MS
  /usr/bin/python3 studies/lmpc/tables.py settings SETTINGS_MD

settings: the `type = "lmpc"` key table of `enmpc settings --markdown` (SETTINGS_MD its output).

From each run's summary.json: rms_speed_error, max_speed_error, transitions_per_s; from the
2 m/s run's trace.csv: "F std", the standard deviation of the sampled F_e over 0.3-0.45 s
(steady speed, before the load step). The defaults (10 kHz, N = 10, N_u = 2) in bold. No
timing reaches a table. Nothing is typed in.
"""
import csv
import json
import math
import os
import sys

WINDOW = (0.3, 0.45)  # s


def runs(out):
    found = {}
    for entry in sorted(os.listdir(out)):
        path = os.path.join(out, entry, "summary.json")
        if os.path.isfile(path):
            found[json.load(open(path))["label"]] = os.path.join(out, entry)
    return found


def summary(folder):
    return json.load(open(os.path.join(folder, "summary.json")))


def force_std(folder):
    f = [float(r["F_e"]) for r in csv.DictReader(open(os.path.join(folder, "trace.csv")))
         if WINDOW[0] <= float(r["t"]) < WINDOW[1]]
    mean = sum(f) / len(f)
    return math.sqrt(sum((x - mean) ** 2 for x in f) / len(f))


def g(x):
    return f"{x:.3g}"


def errors(high, low):
    return [g(high["rms_speed_error"]), g(high["max_speed_error"]),
            g(low["rms_speed_error"]), g(low["max_speed_error"])]


def row(cells, bold):
    if bold:
        cells = [f"**{c}**" for c in cells]
    return "| " + " | ".join(cells) + " |"


def carrier(high, low):
    print("| carrier | 2 m/s rms [m/s] | 2 m/s max | 0.1 m/s rms | 0.1 m/s max "
          "| transitions/s (2 m/s) | F std [N] |")
    print("|---|---|---|---|---|---|---|")
    lines = []
    for label, folder in high.items():
        s = summary(folder)
        c = s["controller"]
        if c["type"] == "lmpc" and (c["N"], c["Nu"]) == (10, 2) and (c["R"], c["K"]) != (1e-3, 150):
            name = f"{c['carrier_frequency'] / 1000:g} kHz, R = {c['R']:g}, K = {c['K']:g}"
            key = (1, c["carrier_frequency"])
        elif c["type"] == "lmpc" and (c["N"], c["Nu"]) == (10, 2):
            name = f"{c['carrier_frequency'] / 1000:g} kHz"
            key = (0, c["carrier_frequency"])
        elif c["type"] == "enmpc":
            name, key = f"ENMPC (Ts = {c['Ts'] * 1e6:g} µs)", (2, 0)
        elif c["type"] == "dtc":
            name, key = label.replace(" us", " µs"), (3, 0)
        else:
            continue
        cells = [name] + errors(s, summary(low[label])) + [
            f"{s['transitions_per_s']:,.0f}", g(force_std(folder))]
        bold = c["type"] == "lmpc" and c["carrier_frequency"] == 10000 and c["R"] == 1e-3
        lines.append((key, row(cells, bold)))
    for _, line in sorted(lines):
        print(line)


def horizons(high, low):
    print("| N | N_u | 2 m/s rms [m/s] | 2 m/s max | 0.1 m/s rms | 0.1 m/s max |")
    print("|---|---|---|---|---|---|")
    lines = []
    for label, folder in high.items():
        s = summary(folder)
        c = s["controller"]
        if c["type"] != "lmpc" or c["carrier_frequency"] != 10000 or c["R"] != 1e-3:
            continue
        cells = [str(c["N"]), str(c["Nu"])] + errors(s, summary(low[label]))
        lines.append(((c["N"], c["Nu"]), row(cells, (c["N"], c["Nu"]) == (10, 2))))
    for _, line in sorted(lines):
        print(line)


def settings(path):
    sections = open(path, encoding="utf-8").read().split("\n### ")
    [lmpc] = [s for s in sections if s.startswith("Controller lmpc ")]
    print(lmpc.split("\n", 1)[1].strip("\n"))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "settings":
        sys.exit(settings(sys.argv[2]))
    if len(sys.argv) != 4 or sys.argv[1] not in ("carrier", "horizons"):
        sys.exit(__doc__)
    {"carrier": carrier, "horizons": horizons}[sys.argv[1]](runs(sys.argv[2]), runs(sys.argv[3]))
