# SPDX-License-Identifier: Apache-2.0
# Sourced by the RTL scripts: rtl_generated_dir ROOT NAME [DIR] prints the absolute path of the
# directory with the generated RTL files (stereo_fixed_point.vh,
# stereo_regs.vh, stereo_regs.sv). Without DIR: build/release/rtl/generated, configured and
# generated first if missing. Exits 2 (message prefixed NAME) if a file is missing.
rtl_generated_dir() {
  local root=$1 name=$2 gen=${3:-} f
  if [ -z "$gen" ]; then
    gen=$root/build/release/rtl/generated
    if [ ! -f "$gen/stereo_fixed_point.vh" ] ||
       [ ! -f "$gen/stereo_regs.vh" ] || [ ! -f "$gen/stereo_regs.sv" ]; then
      (cd "$root" && { [ -f build/release/build.ninja ] || cmake --preset release >/dev/null; } &&
        cmake --build --preset release --target stereowalk_hw_tables stereowalk_regs_rtl >/dev/null)
    fi
  fi
  for f in stereo_fixed_point.vh stereo_regs.vh stereo_regs.sv; do
    if [ ! -f "$gen/$f" ]; then
      echo "$name: $gen/$f is missing" >&2
      exit 2
    fi
  done
  (cd "$gen" && pwd)
}
