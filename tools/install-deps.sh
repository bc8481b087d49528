#!/usr/bin/env bash
# Installs, from Debian's packages, whatever of the build's dependencies is missing.
set -euo pipefail
# coinor-libipopt-dev: Ipopt, the QP solver of the linearised MPC (docs/lmpc.md).
# gnuplot-nox draws the figures of `enmpc run --plot` and `enmpc reproduce` (optional at run
# time: without it the tool says so and skips the figures).
packages=(g++ cmake make libgtest-dev libbenchmark-dev libtomlplusplus-dev libcli11-dev libfmt-dev
          nlohmann-json3-dev gnuplot-nox coinor-libipopt-dev pkg-config)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "Installing missing packages: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q "${missing[@]}"
fi
