#!/usr/bin/python3
"""Tables of the copper-loss study (studies/tradeoff/tradeoff_loss.toml): per point the
transitions/s, rms_speed_error, ripple_rms (from results.csv) and, from each point's trace
(enmpc sweep --trace-every 1), the rms primary current |i_s| and the mean primary and secondary
copper losses 3/2 Rs |i_s|^2 and 3/2 Rr |i_r|^2, i_r = (lambda_r - Lm i_s) / Lr (plant flux,
Table 2 parameters of the row), all from t = 0.2 s on, sampled at the controller's instants
(the trace rows). Then, per tuned baseline point B, the ENMPC point with fewest transitions
whose rms_speed_error and ripple_rms are both <= B's and whose rms current is <= BOUND x B's.

    /usr/bin/python3 studies/tradeoff/tradeoff_loss.py out/tradeoff_loss [--bound 1.2] [--all]
"""
import argparse
import csv
import json
import math
import os

import numpy as np


def trace_figures(path, row):
    if not os.path.exists(path):
        return {"i_rms": math.nan, "p_cu1": math.nan, "p_cu2": math.nan}
    a = np.genfromtxt(path, delimiter=",", names=True)
    keep = a["t"] >= 0.2
    ia, ib = a["i_alpha"][keep], a["i_beta"][keep]
    la, lb = a["lambda_alpha"][keep], a["lambda_beta"][keep]
    Rs, Rr = float(row["plant.Rs"]), float(row["plant.Rr"])
    Lm, Lr = float(row["plant.Lm"]), float(row["plant.Lr"])
    i2 = ia ** 2 + ib ** 2
    ira, irb = (la - Lm * ia) / Lr, (lb - Lm * ib) / Lr
    return {"i_rms": float(np.sqrt(np.mean(i2))),
            "p_cu1": float(1.5 * Rs * np.mean(i2)),
            "p_cu2": float(1.5 * Rr * np.mean(ira ** 2 + irb ** 2))}


def num(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else math.nan


def rows_of(directory):
    rows = []
    with open(os.path.join(directory, "results.csv"), newline="") as f:
        for r in csv.DictReader(f):
            if r["status"] != "ok":
                continue
            speed = json.loads(r["reference_breakpoints"])[-1][1]
            m = {k: float(r[k]) for k in ("transitions_per_s", "rms_speed_error", "ripple_rms")}
            if r["label"] == "DTC":
                name = f"DTC {num(r, 'axis.controller.period') * 1e6:g} us"
            elif r["label"] == "FOC":
                name = f"FOC {num(r, 'axis.controller.carrier_frequency') / 1000:g} kHz"
            else:
                fw = num(r, "axis.controller.flux_weight")
                name = (f"Ts {num(r, 'axis.controller.Ts') * 1e6:g} us, Nu {num(r, 'axis.controller.nu'):g}, "
                        f"fw {'0' if fw == 0 else '1e6'}, To {num(r, 'axis.controller.offset_time'):g}, "
                        f"Qi {num(r, 'axis.controller.current_weight'):g}, Pj {num(r, 'axis.controller.pj'):g}")
            m.update(trace_figures(os.path.join(directory, "points", r["id"], "trace.csv"), r))
            rows.append((speed, r["label"], name, m))
    return rows


def cells(m):
    return (f"{m['transitions_per_s']:.0f} | {m['rms_speed_error']:.4f} | {m['ripple_rms']:.4f} | "
            f"{m['i_rms']:.1f} | {m['p_cu1']:.0f} | {m['p_cu2']:.0f}")


HEAD = "transitions/s | rms [m/s] | ripple_rms [m/s] | i rms [A] | P_cu1 [W] | P_cu2 [W]"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("store")
    ap.add_argument("--bound", type=float, default=1.2)
    ap.add_argument("--all", action="store_true", help="also print every point")
    a = ap.parse_args()
    rows = rows_of(a.store)
    if a.all:
        print(f"| speed [m/s] | point | {HEAD} |")
        print("|---|---|---|---|---|---|---|---|")
        for speed, _, name, m in rows:
            print(f"| {speed:g} | {name} | {cells(m)} |")
        print()
    print(f"Baselines:\n\n| speed [m/s] | B | {HEAD} |\n|---|---|---|---|---|---|---|---|")
    base = [r for r in rows if r[1] in ("DTC", "FOC")]
    for speed, _, name, m in base:
        print(f"| {speed:g} | {name} | {cells(m)} |")
    for bound in (None, a.bound):
        what = "no current bound" if bound is None else f"rms current <= {bound:g} x B's"
        print(f"\nDominance ({what}): fewest transitions with rms and ripple both <= B's\n")
        print(f"| speed [m/s] | B | B transitions/s | best ENMPC point | {HEAD} | ratio |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for speed, _, bname, b in base:
            ok = [(n, m) for sp, lab, n, m in rows if sp == speed and lab == "ENMPC"
                  and m["rms_speed_error"] <= b["rms_speed_error"] and m["ripple_rms"] <= b["ripple_rms"]
                  and (bound is None or m["i_rms"] <= bound * b["i_rms"])]
            if ok:
                n, m = min(ok, key=lambda c: c[1]["transitions_per_s"])
                print(f"| {speed:g} | {bname} | {b['transitions_per_s']:.0f} | {n} | {cells(m)} | "
                      f"{100 * m['transitions_per_s'] / b['transitions_per_s']:.0f} % |")
            else:
                print(f"| {speed:g} | {bname} | {b['transitions_per_s']:.0f} | none | – | – | – | – | – | – | not reached |")
    # Per speed and Q_i: the point with fewest transitions at rms current <= bound x 9 A whose
    # rms error is <= 0.0095 m/s (about DTC 100 us's), the "best found" when nothing wins.
    print(f"\nBest per speed and Q_i at rms current <= {a.bound:g} x the mean baseline current and "
          "rms <= DTC 100 us's (fewest transitions):\n")
    print(f"| speed [m/s] | Q_i | point | {HEAD} |\n|---|---|---|---|---|---|---|---|---|")
    for speed in sorted({r[0] for r in rows}, reverse=True):
        bs = [m for sp, lab, n, m in base if sp == speed]
        dtc100 = [m for sp, lab, n, m in base if sp == speed and n == "DTC 100 us"]
        i_ref = float(np.mean([m["i_rms"] for m in bs])) if bs else 9.0
        rms_ref = dtc100[0]["rms_speed_error"] if dtc100 else 0.0095
        for qi in sorted({n.split("Qi ")[1].split(",")[0] for sp, lab, n, m in rows
                          if lab == "ENMPC" and sp == speed}, key=float):
            ok = [(n, m) for sp, lab, n, m in rows if sp == speed and lab == "ENMPC"
                  and f"Qi {qi}," in n and m["i_rms"] <= a.bound * i_ref
                  and m["rms_speed_error"] <= rms_ref]
            if ok:
                n, m = min(ok, key=lambda c: c[1]["transitions_per_s"])
                print(f"| {speed:g} | {qi} | {n} | {cells(m)} |")
            else:
                print(f"| {speed:g} | {qi} | none | – | – | – | – | – | – |")


if __name__ == "__main__":
    main()
