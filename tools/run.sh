#!/usr/bin/env bash
# Quick start, main job: install what is missing, build (Release), install the tool so that
# `enmpc` is on PATH, run the default scenario (the paper's Fig. 3 high-speed experiment), put
# the paper's reported values beside ours and name the next commands. Extra arguments go to
# `enmpc run`, e.g. `bash tools/run.sh --speed 0.1 --out out/low-speed`.
# The program alone goes to PREFIX/bin: ENMPC_PREFIX if set, else /usr/local as root, else
# ~/.local (it needs only system libraries). The library package (headers, CMake config) is
# `cmake --install build/release --prefix P`, kept apart so that no stale enmpc header lands in
# a default include path. Nothing is downloaded; a second run rebuilds nothing up to date.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release -DENMPC_BUILD_TESTS=OFF -DENMPC_BUILD_BENCH=OFF >/dev/null
cmake --build --preset release

if [ -n "${ENMPC_PREFIX:-}" ]; then
  prefix=$ENMPC_PREFIX
elif [ "$(id -u)" -eq 0 ]; then
  prefix=/usr/local
else
  prefix=$HOME/.local
fi
installed=$prefix/bin/enmpc
install -D -m 755 build/release/apps/enmpc/enmpc "$installed"
if [ "$(command -v enmpc || true)" = "$installed" ]; then
  enmpc=enmpc
  where="installed $installed (on PATH: \`enmpc\` works from any folder)"
else
  enmpc=$installed
  if command -v enmpc >/dev/null; then
    where="installed $installed, but \`enmpc\` on PATH is $(command -v enmpc), found first"
  else
    where="installed $installed; $prefix/bin is not on PATH: add it with
  export PATH=\"$prefix/bin:\$PATH\"   (e.g. in ~/.profile)"
  fi
fi

"$installed" run "$@"

# What the run was: the paper's experiment when only output flags (and --controller enmpc or
# dtc, the two controllers of Fig. 3) are given; anything else is another experiment.
out=out/run
controller=enmpc
paper=1
quiet=0
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=${2:-$out}; shift ;;
    --out=*) out=${1#--out=} ;;
    --controller) controller=${2:-}; shift ;;
    --controller=*) controller=${1#--controller=} ;;
    --trace-every | --format) shift ;;
    --trace-every=* | --format=* | --plot | --no-trace) ;;
    --quiet) quiet=1 ;;
    *) paper=0 ;;
  esac
  shift
done
[ "$controller" = enmpc ] || [ "$controller" = dtc ] || paper=0
[ "$quiet" = 0 ] || exit 0
echo
echo "enmpc: $where"
if [ "$paper" = 1 ] && [ -f "$out/summary.json" ]; then
  echo
  bash tools/beside_paper.sh "$out/summary.json" "$controller"
else
  echo "  (not the paper's Fig. 3 experiment as given; the paper's numbers for each of its"
  echo "  experiments beside ours: studies/reproduction/README.md)"
fi
cat <<EOF

Next, from the repository root:
  the paper's experiment again, with its figures (PNG and SVG in out/run/figures):
    $enmpc run --plot
  Fig. 3 itself, ENMPC beside DTC and the MPC of [10], with figures:
    $enmpc run scenarios/fig3_high_speed.toml --plot --out out/fig3
  the same experiment with another controller (dtc, foc, lmpc or fcs-mpc):
    $enmpc run --controller dtc
  the drive-quality yardstick (harmonic current against switching frequency, losses;
  docs/DRIVE_QUALITY.md), every controller at three operating points (rewrites its tables):
    bash studies/drive_quality/regenerate.sh
  every test (builds everything, then ctest, sanitizers and fuzzing; docs/TESTING.md):
    bash tools/test.sh
  every flag, with units, ranges and defaults:
    $enmpc run --help
EOF
