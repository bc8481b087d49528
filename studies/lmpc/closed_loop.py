#!/usr/bin/python3
"""docs/lmpc.md's closed-loop table, from the lines tests/test_lmpc.cpp's LmpcClosedLoop tests
print (`test_lmpc --gtest_filter=LmpcClosedLoop.*`):

  LABEL: rms R m/s, max M m/s, peak F Wb I A, T transitions/s
  sampled |i| <= S A

  /usr/bin/python3 studies/lmpc/closed_loop.py TEST_OUTPUT

Rows: the TracksAtHighAndLowSpeed and RobustToRsPlusMinus50PercentAtLowSpeed runs (0.35 s),
then HexagonAndLimitsHoldAtNominalRs' run with the current limit at 25 A (0.3 s). Nothing is
typed in but the row names.
"""
import re
import sys

LINE = re.compile(r"^(?P<label>[^:\n]+): rms (?P<rms>\S+) m/s, max (?P<max>\S+) m/s, "
                  r"peak (?P<flux>\S+) Wb (?P<current>\S+) A, (?P<tr>\S+) transitions/s$")
ROWS = [  # (test, printed label, row name)
    ("TracksAtHighAndLowSpeed", "2 m/s", "2 m/s"),
    ("TracksAtHighAndLowSpeed", "0.1 m/s", "0.1 m/s"),
    ("RobustToRsPlusMinus50PercentAtLowSpeed", "0.1 m/s, Rs +50 %",
     "0.1 m/s, R_s +50 % (drift-safe estimator)"),
    ("RobustToRsPlusMinus50PercentAtLowSpeed", "0.1 m/s, Rs -50 %",
     "0.1 m/s, R_s −50 % (drift-safe estimator)"),
    ("HexagonAndLimitsHoldAtNominalRs", "2 m/s, |i| <= 25 A", "2 m/s, current limit 25 A, 0.3 s"),
]


def main(path):
    runs, sampled, test = {}, None, None
    for line in open(path, encoding="utf-8"):
        line = line.rstrip("\n")
        if line.startswith("[ RUN      ] "):
            test = line.split(".", 1)[1]
        elif m := LINE.match(line):
            runs[(test, m["label"])] = m
        elif line.startswith("sampled |i| <= "):
            sampled = float(line.split()[3])
    print("| run | rms error [m/s] | max error [m/s] | peak flux / current |")
    print("|---|---|---|---|")
    for test, label, name in ROWS:
        m = runs[(test, label)]
        peak = f"{float(m['flux']):.3f} Wb / {float(m['current']):.1f} A"
        if test == "HexagonAndLimitsHoldAtNominalRs":
            peak += f" (sampled ≤ {sampled:.3f} A)"
        print(f"| {name} | {float(m['rms']):.2g} | {float(m['max']):.2g} | {peak} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
