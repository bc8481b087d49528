#!/usr/bin/env bash
# Regenerates docs/controller.md's result tables (tools/controller_tables.py): the
# least-violating row of "When nothing is feasible" from
# `enmpc run scenarios/converters/npc3.toml --rs-scale 0.5 --speed 0.1`, and the copper-loss
# tables from the lines tests/test_loss_minimising_flux.cpp's runs print. With CHECK=1 it
# rewrites nothing and fails when a committed table differs (the ctest
# docs_generated_controller). Deterministic: no timing reaches a table.
# Usage: bash tools/controller_tables.sh ENMPC TEST_LOSS_MINIMISING_FLUX
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
enmpc=$(realpath -e "${1:-$root/build/test/apps/enmpc/enmpc}")
test_loss=$(realpath -e "${2:-$root/build/test/tests/test_loss_minimising_flux}")
cd "$root"
work=$(mktemp -d "${TMPDIR:-/tmp}/enmpc-controller.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$enmpc" run scenarios/converters/npc3.toml --rs-scale 0.5 --speed 0.1 --quiet --no-trace \
  --out "$work/npc3"
"$test_loss" --gtest_filter='LossMinimisingFlux.*Draws*' >"$work/loss.txt"
/usr/bin/python3 tools/controller_tables.py infeasible "$work/npc3" >"$work/infeasible.md"
for table in loss loss_enmpc; do
  /usr/bin/python3 tools/controller_tables.py $table "$work/loss.txt" >"$work/$table.md"
done
flag=()
[ "${CHECK:-0}" = 1 ] && flag=(--check)
/usr/bin/python3 tools/doc_blocks.py "${flag[@]}" docs/controller.md \
  "tools/update_docs.sh controller" "infeasible=$work/infeasible.md" "loss=$work/loss.md" \
  "loss_enmpc=$work/loss_enmpc.md"
