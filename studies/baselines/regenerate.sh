#!/usr/bin/env bash
# Regenerates the tables of README.md here: the DTC band sweep (dtc_bands.toml, 384 runs) read
# by dtc_bands.py (the choice per Ts and the fronts), and the tuned baselines
# (scenarios/baselines/tuned.toml at 2 and 0.1 m/s) read by baseline_table.py. With CHECK=1 it
# rewrites nothing and fails when a committed table differs (the ctest
# docs_generated_baselines). Deterministic: no timing reaches a table. About 30 s on two cores.
# Usage: bash studies/baselines/regenerate.sh [ENMPC]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
enmpc=$(realpath -e "${1:-$root/build/release/apps/enmpc/enmpc}")
cd "$root"
work=$(mktemp -d "${TMPDIR:-/tmp}/enmpc-baselines.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$enmpc" sweep studies/baselines/dtc_bands.toml --no-trace --quiet --out "$work/dtc_bands"
for part in choice front; do
  /usr/bin/python3 studies/baselines/dtc_bands.py "$work/dtc_bands/results.csv" $part >"$work/$part.md"
done
"$enmpc" run scenarios/baselines/tuned.toml --quiet --out "$work/baselines_2"
"$enmpc" run scenarios/baselines/tuned.toml --speed 0.1 --quiet --out "$work/baselines_0.1"
/usr/bin/python3 studies/baselines/baseline_table.py "$work/baselines_2" "$work/baselines_0.1" >"$work/tuned.md"
flag=()
[ "${CHECK:-0}" = 1 ] && flag=(--check)
/usr/bin/python3 tools/doc_blocks.py "${flag[@]}" studies/baselines/README.md \
  studies/baselines/regenerate.sh "choice=$work/choice.md" "front=$work/front.md" "tuned=$work/tuned.md"
