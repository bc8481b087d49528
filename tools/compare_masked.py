#!/usr/bin/python3
"""Compares a committed generated page with a regenerated one, timings masked.

  compare_masked.py COMMITTED REGENERATED

Timings vary from run to run, so they are masked on both sides before the comparison: every
number followed by " µs" and the last cell of each table whose header ends in "mean step [ns]".
Everything else must be equal byte for byte. Exit 1 with the first differing lines when not.
"""
import difflib
import re
import sys

NUMBER_US = re.compile(r"[0-9][0-9.,]* µs")


def masked(path):
    lines = open(path, encoding="utf-8").read().splitlines()
    out, timed_table = [], False
    for line in lines:
        if line.startswith("|"):
            if line.rstrip().endswith("mean step [ns] |"):
                timed_table = True
            elif timed_table and not line.startswith("|---"):
                cells = line.rstrip().rstrip("|").rsplit("|", 1)
                line = cells[0] + "| (timing) |"
        else:
            timed_table = False
        out.append(NUMBER_US.sub("(timing) µs", line))
    return out


def main():
    committed, regenerated = sys.argv[1:3]
    a, b = masked(committed), masked(regenerated)
    if a == b:
        return 0
    diff = difflib.unified_diff(a, b, "committed", "regenerated", lineterm="", n=0)
    print("\n".join(list(diff)[:16]), file=sys.stderr)
    print(f"{committed} is not current: run bash tools/update_docs.sh", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
