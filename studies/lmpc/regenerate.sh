#!/usr/bin/env bash
# Regenerates docs/lmpc.md's result tables: the carrier and horizon tables from
# `enmpc run studies/lmpc/lmpc_study.toml` at 2 and 0.1 m/s (tables.py), and the closed-loop
# table from the lines tests/test_lmpc.cpp's LmpcClosedLoop tests print (closed_loop.py), and the
key table from `enmpc settings --markdown`. With
# CHECK=1 it rewrites nothing and fails when a committed table differs (the ctest
# docs_generated_lmpc). Deterministic: no timing reaches a table (the step times of
# "Computation time" are timings, not checked).
# Usage: bash studies/lmpc/regenerate.sh ENMPC TEST_LMPC
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
enmpc=$(realpath -e "${1:-$root/build/test/apps/enmpc/enmpc}")
test_lmpc=$(realpath -e "${2:-$root/build/test/tests/test_lmpc}")
cd "$root"
work=$(mktemp -d "${TMPDIR:-/tmp}/enmpc-lmpc.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$enmpc" run studies/lmpc/lmpc_study.toml --quiet --out "$work/2"
"$enmpc" run studies/lmpc/lmpc_study.toml --speed 0.1 --quiet --no-trace --out "$work/0.1"
"$test_lmpc" --gtest_filter='LmpcClosedLoop.HexagonAndLimitsHoldAtNominalRs:LmpcClosedLoop.TracksAtHighAndLowSpeed:LmpcClosedLoop.RobustToRsPlusMinus50PercentAtLowSpeed' \
  >"$work/test_lmpc.txt"
for table in carrier horizons; do
  /usr/bin/python3 studies/lmpc/tables.py $table "$work/2" "$work/0.1" >"$work/$table.md"
done
"$enmpc" settings --markdown >"$work/settings_all.md"
/usr/bin/python3 studies/lmpc/tables.py settings "$work/settings_all.md" >"$work/settings.md"
/usr/bin/python3 studies/lmpc/closed_loop.py "$work/test_lmpc.txt" >"$work/closed_loop.md"
flag=()
[ "${CHECK:-0}" = 1 ] && flag=(--check)
/usr/bin/python3 tools/doc_blocks.py "${flag[@]}" docs/lmpc.md "tools/update_docs.sh lmpc" \
  "carrier=$work/carrier.md" "horizons=$work/horizons.md" "closed_loop=$work/closed_loop.md" \
  "settings=$work/settings.md"
