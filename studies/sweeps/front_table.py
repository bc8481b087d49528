#!/usr/bin/python3
"""The front table of README.md here from a pareto.csv written by `enmpc pareto`.

  /usr/bin/python3 studies/sweeps/front_table.py PARETO_CSV

Prints one Markdown row per front point, families in the file's order: the controller, the
settings its axes gave it, transitions/s and the rms speed error. Nothing is typed in.
"""
import csv
import sys


def number(text):
    """1e6 rather than 1000000, 0.1 as it is."""
    value = float(text)
    if value >= 1000 and value == 10 ** round(len(str(int(value))) - 1):
        return f"1e{len(str(int(value))) - 1}"
    return f"{value:g}"


def setting(row):
    kind = row["controller.type"]
    if kind == "enmpc":
        return f"Nu = {row['axis.controller.nu']}, Pj = {number(row['axis.controller.pj'])}"
    if kind == "dtc":
        period_us = float(row["axis.controller.period"]) * 1e6
        return f"{period_us:g} µs, force band {number(row['axis.controller.force_band'])} N"
    if kind == "foc":
        return f"{float(row['axis.controller.carrier_frequency']) / 1000:g} kHz"
    return ""


def main():
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    print("| controller | setting | transitions/s | rms speed error [m/s] |")
    print("|---|---|---|---|")
    for row in rows:
        print(f"| {row['family']} | {setting(row)} | {float(row['transitions_per_s']):.0f} | "
              f"{float(row['rms_speed_error']):.4g} |")


if __name__ == "__main__":
    main()
