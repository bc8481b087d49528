#!/usr/bin/env bash
# The paper's reported values for its Fig. 3 high-speed experiment (Thomas & Hansson, Section V:
# ENMPC and DTC, 0 -> 2 m/s, 350 -> 500 N at 0.5 s) beside ours from a run's summary.json, as
# the end of tools/run.sh prints them. Reads top-level keys of summary.json (nlohmann-json's
# dump(2): one `  "key": value` line each) with sed: the main tool needs neither Python nor jq.
# Exits 1 naming a key the summary lacks (the ctest run_sh_beside_paper runs it on a fresh run).
# Usage: bash tools/beside_paper.sh SUMMARY.json enmpc|dtc
set -euo pipefail
shopt -s inherit_errexit  # a missing key inside $(...) stops the script too
summary=$1
controller=$2

# A top-level value of summary.json printed with printf format $2; "never" for null.
value() {
  local v
  v=$(sed -n "s/^  \"$1\": \\([^,]*\\),\\{0,1\\}\$/\\1/p" "$summary")
  case $v in
    '') echo "beside_paper.sh: $summary has no top-level \"$1\"" >&2; exit 1 ;;
    null) echo never ;;
    *) printf "$2" "$v" ;;
  esac
}
row() { printf '  %-30s %-30s %s\n' "$1" "$2" "$3"; }

# A time [s] or "never" (null).
seconds() {
  local t
  t=$(value "$1" %.4f)
  [ "$t" = never ] && echo never || echo "$t s"
}
# Each value read by an assignment of its own, so that a missing key stops the script (set -e).
start=$(seconds settling_time_start)
after_step=$(seconds settling_time_load)
band=$(value settle_band %g)
settling="$start from start, $after_step after the step (band +-$band m/s)"
transitions=$(value transitions_per_s %.0f)
echo "This was the paper's Fig. 3 high-speed experiment: 0 -> 2 m/s ramp in 0.2 s, then hold;"
echo "load 350 N stepping to 500 N at 0.5 s; 1 s simulated, Vdc = 400 V."
row "" "paper (Section V)" "ours ($summary)"
case $controller in
  enmpc)
    device=$(value device_switching_hz %.0f)
    dip=$(value load_dip %.4f)
    rms=$(value rms_speed_error %.5f)
    flux=$(value max_flux %.4f)
    current=$(value max_current %.2f)
    row "ENMPC switch transitions" "1542 /s" "$transitions /s (3 legs; device $device Hz)"
    row "time to steady state" "~0.01 s, from start and load" "$settling"
    row "speed dip at the load step" "\"very small\" (Fig. 3, lower)" "$dip m/s"
    row "speed error after the ramp" "not given (Fig. 3 only)" "$rms m/s rms"
    row "peak secondary flux, current" "below 0.45 Wb, 50 A (Fig. 7)" "$flux Wb, $current A"
    echo "  No setting we measured reaches the paper's 1542 /s with tracking; the causes we"
    echo "  measured, and every figure's numbers beside ours: studies/reproduction/README.md."
    ;;
  dtc)
    row "DTC switch transitions" "51014 /s" "$transitions /s (3 legs)"
    row "time to steady state" "~0.1 s, from start and load" "$settling"
    echo "  At Ts = 100 us a DTC cannot exceed 3 legs x 10 kHz = 30000 /s; the causes we"
    echo "  measured, and every figure's numbers beside ours: studies/reproduction/README.md."
    ;;
  *)
    echo "beside_paper.sh: controller must be enmpc or dtc (the paper's Fig. 3), got $controller" >&2
    exit 2
    ;;
esac
