#!/usr/bin/env bash
# Rewrites the generated parts of the docs and studies from the commands that make them:
#   scenarios      docs/scenarios.md's key tables       `enmpc settings --markdown`
#   drive_quality  docs/DRIVE_QUALITY.md's tables        studies/drive_quality/regenerate.sh (~10 s)
#   sweeps         studies/sweeps/README.md's tables     studies/sweeps/regenerate.sh (~20 s)
#                  and figures/*.csv
#   reproduction   studies/reproduction/README.md        enmpc-reproduce --study (~1 min)
#   baselines      studies/baselines/README.md's tables  studies/baselines/regenerate.sh (~30 s)
#   lmpc           docs/lmpc.md's tables                 studies/lmpc/regenerate.sh (~5 s; needs
#                  the test_lmpc target)
#   controller     docs/controller.md's tables           tools/controller_tables.sh (~1 s; needs
#                  test_loss_minimising_flux)
# Figures are redrawn into their folders too; tables and CSVs are what the check compares.
# With CHECK=1 nothing is written and the exit code is 1 when a committed table differs from
# what this tree's build writes (the ctests docs_generated_*). Timings never reach a checked
# table; the reproduction page's few timings (numbers in µs, the "mean step" columns) are
# masked before it is compared. The part tradeoff (studies/tradeoff/sweep_tables.md,
# studies/tradeoff/regenerate.sh: minutes and 3 GB of traces) runs only when named.
# Usage: bash tools/update_docs.sh [BUILD_DIR] [PART...]   (default build/test, every part)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/test}
shift || true
parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(scenarios drive_quality sweeps reproduction baselines lmpc controller)
enmpc=$build/apps/enmpc/enmpc
[ -x "$enmpc" ] || { echo "update_docs: build $enmpc first" >&2; exit 2; }
check=${CHECK:-0}
flag=()
[ "$check" = 1 ] && flag=(--check)
work=$(mktemp -d "${TMPDIR:-/tmp}/enmpc-update-docs.XXXXXX")
trap 'rm -rf "$work"' EXIT
status=0
for part in "${parts[@]}"; do
  case $part in
    scenarios)
      "$enmpc" settings --markdown >"$work/settings.md"
      /usr/bin/python3 tools/doc_blocks.py "${flag[@]}" docs/scenarios.md \
        '`enmpc settings --markdown`' "keys=$work/settings.md" || status=1
      ;;
    drive_quality)
      CHECK=$check bash studies/drive_quality/regenerate.sh "$enmpc" || status=1
      ;;
    sweeps)
      CHECK=$check bash studies/sweeps/regenerate.sh "$enmpc" || status=1
      ;;
    reproduction)
      reproduce=$build/studies/reproduction/enmpc-reproduce
      [ -x "$reproduce" ] || { echo "update_docs: build $reproduce first" >&2; exit 2; }
      if [ "$check" = 1 ]; then
        "$reproduce" --out "$work/reproduce" >/dev/null
        /usr/bin/python3 tools/compare_masked.py studies/reproduction/README.md \
          "$work/reproduce/page/README.md" || status=1
      else
        "$reproduce" --out "$work/reproduce" --study studies/reproduction >/dev/null || status=1
      fi
      ;;
    baselines)
      CHECK=$check bash studies/baselines/regenerate.sh "$enmpc" || status=1
      ;;
    lmpc)
      CHECK=$check bash studies/lmpc/regenerate.sh "$enmpc" "$build/tests/test_lmpc" || status=1
      ;;
    controller)
      CHECK=$check bash tools/controller_tables.sh "$enmpc" "$build/tests/test_loss_minimising_flux" || status=1
      ;;
    tradeoff)  # not a default part: minutes and GB of traces
      CHECK=$check bash studies/tradeoff/regenerate.sh "$enmpc" || status=1
      ;;
    *) echo "update_docs: unknown part $part (scenarios, drive_quality, sweeps, reproduction, baselines, lmpc, controller, tradeoff)" >&2
       exit 2 ;;
  esac
done
exit $status
