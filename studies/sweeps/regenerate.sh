#!/usr/bin/env bash
# Regenerates the committed sweeps' results (README.md here): every spec of this folder is swept
# and drawn by `enmpc pareto` in a temporary folder, its pareto.csv/.png/.svg (montecarlo.* for
# the Monte-Carlo sweep) copied to figures/<spec>.*, and the generated blocks of README.md
# rewritten (the fronts by front_table.py, the distributions from montecarlo.md, the
# robustness counts by robustness_counts.py). With CHECK=1 it copies and rewrites nothing and
# fails when a committed table or CSV differs (the ctest docs_generated_sweeps). Deterministic:
# no timing reaches a table. Needs a built enmpc (bash tools/run.sh); about 30 s on two cores.
# Usage: bash studies/sweeps/regenerate.sh [ENMPC]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
enmpc=$(realpath -e "${1:-$root/build/release/apps/enmpc/enmpc}")
cd "$root"
work=$(mktemp -d "${TMPDIR:-/tmp}/enmpc-sweeps.XXXXXX")
trap 'rm -rf "$work"' EXIT
check=${CHECK:-0}
blocks=()
status=0
for name in pareto_high_speed pareto_low_speed robustness_plant; do
  "$enmpc" sweep "studies/sweeps/$name.toml" --quiet --no-trace --out "$work/$name"
  "$enmpc" pareto "$work/$name" --quiet
  kind=pareto
  [ -f "$work/$name/montecarlo.csv" ] && kind=montecarlo
  if [ "$check" = 1 ]; then
    cmp -s "$work/$name/$kind.csv" "studies/sweeps/figures/$name.csv" || {
      echo "studies/sweeps/figures/$name.csv is not current: run bash tools/update_docs.sh" >&2
      status=1
    }
  else
    for ext in csv png svg; do cp "$work/$name/$kind.$ext" "studies/sweeps/figures/$name.$ext"; done
  fi
  if [ "$kind" = montecarlo ]; then
    cp "$work/$name/montecarlo.md" "$work/$name.md"
    /usr/bin/python3 studies/sweeps/robustness_counts.py "$work/$name/results.csv" >"$work/${name}_counts.md"
    blocks+=("${name}_counts=$work/${name}_counts.md")
  else
    /usr/bin/python3 studies/sweeps/front_table.py "$work/$name/$kind.csv" >"$work/$name.md"
  fi
  blocks+=("$name=$work/$name.md")
done
flag=()
[ "$check" = 1 ] && flag=(--check)
/usr/bin/python3 tools/doc_blocks.py "${flag[@]}" studies/sweeps/README.md \
  studies/sweeps/regenerate.sh "${blocks[@]}" || status=1
exit $status
