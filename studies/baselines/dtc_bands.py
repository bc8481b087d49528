#!/usr/bin/python3
"""Choose DTC's hysteresis bands from `enmpc sweep studies/baselines/dtc_bands.toml` (studies/baselines/README.md).

  /usr/bin/python3 studies/baselines/dtc_bands.py OUT/dtc_bands/results.csv [PART]

PART (grid, front or choice) prints only that part: the blocks README.md holds
(studies/baselines/regenerate.sh); without it, all three.

A pair (flux_band, force_band) is admissible at a sampling period Ts if it starts from rest and
tracks both experiments: status ok and rms_speed_error <= 0.1 m/s at 2 m/s and at 0.1 m/s.
For it, r = the larger of the two experiments' ripple_rms and n = the mean of their
transitions/s. Rules, per Ts, among the admissible pairs:

  knee (the one used): minimise r * n, the point of the (n, r) front where halving the ripple
      would cost doubling the transitions; pairs within 2 % go to the fewer transitions.
  min-ripple (printed for comparison): minimise r; pairs within 2 % go
      to the fewer transitions. It picks the grid's narrowest bands wherever Ts allows them.

The Ts-independent default: the pair whose worst excess over the per-Ts knee, max over Ts of
(r n) / min(r n), is smallest. Prints the whole grid, the front per Ts and the choices; nothing
is typed in.
"""
import csv
import sys
from collections import defaultdict

TRACK_RMS = 0.1  # m/s: "tracks"
NEAR_TIE = 0.02  # relative
PARTS = ("all", "grid", "front", "choice")


def pick(cands, score):
    best = min(score(c) for c in cands)
    near = [c for c in cands if score(c) <= best * (1 + NEAR_TIE)]
    return min(near, key=lambda c: (c["n"], score(c), c["pair"])), len(near)


def main(path, part="all"):
    def out(section, *text):
        if part in ("all", section):
            print(*text)

    rows = list(csv.DictReader(open(path, newline="")))
    grid = defaultdict(dict)  # (Ts, flux_band, force_band) -> speed -> row
    for r in rows:
        key = (float(r["controller.Ts"]), float(r["controller.flux_band"]),
               float(r["controller.force_band"]))
        grid[key][float(r["axis.reference.speed"])] = r

    def f(r, name):
        return float(r[name]) if r["status"] == "ok" else float("nan")

    out("grid", "| Ts [us] | flux band [Wb] | force band [N] | tracks | transitions/s (2 / 0.1 m/s) "
          "| rms [m/s] (2 / 0.1) | ripple_rms [m/s] (2 / 0.1) | load_dip [m/s] (2 / 0.1) "
          "| r [m/s] | r n [m/s²] |")
    out("grid", "|---|---|---|---|---|---|---|---|---|---|")
    by_ts = defaultdict(list)
    for key in sorted(grid):
        hi, lo = grid[key].get(2.0), grid[key].get(0.1)
        if hi is None or lo is None:
            continue
        ok = all(r["status"] == "ok" and float(r["rms_speed_error"]) <= TRACK_RMS
                 for r in (hi, lo))
        r_ = max(f(hi, "ripple_rms"), f(lo, "ripple_rms"))
        n = (f(hi, "transitions_per_s") + f(lo, "transitions_per_s")) / 2
        out("grid", f"| {key[0] * 1e6:g} | {key[1]:g} | {key[2]:g} | {'yes' if ok else 'no'} "
              f"| {f(hi, 'transitions_per_s'):.0f} / {f(lo, 'transitions_per_s'):.0f} "
              f"| {f(hi, 'rms_speed_error'):.4f} / {f(lo, 'rms_speed_error'):.4f} "
              f"| {f(hi, 'ripple_rms'):.4f} / {f(lo, 'ripple_rms'):.4f} "
              f"| {f(hi, 'load_dip'):.4f} / {f(lo, 'load_dip'):.4f} | {r_:.5f} | {r_ * n:.2f} |")
        if ok:
            by_ts[key[0]].append({"pair": key[1:], "r": r_, "n": n})

    out("front", ("\n" if part == "all" else "") + "Front per Ts (admissible pairs not beaten in both n and r), fewest transitions first:\n")
    out("front", "| Ts [us] | front: n [1/s], r [m/s] (flux band Wb / force band N) |")
    out("front", "|---|---|")
    for ts in sorted(by_ts):
        front, best = [], float("inf")
        for c in sorted(by_ts[ts], key=lambda c: (c["n"], c["r"])):
            if c["r"] < best:
                front.append(c)
                best = c["r"]
        cells = "; ".join(f"{c['n']:.0f}, {c['r']:.5f} ({c['pair'][0]:g} / {c['pair'][1]:g})"
                          for c in front)
        out("front", f"| {ts * 1e6:g} | {cells} |")

    out("choice", ("\n" if part == "all" else "") + "| Ts [us] | rule | flux band [Wb] | force band [N] | r [m/s] | n [1/s] | r n "
          "| pairs within 2 % |")
    out("choice", "|---|---|---|---|---|---|---|---|")
    knee_min = {}
    for ts in sorted(by_ts):
        for name, score in (("knee", lambda c: c["r"] * c["n"]), ("min-ripple", lambda c: c["r"])):
            c, near = pick(by_ts[ts], score)
            if name == "knee":
                knee_min[ts] = min(x["r"] * x["n"] for x in by_ts[ts])
            out("choice", f"| {ts * 1e6:g} | {name} | {c['pair'][0]:g} | {c['pair'][1]:g} | {c['r']:.5f} "
                  f"| {c['n']:.0f} | {c['r'] * c['n']:.2f} | {near} |")

    excess = defaultdict(dict)
    for ts, cands in by_ts.items():
        for c in cands:
            excess[c["pair"]][ts] = c["r"] * c["n"] / knee_min[ts]
    everywhere = [(max(e.values()), p, e) for p, e in excess.items() if len(e) == len(by_ts)]
    worst, pair, e = min(everywhere)
    cells = ", ".join(f"{ts * 1e6:g} us {e[ts]:.2f}" for ts in sorted(e))
    out("choice", f"\nTs-independent default: flux band {pair[0]:g} Wb, force band {pair[1]:g} N; "
          f"r n / per-Ts knee: {cells} (worst {worst:.2f})")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3) or sys.argv[2:] and sys.argv[2] not in PARTS:
        sys.exit(__doc__)
    main(*sys.argv[1:])
