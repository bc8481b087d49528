#!/usr/bin/env bash
# Regenerates sweep_tables.md here: sweeps tradeoff_high_speed.toml and tradeoff_low_speed.toml
# with a trace per point into a temporary folder (about 1.5 GB each, several minutes on two
# cores), then writes tradeoff_study.py's continuous-time and sampled tables into the file's
# generated blocks. With CHECK=1 it rewrites nothing and fails when a block differs. Too long for
# CI, which does not run it (docs/TESTING.md, "Generated docs"); `bash tools/update_docs.sh
# BUILD tradeoff` runs it. The copper-loss tables (loss_tables.md) have their own commands at
# that file's top (about 6 min, 6 GB).
# Usage: bash studies/tradeoff/regenerate.sh [ENMPC]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
enmpc=$(realpath -e "${1:-$root/build/release/apps/enmpc/enmpc}")
cd "$root"
work=$(mktemp -d "${TMPDIR:-/tmp}/enmpc-tradeoff.XXXXXX")
trap 'rm -rf "$work"' EXIT
stores=()
for speed in high low; do
  "$enmpc" sweep "studies/tradeoff/tradeoff_${speed}_speed.toml" --threads 2 --trace-every 1 \
    --quiet --out "$work/tradeoff_${speed}_speed"
  stores+=(--store "$work/tradeoff_${speed}_speed")
done
for metrics in continuous sampled; do
  ENMPC=$enmpc /usr/bin/python3 studies/tradeoff/tradeoff_study.py "${stores[@]}" \
    --metrics $metrics >"$work/$metrics.md"
done
flag=()
[ "${CHECK:-0}" = 1 ] && flag=(--check)
/usr/bin/python3 tools/doc_blocks.py "${flag[@]}" studies/tradeoff/sweep_tables.md \
  studies/tradeoff/regenerate.sh "continuous=$work/continuous.md" "sampled=$work/sampled.md"
