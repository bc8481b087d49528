#!/usr/bin/env bash
# tools/beside_paper.sh (the end of tools/run.sh) on fresh runs of the paper's Fig. 3
# experiment: every summary.json key it reads exists and prints as a number, beside the paper's.
# Usage: bash tests/beside_paper_test.sh ENMPC_EXECUTABLE
set -euo pipefail
enmpc=$1
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/enmpc-beside-paper.XXXXXX")
trap 'rm -rf "$work"' EXIT
for controller in enmpc dtc; do
  "$enmpc" run --quiet --no-trace --controller "$controller" --out "$work/$controller"
  text=$(bash "$root/tools/beside_paper.sh" "$work/$controller/summary.json" "$controller")
  echo "$text"
  paper=$([ "$controller" = enmpc ] && echo 1542 || echo 51014)
  echo "$text" | grep -Eq "switch transitions +$paper /s +[0-9]+ /s" ||
    { echo "no transitions row with the paper's $paper /s beside a number" >&2; exit 1; }
  echo "$text" | grep -Eq "([0-9.]+ s|never) from start, ([0-9.]+ s|never) after the step" ||
    { echo "no settling times" >&2; exit 1; }
done
