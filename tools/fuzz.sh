#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ in the sanitizer tree (tools/sanitized_build.sh: clang,
# ASan + UBSan, build/asan, the same objects as the sanitized test suite) and runs each, in
# parallel, from the seed corpus in fuzz/corpus/<target>/ (new inputs go to
# build/asan/fuzz/corpus/<target>/, crashes to build/asan/fuzz/artifacts/). docs/HARDENING.md.
#   bash tools/fuzz.sh                    60 s per target
#   bash tools/fuzz.sh --ci               what CI runs: 300,000 executions per target from seed 1,
#                                         the same inputs every time (a red CI is reproducible,
#                                         never a new random finding); fuzz_sweep, whose inputs
#                                         each open an SQLite store or expand a sweep, 30,000
#   bash tools/fuzz.sh --runs 1000000     at least 1,000,000 executions per target
#   bash tools/fuzz.sh --time 600 fuzz_controllers
# Exits non-zero if a target finds a crash, a leak, UB or a failed check.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-max_total_time=60)
ci=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) limit=(-max_total_time="$2"); shift 2 ;;
    --runs) limit=(-runs="$2"); shift 2 ;;
    --ci) limit=(-runs=300000 -seed=1); ci=1; shift ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scenario_file fuzz_controllers fuzz_user_text fuzz_sweep)
bash tools/sanitized_build.sh "${targets[@]}" >/dev/null
out=build/asan/fuzz
mkdir -p "$out/artifacts"
pids=()
for t in "${targets[@]}"; do
  mkdir -p "$out/corpus/$t"
  args=("${limit[@]}")
  [ "$ci" = 1 ] && [ "$t" = fuzz_sweep ] && args=(-runs=30000 -seed=1)
  "$out/$t" "${args[@]}" -rss_limit_mb=2048 -timeout=30 -print_final_stats=1 \
    -artifact_prefix="$out/artifacts/$t"- "$out/corpus/$t" "fuzz/corpus/$t" \
    >"$out/$t.log" 2>&1 &
  pids+=($!)
done
status=0
for i in "${!targets[@]}"; do
  t=${targets[$i]}
  if wait "${pids[$i]}"; then
    echo "$t: clean, $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$out/$t.log" | grep -o '[0-9]*$') executions"
  else
    status=1
    echo "$t: FAILED (log $out/$t.log, inputs $out/artifacts/$t-*)"
    grep -m5 -E 'ERROR|runtime error|SUMMARY' "$out/$t.log" || tail -20 "$out/$t.log"
  fi
done
exit $status
