"""Helpers of the switching/tracking trade-off study (studies/tradeoff/README.md).

Runs `enmpc run` on generated scenario files and reads summary.json; ripple_rms, load_dip and
load_recovery_time come from summary.json, or, from a build that does not write them, are
recomputed from trace.csv with the definitions of docs/metrics.md. Debian's /usr/bin/python3
(numpy).
"""
import json
import os
import subprocess
import tempfile

import numpy as np

ENMPC = os.environ.get("ENMPC", "build/release/apps/enmpc/enmpc")
EXCLUDE = 0.05  # s excluded after each reference corner and load step (ripple_rms)
BAND = 0.003  # m/s: recovery band floor (the settling band of docs/metrics.md)


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(v)


def experiment(speed):
    """The paper's experiments (Figs 3, 4): 0 -> speed in 0.2 s, load 350 -> 500 N at 0.5 s."""
    return {"duration": 1.0, "speed": speed, "ramp_time": 0.2, "load": 350.0,
            "step": 500.0, "step_time": 0.5}


def scenario_text(exp, controller):
    lines = [f'name = "study"', f"duration = {exp['duration']}", "vdc = 400.0",
             "[reference]", f"speed = {exp['speed']}", f"ramp_time = {exp['ramp_time']}",
             "[load]", f"initial = {exp['load']}",
             f"steps = [[{exp['step_time']}, {exp['step']}]]", "[[controller]]",
             'label = "c"']
    for key, value in controller.items():
        lines.append(f"{key} = {toml_value(value)}")
    return "\n".join(lines) + "\n"


def metrics_from_trace(trace, exp):
    t, w, v = trace[:, 0], trace[:, 1], trace[:, 2]
    e = v - w
    corners = [0.0, exp["ramp_time"], exp["step_time"]]
    keep = t >= exp["ramp_time"]
    for c in corners:
        keep &= ~((t >= c) & (t < c + EXCLUDE))
    ripple = float(np.sqrt(np.mean(e[keep] ** 2)))
    after = t >= exp["step_time"]
    dip = float(np.max(np.abs(e[after])))
    # Recovery: the 5 ms mean error enters and stays within max(10 % of the dip, 3 mm/s,
    # 2 x ripple_rms) -- a controller's own slow ripple is not a disturbance still acting.
    dt = t[1] - t[0]
    n = max(1, int(round(0.005 / dt)))
    mean = np.convolve(e, np.ones(n) / n, mode="full")[: len(e)]  # trailing mean
    outside = after & (np.abs(mean) > max(0.1 * dip, BAND, 2 * ripple))
    outside &= t < exp["step_time"] + 0.25  # the recovery window of docs/metrics.md
    idx = np.nonzero(outside)[0]
    recovery = float(t[idx[-1]] + dt - exp["step_time"]) if len(idx) else 0.0
    if len(idx) and t[idx[-1]] + dt >= exp["step_time"] + 0.25 - 1e-12:
        recovery = -1.0
    return {"ripple_rms": ripple, "load_dip": dip, "load_recovery_time": recovery}


def run(exp, controller, extra_args=()):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "s.toml")
        with open(path, "w") as f:
            f.write(scenario_text(exp, controller))
        out = os.path.join(tmp, "out")
        subprocess.run([ENMPC, "run", path, "--out", out, "--quiet", *extra_args], check=True)
        with open(os.path.join(out, "c", "summary.json")) as f:
            s = json.load(f)
        if s.get("status") != "ok":
            return {"status": s.get("status"), "transitions_per_s": float("nan"),
                    "rms_speed_error": float("inf"), "ripple_rms": float("inf"),
                    "load_dip": float("inf"), "load_recovery_time": float("inf")}
        trace = np.loadtxt(os.path.join(out, "c", "trace.csv"), delimiter=",", skiprows=1,
                           usecols=(0, 1, 2))
    m = {k: s[k] for k in ("transitions_per_s", "rms_speed_error", "max_speed_error",
                          "settling_time_start", "infeasible_steps", "nodes_per_step")}
    m.update(metrics_from_trace(trace, exp))
    for k in ("ripple_rms", "load_dip", "load_recovery_time"):
        if k in s:
            m[k] = s[k] if s[k] is not None else float("nan")  # null: never recovered
    return m
