#!/usr/bin/env bash
# The bare-metal Cortex-M check (docs/EMBEDDED.md): cross-builds the C interface and the replay
# images for the Cortex-M7 (preset cortex-m7, QEMU mps2-an500) and the Cortex-M4F (cortex-m4f,
# mps2-an386), runs each under qemu-system-arm -icount, and fails if any decision differs from
# the host's or the instructions per step rise more than 10 % over embedded/instruction_baseline.txt.
#   bash tools/embedded.sh                 check (what CI runs)
#   bash tools/embedded.sh --regenerate    after a deliberate change of a controller: rewrite
#                                          embedded/state_table.h, fcs_mpc_state_table.h (host
#                                          decisions) and the baseline
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-check}
baseline=embedded/instruction_baseline.txt
host_build=${ENMPC_HOST_BUILD:-build/test}

if [ "$mode" = --regenerate ]; then
  [ -f "$host_build/CMakeCache.txt" ] ||
    cmake -S . -B "$host_build" -DCMAKE_BUILD_TYPE=Release -DENMPC_BUILD_TESTS=ON >/dev/null
  cmake --build "$host_build" -j2 --target enmpc_state_table
  "$host_build/embedded/enmpc_state_table" > embedded/state_table.h.tmp
  mv embedded/state_table.h.tmp embedded/state_table.h
  cmake --build "$host_build" -j2 --target enmpc_fcs_mpc_state_table
  "$host_build/embedded/enmpc_fcs_mpc_state_table" > embedded/fcs_mpc_state_table.h.tmp
  mv embedded/fcs_mpc_state_table.h.tmp embedded/fcs_mpc_state_table.h
elif [ "$mode" != check ]; then
  echo "usage: bash tools/embedded.sh [--regenerate]" >&2
  exit 2
fi

results=$(mktemp)
trap 'rm -f "$results"' EXIT
for core in cortex-m7 cortex-m4f; do
  cmake --preset "$core" >/dev/null
  cmake --build --preset "$core" >/dev/null
  case $core in
    cortex-m7) machine=(-M mps2-an500 -cpu cortex-m7) ;;
    cortex-m4f) machine=(-M mps2-an386 -cpu cortex-m4) ;;
  esac
  for precision in double float; do
    image=build/$core/embedded/enmpc_replay_$precision.elf
    # shift=6: every instruction advances the virtual clock by 64 ns, 1.6 SysTick ticks of the
    # 25 MHz board clock; the image calibrates the ratio itself on 4096 nops. Semihosting
    # output arrives on stderr.
    if ! output=$(timeout 300 qemu-system-arm "${machine[@]}" -display none -monitor none \
        -serial none -semihosting-config enable=on,target=native \
        -icount shift=6,align=off,sleep=off -kernel "$image" 2>&1); then
      printf '%s\n' "$output" >&2
      echo "embedded: $core $precision: FAILED (a decision differs from the host's, or a fault)" >&2
      exit 1
    fi
    printf '%s\n' "$output" | awk -v core="$core" -v precision="$precision" '
      function field(name,   i, kv) {
        for (i = 2; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == name) return kv[2] }
        return ""
      }
      /^calibration/ { per = field("nop_ticks") / field("nops"); empty = field("empty_ticks");
                       memory = field("memory_bytes") }
      /^result/ {
        steps = field("steps")
        mean = (field("ticks_total") / steps - empty) / per
        max = (field("ticks_max") - empty) / per
        # ENMPC rows are named by Nu, the FCS-MPC rows fcs-mpc-N<horizon>.
        name = field("nu")
        bytes = memory
        if (field("controller") == "fcs-mpc") { name = "fcs-mpc-N" field("n"); bytes = field("memory_bytes") }
        printf "%s %s %s %.0f %.0f %.1f %d\n", core, precision, name, mean, max,
               field("nodes") / steps, bytes
      }' >> "$results"
  done
done

# Flash and RAM of the controller alone: the C interface's object (core inlined into it), before
# the C library and libgcc routines it calls (soft double on the M4F, sqrt) are linked.
echo "controller object (text/data/bss in bytes):"
for core in cortex-m7 cortex-m4f; do
  for precision in double float; do
    arm-none-eabi-size "build/$core/embedded/libenmpc_c_$precision.a" |
      awk -v what="$core $precision" 'NR == 2 { printf "  %-18s text %6d  data %d  bss %d\n", what, $1, $2, $3 }'
  done
done
printf '%-11s %-7s %-12s %12s %12s %8s %13s\n' core scalar "Nu or N" "insn/step" "max insn" \
  nodes "memory [B]"
awk '{ printf "%-11s %-7s %-12s %12d %12d %8.1f %13d\n", $1, $2, $3, $4, $5, $6, $7 }' "$results"

if [ "$mode" = --regenerate ]; then
  {
    echo "# Mean instructions per enmpc_step() on the recorded states, under qemu -icount"
    echo "# (bash tools/embedded.sh --regenerate). core precision Nu-or-N instructions"
    awk '{ print $1, $2, $3, $4 }' "$results"
  } > "$baseline"
  echo "wrote $baseline and embedded/state_table.h"
  exit 0
fi
awk -v baseline="$baseline" '
  BEGIN { while ((getline line < baseline) > 0) { if (line ~ /^#/) continue;
            split(line, f, " "); base[f[1] " " f[2] " " f[3]] = f[4] } }
  { key = $1 " " $2 " " $3
    if (!(key in base)) { print "embedded: no baseline for " key; bad = 1; next }
    if ($4 > 1.10 * base[key]) {
      printf "embedded: %s: %d instructions per step, more than 10 %% over the baseline %d\n",
             key, $4, base[key]; bad = 1 } }
  END { exit bad }' "$results" >&2 || { echo "embedded: FAILED" >&2; exit 1; }
echo "embedded: every decision equals the host's on both cores; instruction counts within 10 % of $baseline"
