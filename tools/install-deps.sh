#!/usr/bin/env bash
# Installs, from Debian's packages, whatever of the build's dependencies is missing.
set -euo pipefail
# gnuplot-nox draws the figures of `enmpc run --plot` and `enmpc-reproduce` (optional at run
# time: without it the tool says so and skips the figures).
# libsqlite3-dev holds the results store of `enmpc sweep`; libopenmpi-dev and openmpi-bin spread a
# sweep over MPI ranks (ENMPC_WITH_MPI, on when found).
packages=(g++ cmake make libgtest-dev libbenchmark-dev libtomlplusplus-dev libcli11-dev libfmt-dev
          nlohmann-json3-dev gnuplot-nox libsqlite3-dev libopenmpi-dev openmpi-bin)
# matio (enmpc run --format mat); the Cortex-M cross build and its QEMU run
# (tools/embedded.sh); the Python module (pybind11, NumPy) and its tests with Debian's
# /usr/bin/python3, pytest and SciPy (reads .mat files back).
packages+=(pkg-config libmatio-dev gcc-arm-none-eabi libnewlib-arm-none-eabi
           libstdc++-arm-none-eabi-newlib qemu-system-arm pybind11-dev python3-pybind11 python3-dev
           python3-numpy python3-pytest python3-scipy python3-matplotlib)
# Ipopt, the QP solver of the linearised MPC (docs/lmpc.md).
packages+=(coinor-libipopt-dev)
# clang-14 and its sanitizer and libFuzzer runtimes build the one sanitizer tree (the suite
# under ASan + UBSan and the fuzz targets, tools/sanitized_build.sh); Ninja builds both trees.
packages+=(clang-14 libclang-rt-14-dev ninja-build)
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
