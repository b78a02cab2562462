#!/usr/bin/env bash
# Instructions per control tick on the emulated Cortex-M4F. Exits 1 when the controller step's median is above
# SPEC's 6 000 (the bound with the delay compensation the flashed step runs; 5 000 without it).
# SysTick (CLKSOURCE = 1) under `-icount shift=0` counts instructions exactly: 40 per count on mps2-an386,
# calibrated by the image itself. Prints median, p99, max, min and mean over the ticks of the paper scenario
# for the controller step alone (Ionc<float>::step, on the ticks that run it), the firmware task's whole tick
# (ControlTask::tick: frames in, supervisor, odometry, reference, controller, frames out) and the whole loop
# step of the rig (with the truth-fed planner and the double-precision plant).
#   tests/mcu/bench_mcu_tick.sh [path/to/diffbot-emulated.elf]
# The default image is the host build's (build/host/cortex-m4f/bin/); the cortex-m4f preset's is
# build/cortex-m4f/bin/diffbot-emulated.elf.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
image="${1:-$root/build/host/cortex-m4f/bin/diffbot-emulated.elf}"
if [ ! -f "$image" ]; then
  echo "bench_mcu_tick: image '$image' not found; build it with: cmake --preset host && cmake --build --preset host" >&2
  exit 2
fi
command -v qemu-system-arm >/dev/null || { echo "bench_mcu_tick: qemu-system-arm not installed" >&2; exit 2; }
out="$(timeout 300 qemu-system-arm -M mps2-an386 -nographic -icount shift=0 \
  -semihosting-config enable=on,target=native -append bench -kernel "$image" </dev/null 2>&1)" || {
  echo "bench_mcu_tick: emulated run failed (status $?):" >&2
  echo "$out" >&2
  exit 1
}
echo "$out" | grep -E '^DIFFBOT (count instructions_per_count|cost)' | sed 's/^DIFFBOT //'
median="$(echo "$out" | awk '$2 == "cost" && $3 == "controller_step" { print $5 }')"
limit=6000
echo "controller step: median ${median} instructions (target <= 5000, limit ${limit})"
if ! [[ "$median" =~ ^[0-9]+$ ]]; then
  echo "bench_mcu_tick: no controller-step figure in the image's output" >&2
  exit 1
fi
if [ "$median" -gt "$limit" ]; then
  echo "bench_mcu_tick: the controller step takes ${median} instructions, above the limit of ${limit}" >&2
  exit 1
fi
