#!/usr/bin/env bash
# Speed and scale of `enmpc sweep` (docs/SWEEPS.md): points/s at 1 and 2 threads and at 1 and 2
# MPI ranks (200 points), the 10,000-point Nu = 1 sweep with --no-trace (ENMPC_SWEEP_10K=0 skips
# it), and the store's size per 1,000 points. Store overhead per point: build/<dir>/bench/
# bench_sweep_store. Usage: bash tools/sweep_bench.sh [build dir, default build/release].
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
enmpc=$build/apps/enmpc/enmpc
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
rate() {  # label, then the command; prints points/s of 200 points
  local start end
  start=$(date +%s.%N)
  "${@:2}" >/dev/null
  end=$(date +%s.%N)
  /usr/bin/python3 -c "print(f'$1: {200 / ($end - $start):.1f} points/s ({$end - $start:.2f} s for 200 points)')"
}
rate "1 thread " "$enmpc" sweep bench/sweeps/nu1_200.toml --quiet --no-trace --threads 1 --out "$out/t1"
rate "2 threads" "$enmpc" sweep bench/sweeps/nu1_200.toml --quiet --no-trace --threads 2 --out "$out/t2"
if command -v mpirun >/dev/null; then
  mpi=(mpirun --oversubscribe --allow-run-as-root)
  rate "1 MPI rank " "${mpi[@]}" -n 1 "$enmpc" sweep bench/sweeps/nu1_200.toml --quiet --no-trace --out "$out/r1"
  rate "2 MPI ranks" "${mpi[@]}" -n 2 "$enmpc" sweep bench/sweeps/nu1_200.toml --quiet --no-trace --out "$out/r2"
fi
if [ "${ENMPC_SWEEP_10K:-1}" = 1 ]; then
  start=$(date +%s.%N)
  "$enmpc" sweep bench/sweeps/nu1_10k.toml --quiet --no-trace --out "$out/10k"
  end=$(date +%s.%N)
  size=$(stat -c %s "$out/10k/results.sqlite")
  /usr/bin/python3 -c "print(f'10,000 points, Nu = 1, 1 s each, --no-trace: {$end - $start:.1f} s; store {$size / 10 / 1024:.0f} KiB per 1,000 points')"
fi
