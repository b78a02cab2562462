#!/usr/bin/env bash
# Per robot profile (benchmark, not a test): for each shipped profile (or the profiles given), a cortex-m4f
# build of its own (build/mcu-<profile>, configured with -DDIFFBOT_ROBOT=<profile>) of the NUCLEO image and
# the emulated image, then one table: the NUCLEO image's flash (text + data) and RAM (data + bss) against
# its 64 KiB / 16 KiB budget, and the controller step's median and max instructions on the emulated
# Cortex-M4F (tests/mcu/bench_mcu_tick.sh) over the paper scenario driven by that robot.
#   tests/mcu/bench_mcu_profiles.sh [profile.yaml ...]      (JOBS=n: parallel compile jobs, default 2)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
jobs="${JOBS:-2}"
if [ $# -eq 0 ]; then
  set -- "$root"/firmware/profiles/{paper,small_indoor,mid_9kg,heavy_100kg,geometry_only}.yaml
fi
rows=()
for profile in "$@"; do
  profile="$(cd "$(dirname "$profile")" && pwd)/$(basename "$profile")"
  name="$(basename "$profile" .yaml)"
  build="$root/build/mcu-$name"
  echo "bench_mcu_profiles: $name: building in $build" >&2
  cmake -S "$root" -B "$build" -G Ninja --toolchain "$root/toolchains/cortex-m4f.cmake" \
    -DCMAKE_BUILD_TYPE=MinSizeRel -DDIFFBOT_BUILD_TESTS=OFF -DDIFFBOT_BUILD_BENCHMARKS=OFF -DDIFFBOT_WERROR=ON \
    -DDIFFBOT_ROBOT="$profile" >"$build.configure.log" 2>&1 || { cat "$build.configure.log" >&2; exit 1; }
  cmake --build "$build" -j "$jobs" --target diffbot-nucleo-f446re diffbot-emulated >"$build.build.log" 2>&1 ||
    { tail -30 "$build.build.log" >&2; exit 1; }
  # arm-none-eabi-size: text data bss dec hex filename
  read -r text data bss _ < <(tail -1 "$build/bin/diffbot-nucleo-f446re.size.txt")
  flash=$((text + data))
  ram=$((data + bss))
  bench="$("$root/tests/mcu/bench_mcu_tick.sh" "$build/bin/diffbot-emulated.elf")"
  median="$(echo "$bench" | awk '$1 == "cost" && $2 == "controller_step" { print $4 }')"
  max="$(echo "$bench" | awk '$1 == "cost" && $2 == "controller_step" { print $8 }')"
  rows+=("$(printf '| %-13s | %6d B (%5.1f %%)  | %6d B (%5.1f %%)  | %11s | %8s |' "$name" "$flash" \
    "$(echo "100 * $flash / 65536" | bc -l)" "$ram" "$(echo "100 * $ram / 16384" | bc -l)" "$median" "$max")")
done
echo "| profile       | flash / 64 KiB      | RAM / 16 KiB        | step median | step max |"
echo "|---------------|---------------------|---------------------|-------------|----------|"
printf '%s\n' "${rows[@]}"
