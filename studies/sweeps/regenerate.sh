#!/usr/bin/env bash
# Regenerates the committed sweeps' results (README.md here): every spec of this folder is swept
# and drawn by `enmpc pareto` in a temporary folder, its pareto.csv/.png/.svg (montecarlo.* for
# the Monte-Carlo sweep) copied to figures/<spec>.*, and the tables of README.md printed (the
# fronts by front_table.py, the distributions as montecarlo.md). Needs a built enmpc
# (bash tools/run.sh); about 30 s on two cores. Usage: bash studies/sweeps/regenerate.sh [ENMPC]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
enmpc=$(realpath -e "${1:-$root/build/release/apps/enmpc/enmpc}")
cd "$root"
work=$(mktemp -d "${TMPDIR:-/tmp}/enmpc-sweeps.XXXXXX")
trap 'rm -rf "$work"' EXIT
for name in pareto_high_speed pareto_low_speed robustness_plant; do
  "$enmpc" sweep "studies/sweeps/$name.toml" --quiet --no-trace --out "$work/$name"
  "$enmpc" pareto "$work/$name" >/dev/null
  kind=pareto
  [ -f "$work/$name/montecarlo.csv" ] && kind=montecarlo
  for ext in csv png svg; do cp "$work/$name/$kind.$ext" "studies/sweeps/figures/$name.$ext"; done
  echo "## $name"
  if [ "$kind" = montecarlo ]; then
    cat "$work/$name/montecarlo.md"
  else
    /usr/bin/python3 studies/sweeps/front_table.py "studies/sweeps/figures/$name.csv"
  fi
done
