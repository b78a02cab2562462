#!/usr/bin/env bash
# Where the controller step's instructions go (a maintainer's tool, not a test): single-steps one
# Ionc<float>::step of the emulated closed loop through QEMU's gdb stub and prints the instructions spent in
# each function it enters (libm, Eigen kernels and the EKF included), the ones inlined into the step counted
# as the step's own. Needs gdb-multiarch (Debian package); takes about a minute.
#   tests/mcu/profile_mcu_step.sh [path/to/diffbot-emulated.elf] [tick, default 400]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
image="${1:-$root/build/host/cortex-m4f/bin/diffbot-emulated.elf}"
tick="${2:-400}"
[ -f "$image" ] || { echo "profile_mcu_step: image '$image' not found" >&2; exit 2; }
[[ "$tick" =~ ^[0-9]+$ ]] || { echo "profile_mcu_step: tick '$tick' is not a count of ticks" >&2; exit 2; }
for tool in qemu-system-arm gdb-multiarch arm-none-eabi-addr2line; do
  command -v "$tool" >/dev/null || { echo "profile_mcu_step: $tool not installed" >&2; exit 2; }
done
entry="$(arm-none-eabi-nm -C "$image" | awk '/ diffbot::core::Ionc<float, diffbot::core::IoncProduct>::step\(/ && !n++ { print $1 }')"
[ -n "$entry" ] || { echo "profile_mcu_step: no Ionc<float>::step in '$image'" >&2; exit 2; }
work="$(mktemp -d)"
port=$((20000 + RANDOM % 20000))
qemu-system-arm -M mps2-an386 -nographic -icount shift=0 -semihosting-config enable=on,target=native -append bench \
  -kernel "$image" -gdb "tcp::$port" -S </dev/null >"$work/qemu.log" 2>&1 &
qemu=$!
trap 'kill $qemu 2>/dev/null || true; rm -rf "$work"' EXIT
cat >"$work/trace.py" <<PY
import gdb
gdb.execute("set pagination off")
gdb.execute("target remote :$port")
gdb.execute("break *0x$entry")  # the entry itself: lr is the return address, sp the caller's
for _ in range($tick):
    gdb.execute("continue", to_string=True)
ret = int(gdb.parse_and_eval("\$lr")) & ~1
sp = int(gdb.parse_and_eval("\$sp"))
with open("$work/pcs.txt", "w") as out:
    for _ in range(50000):
        gdb.execute("stepi", to_string=True)
        pc = int(gdb.parse_and_eval("\$pc"))
        if pc == ret and int(gdb.parse_and_eval("\$sp")) == sp:
            break
        out.write(hex(pc) + "\n")
gdb.execute("kill")
PY
timeout 600 gdb-multiarch -batch -nx "$image" -x "$work/trace.py" >"$work/gdb.log" 2>&1 ||
  { cat "$work/gdb.log" >&2; exit 1; }
[ -s "$work/pcs.txt" ] || { cat "$work/gdb.log" >&2; exit 1; }
total=$(wc -l <"$work/pcs.txt")
echo "controller step at tick $tick: $total instructions"
xargs arm-none-eabi-addr2line -f -C -e "$image" <"$work/pcs.txt" | awk 'NR % 2 == 1' | sed 's/(.*//' |
  cut -c1-100 | sort | uniq -c | sort -rn | head -20
