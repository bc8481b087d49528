#!/usr/bin/python3
"""docs/controller.md's result tables.

  /usr/bin/python3 tools/controller_tables.py infeasible RUN_DIR
  /usr/bin/python3 tools/controller_tables.py loss|loss_enmpc TEST_OUTPUT

infeasible: the least-violating row, from the summary.json of
`enmpc run scenarios/converters/npc3.toml --rs-scale 0.5 --speed 0.1`.
loss, loss_enmpc: from the lines tests/test_loss_minimising_flux.cpp prints
(`test_loss_minimising_flux --gtest_filter='LossMinimisingFlux.*Draws*'`):
  LABEL: |lambda_r| F Wb, rms |i_s| I A, copper loss P W, v(1 s) V m/s
  ENMPC FORMULATION, RULE flux: |lambda_r| F Wb, copper loss P W
Nothing is typed in but the row names.
"""
import json
import os
import re
import sys


def infeasible(out):
    [entry] = [e for e in sorted(os.listdir(out)) if os.path.isdir(os.path.join(out, e))]
    s = json.load(open(os.path.join(out, entry, "summary.json")))
    steps = round(s["duration"] / s["controller"]["Ts"])
    print("| policy | rms current | max current | max flux | steps beyond a limit | steps with "
          "nothing feasible | transitions/s | rms speed error | max speed error |")
    print("|---|---|---|---|---|---|---|---|---|")
    print(f"| least-violating sequence | {s['rms_current']:.1f} A | {s['max_current']:.1f} A "
          f"| {s['max_flux']:.2f} Wb | {s['constraint_violations']} of {steps} "
          f"| {s['infeasible_steps']} of {steps} | {s['transitions_per_s']:.0f} "
          f"| {s['rms_speed_error']:.3f} m/s | {s['max_speed_error']:.2f} m/s |")


STEADY = re.compile(r"^(?P<label>[^:]+): \|lambda_r\| (?P<flux>\S+) Wb, rms \|i_s\| (?P<i>\S+) A, "
                    r"copper loss (?P<p>\S+) W")
ENMPC = re.compile(r"^ENMPC (?P<formulation>\S+), (?P<rule>\S+) flux: \|lambda_r\| (?P<flux>\S+) Wb, "
                   r"copper loss (?P<p>\S+) W$")


def change(new, old):
    return f"{new:.0f} W ({(new - old) / old * 100:+.0f} %)".replace("-", "−")


def loss(path):
    runs = {m["label"]: m for line in open(path, encoding="utf-8") if (m := STEADY.match(line))}
    print("| controller | flux reference | mean \\|λr\\| | rms \\|i_s\\| | copper loss |")
    print("|---|---|---|---|---|")
    for ctrl, name, fixed in (("FOC", "FOC 5 kHz", "fixed 0.2 Wb"),
                              ("DTC", "DTC 100 µs", "fixed \\|λs\\|* = 0.16 Wb")):
        f, r = runs[f"{ctrl} fixed"], runs[f"{ctrl} loss-minimising"]
        print(f"| {name} | {fixed} | {float(f['flux']):.3f} Wb | {float(f['i']):.2f} A "
              f"| {float(f['p']):.0f} W |")
        print(f"| {name} | loss-minimising | {float(r['flux']):.3f} Wb | {float(r['i']):.2f} A "
              f"| {change(float(r['p']), float(f['p']))} |")


def loss_enmpc(path):
    runs = {(m["formulation"], m["rule"]): m for line in open(path, encoding="utf-8")
            if (m := ENMPC.match(line.rstrip("\n")))}
    print("| formulation | flux reference | mean \\|λr\\| | copper loss |")
    print("|---|---|---|---|")
    for formulation, name, fixed in (("paper", "objective (13)", "none (as printed)"),
                                     ("tradeoff", "trade-off", "fixed λ* = 0.3 Wb, Q_λ = 1e6")):
        f, r = runs[(formulation, "fixed")], runs[(formulation, "loss-minimising")]
        print(f"| {name} | {fixed} | {float(f['flux']):.3f} Wb | {float(f['p']):.0f} W |")
        print(f"| {name} | loss-minimising, Q_λ = 1e8 | {float(r['flux']):.3f} Wb "
              f"| {change(float(r['p']), float(f['p']))} |")


if __name__ == "__main__":
    table = {"infeasible": infeasible, "loss": loss, "loss_enmpc": loss_enmpc}
    if len(sys.argv) != 3 or sys.argv[1] not in table:
        sys.exit(__doc__)
    table[sys.argv[1]](sys.argv[2])
