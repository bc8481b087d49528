#!/usr/bin/env bash
# Regenerates src/sim/opp/opp_2l_table.inc, the committed table of two-level optimal pulse
# patterns (docs/opp.md), with `enmpc opp` from the built tree, then rebuilds and runs
# test_opp against it. It takes minutes (d = 1..30 on the default m grid), so CI never runs it:
# test_opp checks a sample. Review `git diff --stat src/sim/opp/opp_2l_table.inc` and commit it
# with the change that meant to change the table.
#   bash tools/update_opp_table.sh              the Release tree build/test
#   bash tools/update_opp_table.sh build/other  another configured tree
set -euo pipefail
cd "$(dirname "$0")/.."
tree=${1:-build/test}
if [ ! -f "$tree/CMakeCache.txt" ]; then
  generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  cmake -S . -B "$tree" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DENMPC_BUILD_TESTS=ON \
    -DENMPC_BUILD_BENCH=ON >/dev/null
fi
cmake --build "$tree" -j2 --target enmpc
enmpc=$(cd "$tree" && pwd)/apps/enmpc/enmpc
(cd src/sim/opp && "$enmpc" opp --min-angles 1 --max-angles 30 \
  --m-min 0.05 --m-step 0.05 --out opp_2l_table.inc)
cmake --build "$tree" -j2 --target test_opp
"$tree/tests/test_opp" --gtest_brief=1
git --no-pager diff --stat -- src/sim/opp/opp_2l_table.inc 2>/dev/null || true
