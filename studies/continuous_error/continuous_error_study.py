#!/usr/bin/python3
"""Sampled against continuous-time speed error (docs/metrics.md "Continuous-time error").

  /usr/bin/python3 studies/continuous_error/continuous_error_study.py [--enmpc PATH]

Runs `enmpc run --no-trace --quiet` (one process at a time) on the paper's two experiments
(0 -> w in 0.2 s, load 350 -> 500 N at 0.5 s, 1 s, Vdc = 400 V) for the tuned baselines of
studies/tradeoff/README.md section 1 (DTC at 10, 25, 50, 100 us; FOC at 2, 5, 10 kHz) and a few
ENMPC points (the paper's objective at its defaults; the trade-off settings of
studies/tradeoff/tradeoff_*_speed.toml), each at the default 10 plant sub-steps and again at 20,
and prints one Markdown table: rms_speed_error, ripple_rms and load_dip sampled and continuous,
the continuous ripple at 20 sub-steps, and rms_current. Every number is read from summary.json;
nothing is typed in. About 15 s on one core.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

# tradeoff_lib.py, the trade-off study's helpers, is in studies/tradeoff beside this folder.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "tradeoff"))
import tradeoff_lib as L  # noqa: E402

POINTS = [("DTC 10 us", {"type": "dtc", "period": 10e-6}),
          ("DTC 25 us", {"type": "dtc", "period": 25e-6}),
          ("DTC 50 us", {"type": "dtc", "period": 50e-6}),
          ("DTC 100 us", {"type": "dtc", "period": 100e-6}),
          ("FOC 2 kHz", {"type": "foc", "carrier_frequency": 2000.0}),
          ("FOC 5 kHz", {"type": "foc", "carrier_frequency": 5000.0}),
          ("FOC 10 kHz", {"type": "foc", "carrier_frequency": 10000.0}),
          ("ENMPC paper (13), 100 us, Nu 1", {"type": "enmpc", "formulation": "paper", "nu": 1}),
          ("ENMPC tradeoff 100 us, Nu 2, Pj 3000",
           {"type": "enmpc", "formulation": "tradeoff", "nu": 2, "pj": 3000.0, "Ts": 1e-4,
            "schedule": [1, 1, 4, 4, 8], "flux_weight": 1e6, "offset_time": 0.05}),
          ("ENMPC tradeoff 50 us fw0, Nu 2, Pj 300",
           {"type": "enmpc", "formulation": "tradeoff", "nu": 2, "pj": 300.0, "Ts": 5e-5,
            "schedule": [1, 1, 8, 8, 16], "flux_weight": 0.0, "offset_time": 0.005}),
          ("ENMPC tradeoff 10 us fw0, Nu 2, Pj 100",
           {"type": "enmpc", "formulation": "tradeoff", "nu": 2, "pj": 100.0, "Ts": 1e-5,
            "schedule": [1, 1, 40, 40, 80], "flux_weight": 0.0, "offset_time": 0.01})]

KEYS = ("transitions_per_s", "rms_speed_error", "rms_speed_error_continuous", "ripple_rms",
        "ripple_rms_continuous", "load_dip", "load_dip_continuous", "rms_current")


def summary(enmpc, speed, controller, substeps):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "s.toml")
        with open(path, "w") as f:
            f.write(L.scenario_text(L.experiment(speed), controller))
        out = os.path.join(tmp, "out")
        subprocess.run([enmpc, "run", path, "--out", out, "--quiet", "--no-trace",
                        "--substeps", str(substeps)], check=True)
        with open(os.path.join(out, "c", "summary.json")) as f:
            return json.load(f)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--enmpc", default=L.ENMPC)
    args = parser.parse_args()
    print("| speed [m/s] | controller | transitions/s | rms sampled | rms continuous | "
          "ripple sampled | ripple continuous | continuous / sampled | ripple continuous, "
          "20 sub-steps | dip sampled | dip continuous | rms current [A] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for speed in (2.0, 0.1):
        for label, controller in POINTS:
            s = summary(args.enmpc, speed, controller, 10)
            fine = summary(args.enmpc, speed, controller, 20)
            if s["status"] != "ok":
                print(f"| {speed:g} | {label} | {s['status']} | | | | | | | | | |")
                continue
            m = {k: s[k] for k in KEYS}
            ratio = (m["ripple_rms_continuous"] / m["ripple_rms"] if m["ripple_rms"] > 0
                     else float("inf"))
            print(f"| {speed:g} | {label} | {m['transitions_per_s']:.0f} | "
                  f"{m['rms_speed_error']:.4g} | {m['rms_speed_error_continuous']:.4g} | "
                  f"{m['ripple_rms']:.4g} | {m['ripple_rms_continuous']:.4g} | {ratio:.3f} | "
                  f"{fine['ripple_rms_continuous']:.4g} | {m['load_dip']:.4g} | "
                  f"{m['load_dip_continuous']:.4g} | {m['rms_current']:.2f} |")


if __name__ == "__main__":
    main()
