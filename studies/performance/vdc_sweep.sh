#!/usr/bin/env bash
# Regenerates the Vdc table of studies/performance/README.md: the default experiment at 2 m/s and
# 0.1 m/s for a range of DC-link voltages. Needs a built enmpc (bash tools/run.sh) and python3
# (stdlib). Usage, from anywhere: bash studies/performance/vdc_sweep.sh [ENMPC]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
enmpc=$(realpath -e "${1:-$root/build/release/apps/enmpc/enmpc}")
cd "$root"
tmp=$(mktemp -d)
echo "| Vdc [V] | speed [m/s] | transitions/s | rms error [m/s] | max error [m/s] | settle start [s] | settle load [s] | max flux [Wb] | max current [A] |"
echo "|---|---|---|---|---|---|---|---|---|"
for vdc in 200 250 300 350 400 450 500 550; do
  for speed in 2 0.1; do
    "$enmpc" run --quiet --vdc "$vdc" --speed "$speed" --out "$tmp"
    python3 - "$tmp/summary.json" "$vdc" "$speed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
t = lambda x: "–" if x is None else f"{x:.4f}"  # null: never settled (docs/metrics.md)
print(f"| {sys.argv[2]} | {sys.argv[3]} | {s['transitions_per_s']:.0f} | {s['rms_speed_error']:.4f} | "
      f"{s['max_speed_error']:.4f} | {t(s['settling_time_start'])} | {t(s['settling_time_load'])} | "
      f"{s['max_flux']:.3f} | {s['max_current']:.1f} |")
PY
  done
done
rm -rf "$tmp"
