#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian packages stereowalk needs, only those that are missing; quiet when all are there.
set -euo pipefail
# sdcc-ucsim: the s51 simulator that runs the 8051 firmware image in tests/firmware_mcs51.
# clang, libclang-rt-14-dev: libFuzzer and the sanitizers of scripts/fuzz_firmware.sh.
# z3: the SMT solver under yosys-smtbmc for the RTL's formal proofs (tests/formal).
packages=(cmake ninja-build g++ python3 pkg-config verilator yosys sdcc sdcc-ucsim libeigen3-dev
  libopencv-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev
  clang libclang-rt-14-dev z3)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
