#!/usr/bin/python3
"""The switching/tracking trade-off study of studies/tradeoff/README.md, over `enmpc run`.

  /usr/bin/python3 studies/tradeoff/tradeoff_study.py [--enmpc PATH] [--offline] [--only baselines|knob|front]
  /usr/bin/python3 studies/tradeoff/tradeoff_study.py --store OUT/tradeoff_high_speed [--store OUT/...]

Prints the Markdown tables of studies/tradeoff/README.md: the tuned baselines (DTC at 10, 25, 50,
100 us, FOC at 2, 5, 10 kHz), the knob curve (transitions, rms and ripple against Pj for
Nu = 1..3), and for every baseline point B at 2 m/s and 0.1 m/s the ENMPC point with the fewest
transitions whose rms_speed_error and ripple_rms are both <= B's. --offline adds the offline
reference (Nu = 5, exact, no time limit; ~20 s per run). Every number is computed here from
enmpc's outputs; nothing is typed in. It stands in for `enmpc sweep`/`enmpc pareto`,
which had not landed when this study was made.

--store DIR reads the results.csv of `enmpc sweep studies/tradeoff/tradeoff_*_speed.toml` (studies/tradeoff/README.md,
sections 8 and 9) instead of running anything, and prints from it every point (with its rms
current, mean flux and copper losses from its trace) and the dominance tables (best ENMPC point
per baseline point B, and the ratio; also with the copper loss bounded to 1.2 and 2 x B's).
--metrics continuous uses the continuous-time (plant sub-step) rms, ripple and dip instead of
the ones sampled at the controller's instants. Nothing is typed in.
"""
import csv
import json
import argparse
import math

import numpy as np
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tradeoff_lib as L  # noqa: E402

SPEEDS = (2.0, 0.1)
DTC_PERIODS = (10e-6, 25e-6, 50e-6, 100e-6)
FOC_CARRIERS = (2000.0, 5000.0, 10000.0)
PJ = (1.0, 10.0, 100.0, 300.0, 1e3, 3e3, 1e4, 3e4)
NU = (1, 2, 3)
OFFLINE_PJ = (100.0, 1e3, 3e3, 1e4)


def baselines():
    rows = []
    for speed in SPEEDS:
        for period in DTC_PERIODS:
            m = L.run(L.experiment(speed), {"type": "dtc", "period": period})
            rows.append((speed, f"DTC {period * 1e6:g} us", m))
        for carrier in FOC_CARRIERS:
            m = L.run(L.experiment(speed), {"type": "foc", "carrier_frequency": carrier})
            rows.append((speed, f"FOC {carrier / 1000:g} kHz", m))
    return rows


def enmpc_family(nus=NU, pjs=PJ, extra=None):
    rows = []
    for speed in SPEEDS:
        for nu in nus:
            for pj in pjs:
                c = {"type": "enmpc", "formulation": "tradeoff", "nu": nu, "pj": pj}
                c.update(extra or {})
                rows.append((speed, nu, pj, L.run(L.experiment(speed), c)))
    return rows


def fmt_m(m):
    recovery = m["load_recovery_time"]
    recovery = "never" if recovery != recovery else f"{recovery * 1e3:.1f}"  # NaN: never
    return (f"{m['transitions_per_s']:.0f} | {m['rms_speed_error']:.4f} | {m['ripple_rms']:.4f} | "
            f"{m['load_dip']:.4f} | {recovery}")


def print_baselines(rows):
    print("| speed [m/s] | baseline | transitions/s | rms [m/s] | ripple_rms [m/s] | load_dip [m/s] "
          "| load_recovery [ms] |")
    print("|---|---|---|---|---|---|---|")
    for speed, label, m in rows:
        print(f"| {speed:g} | {label} | {fmt_m(m)} |")


def print_knob(family):
    print("| speed [m/s] | Nu | Pj | transitions/s | rms [m/s] | ripple_rms [m/s] | load_dip [m/s] "
          "| load_recovery [ms] |")
    print("|---|---|---|---|---|---|---|---|")
    for speed, nu, pj, m in family:
        print(f"| {speed:g} | {nu} | {pj:g} | {fmt_m(m)} |")


def best_for(b, candidates):
    ok = [c for c in candidates
          if c[-1]["rms_speed_error"] <= b["rms_speed_error"] and
          c[-1]["ripple_rms"] <= b["ripple_rms"]]
    return min(ok, key=lambda c: c[-1]["transitions_per_s"]) if ok else None


def print_front(base, family, offline):
    print("| speed [m/s] | B | B transitions/s | B rms | B ripple | best ENMPC (Nu, Pj) | its "
          "transitions/s | rms | ripple | ratio | offline (Nu 5) transitions/s | offline ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for speed, label, b in base:
        fam = [c for c in family if c[0] == speed]
        best = best_for(b, fam)
        off = best_for(b, [c for c in offline if c[0] == speed]) if offline else None
        cells = [f"{speed:g}", label, f"{b['transitions_per_s']:.0f}",
                 f"{b['rms_speed_error']:.4f}", f"{b['ripple_rms']:.4f}"]
        if best:
            m = best[-1]
            cells += [f"Nu {best[1]}, Pj {best[2]:g}", f"{m['transitions_per_s']:.0f}",
                      f"{m['rms_speed_error']:.4f}", f"{m['ripple_rms']:.4f}",
                      f"{100 * m['transitions_per_s'] / b['transitions_per_s']:.0f} %"]
        else:
            cells += ["none", "–", "–", "–", "not reached"]
        if offline:
            cells += ([f"{off[-1]['transitions_per_s']:.0f}",
                       f"{100 * off[-1]['transitions_per_s'] / b['transitions_per_s']:.0f} %"]
                      if off else ["none", "not reached"])
        else:
            cells += ["–", "–"]
        print("| " + " | ".join(cells) + " |")


def store_rows(directory, metrics="sampled"):
    """(speed, label, setting, metrics) of every `ok` row of DIR/results.csv. With
    metrics="continuous", rms_speed_error, ripple_rms and load_dip are the plant-sub-step
    (continuous-time) ones of docs/metrics.md, under the same names here."""
    rows = []
    with open(os.path.join(directory, "results.csv"), newline="") as f:
        for r in csv.DictReader(f):
            if r["status"] != "ok":
                continue
            keys = ("transitions_per_s", "rms_speed_error", "ripple_rms", "load_dip",
                    "load_recovery_time")
            m = {k: float(r[k]) if r[k] else float("nan") for k in keys}  # "": never
            if metrics == "continuous":
                for k in ("rms_speed_error", "ripple_rms", "load_dip"):
                    m[k] = float(r[CONTINUOUS[k]])
            label = "DTC" if r["label"].startswith("DTC") else r["label"]  # one row per Ts
            if label == "DTC":
                setting = f"DTC {float(r['controller.Ts']) * 1e6:g} us"
            elif r["label"] == "FOC":
                setting = f"FOC {float(r['axis.controller.carrier_frequency']) / 1000:g} kHz"
            else:
                setting = f"{r['label']}, Pj {float(r['axis.controller.pj']):g}"
            speed = json.loads(r["reference_breakpoints"])[-1][1]  # the held final speed
            plant = {k: float(r[f"plant.{k}"]) for k in ("Rs", "Rr", "Lm", "Lr")}
            m.update(trace_figures(os.path.join(directory, "points", r["id"], "trace.csv"), plant))
            rows.append((speed, label, setting, m))
    return rows


# The continuous-time (plant sub-step) counterparts of the sampled metrics (docs/metrics.md).
CONTINUOUS = {"rms_speed_error": "rms_speed_error_continuous",
              "ripple_rms": "ripple_rms_continuous", "load_dip": "load_dip_continuous"}


def trace_figures(path, plant):
    """From 0.2 s on, at the trace rows: rms primary current |i_s|, mean secondary flux
    |lambda_r| and the mean copper losses of the primary and the secondary,
    3/2 Rs |i_s|^2 and 3/2 Rr |i_r|^2 with i_r = (lambda_r - Lm i_s) / Lr (eq 2 solved for
    i_r; the 3/2 of the amplitude-invariant alpha-beta frame), if the sweep wrote this point's
    trace (`enmpc sweep --trace-every 1`); NaN otherwise."""
    if not os.path.exists(path):
        return {k: math.nan for k in ("i_rms", "flux_mean", "p_cu_s", "p_cu_r", "p_cu")}
    a = np.genfromtxt(path, delimiter=",", names=True)
    keep = a["t"] >= 0.2
    ia, ib = a["i_alpha"][keep], a["i_beta"][keep]
    la, lb = a["lambda_alpha"][keep], a["lambda_beta"][keep]
    i2 = ia ** 2 + ib ** 2
    ir2 = ((la - plant["Lm"] * ia) ** 2 + (lb - plant["Lm"] * ib) ** 2) / plant["Lr"] ** 2
    p_s = float(np.mean(1.5 * plant["Rs"] * i2))
    p_r = float(np.mean(1.5 * plant["Rr"] * ir2))
    return {"i_rms": float(np.sqrt(np.mean(i2))), "flux_mean": float(np.mean(np.hypot(la, lb))),
            "p_cu_s": p_s, "p_cu_r": p_r, "p_cu": p_s + p_r}


def print_dominance(rows, loss_bound=None):
    """Per baseline point B: the ENMPC point with fewest transitions whose rms_speed_error and
    ripple_rms are both <= B's (and, with loss_bound, whose copper loss is <= bound x B's)."""
    print("| speed [m/s] | B | B transitions/s | B rms | B ripple | B i rms [A] | B copper loss [W] "
          "| best ENMPC point | its transitions/s | rms | ripple | i rms [A] | copper loss [W] "
          "| ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for speed, label, setting, b in rows:
        if label not in ("DTC", "FOC"):
            continue
        fam = [(s, m) for sp, lab, s, m in rows if sp == speed and lab.startswith("ENMPC")]
        ok = [c for c in fam if c[1]["rms_speed_error"] <= b["rms_speed_error"] and
              c[1]["ripple_rms"] <= b["ripple_rms"] and
              (loss_bound is None or c[1]["p_cu"] <= loss_bound * b["p_cu"])]
        cells = [f"{speed:g}", setting, f"{b['transitions_per_s']:.0f}",
                 f"{b['rms_speed_error']:.4f}", f"{b['ripple_rms']:.4f}", f"{b['i_rms']:.1f}",
                 f"{b['p_cu']:.0f}"]
        if ok:
            s, m = min(ok, key=lambda c: c[1]["transitions_per_s"])
            cells += [s, f"{m['transitions_per_s']:.0f}", f"{m['rms_speed_error']:.4f}",
                      f"{m['ripple_rms']:.4f}", f"{m['i_rms']:.1f}", f"{m['p_cu']:.0f}",
                      f"{100 * m['transitions_per_s'] / b['transitions_per_s']:.0f} %"]
        else:
            cells += ["none", "–", "–", "–", "–", "–", "not reached"]
        print("| " + " | ".join(cells) + " |")


def print_store(directories, metrics):
    rows = [row for d in directories for row in store_rows(d, metrics)]
    print(f"Metrics: {metrics} (docs/metrics.md).\n")
    print("| speed [m/s] | point | transitions/s | rms [m/s] | ripple_rms [m/s] | load_dip [m/s] "
          "| load_recovery [ms] | i rms [A] | mean flux [Wb] | copper loss primary + secondary [W] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for speed, _, setting, m in rows:
        print(f"| {speed:g} | {setting} | {fmt_m(m)} | {m['i_rms']:.1f} | {m['flux_mean']:.3f} "
              f"| {m['p_cu_s']:.0f} + {m['p_cu_r']:.0f} |")
    print("\n#### Dominance: rms and ripple at or below B's\n")
    print_dominance(rows)
    for bound in (1.2, 2.0):
        print(f"\n#### Dominance with the copper loss at most {bound:g} x B's\n")
        print_dominance(rows, loss_bound=bound)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--store", action="append", help="a sweep folder (holds results.csv)")
    ap.add_argument("--enmpc", default=L.ENMPC)
    ap.add_argument("--offline", action="store_true")
    ap.add_argument("--only", choices=("baselines", "knob", "front"))
    ap.add_argument("--metrics", choices=("sampled", "continuous"), default="sampled",
                    help="with --store: the sampled metrics or their continuous-time ones")
    a = ap.parse_args()
    if a.store:
        print_store(a.store, a.metrics)
        return
    L.ENMPC = a.enmpc
    base = baselines() if a.only in (None, "baselines", "front") else []
    if a.only in (None, "baselines"):
        print("### Tuned baselines\n")
        print_baselines(base)
        print()
    family = enmpc_family() if a.only in (None, "knob", "front") else []
    if a.only in (None, "knob"):
        print("### ENMPC (trade-off formulation): the knob curve\n")
        print_knob(family)
        print()
    offline = []
    if a.offline:
        offline = enmpc_family(nus=(5,), pjs=OFFLINE_PJ)
        print("### Offline reference: Nu = 5, exact, schedule 5 x Ts, 4Ts, 4Ts, 8Ts\n")
        print_knob(offline)
        print()
    if a.only in (None, "front"):
        print("### Fewest ENMPC transitions at or below each baseline's rms and ripple\n")
        print_front(base, family, offline)


if __name__ == "__main__":
    main()
