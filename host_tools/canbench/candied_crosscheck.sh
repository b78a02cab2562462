#!/usr/bin/env bash
# Random frames of every message through diffbot-canframe, decoded by diffbot-candecode and by candied (npm),
# compared value by value (candied_crosscheck.cjs): the diffbot messages with diffbot.dbc, then the VESC
# frames (both default VESCs, the broadcast id and an id the DBC does not list) with vesc.dbc. Needs node
# and candied:
#   (cd /tmp/candied && npm install candied)
#   host_tools/canbench/candied_crosscheck.sh /tmp/candied/node_modules [frames per message, default 20]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
modules=${1:?usage: candied_crosscheck.sh <node_modules containing candied> [frames per message]}
per_message=${2:-20}
bin=${DIFFBOT_BIN:-$root/build/host/bin}
dbc=$root/firmware/protocol/diffbot.dbc
vesc_dbc=$root/firmware/protocol/vesc.dbc
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# uniform <min> <max> <decimals>: a random value in [min, max] (awk's rand, seeded per call sequence)
seed=1
uniform() {
  seed=$((seed + 1))
  awk -v s="$seed" -v lo="$1" -v hi="$2" -v d="$3" 'BEGIN { srand(s); printf "%.*f", d, lo + (hi - lo) * rand() }'
}
flag() { if [ $((RANDOM % 2)) -eq 1 ]; then echo "$1"; fi; }

log=$work/random.log
t=0
for ((i = 0; i < per_message; i++)); do
  c=$((i % 16))
  # The motor frames' range selector: frame i reaches range i mod 4 (spans 32, 320, 3200, 32000 V; 30 ...
  # 30000 rad/s; 15 ... 15000 A), so every multiplexed signal of diffbot.dbc is exercised.
  r=$((i % 4))
  u=$((32 * 10 ** r))
  nu=$((30 * 10 ** r))
  i_max=$((15 * 10 ** r))
  cmds=(
    "command $(echo enable disable clear-faults estop | tr ' ' '\n' | sed -n "$((i % 4 + 1))p")"
    "motor-command --u1 $(uniform -$u 32 3) --u2 $(uniform -32 $u 3) $(flag --enable)"
    "motor-feedback --wheel right --speed $(uniform -$nu $nu 3) --current $(uniform -15 15 4) --encoder $((RANDOM * 2 % 65536)) $(flag --enabled) $(flag --fault)"
    "motor-feedback --wheel left --speed $(uniform -30 30 3) --current $(uniform -$i_max $i_max 4) --encoder $((RANDOM % 65536)) $(flag --enabled)"
    "reference --v $(uniform -5 5 3) --omega $(uniform -10 10 3)"
    "reference-pose --x $(uniform -32.767 32.767 3) --y $(uniform -32.767 32.767 3) --theta $(uniform -3.1416 3.1416 4)"
    "heartbeat --state $(echo boot idle running fault estop | tr ' ' '\n' | sed -n "$((i % 5 + 1))p") --faults $((RANDOM % 65536)) --invalid-frames $((RANDOM % 65536)) --overruns $((RANDOM % 256)) --bus-off $((RANDOM % 256))"
    "telemetry-pose --x $(uniform -32.767 32.767 3) --y $(uniform -32.767 32.767 3) --theta $(uniform -3.1416 3.1416 4)"
    "telemetry-tracking --e-x $(uniform -3.2767 3.2767 4) --e-y $(uniform -3.2767 3.2767 4) --e-theta $(uniform -3.2767 3.2767 4)"
    "telemetry-ident-pose --e-x $(uniform -0.32767 0.32767 5) --e-y $(uniform -0.32767 0.32767 5) --e-theta $(uniform -0.32767 0.32767 5)"
    "telemetry-ident-drive --e-nu1 $(uniform -2.047 2.047 3) --e-nu2 $(uniform -2.047 2.047 3) --e-i1 $(uniform -2.047 2.047 3) --e-i2 $(uniform -2.047 2.047 3)"
    "telemetry-clf --margin $(uniform -4 4 6) --lyapunov $(uniform 0 40 5) $(flag --valid) $(flag --u1-saturated) $(flag --u2-saturated)"
    "sync"
  )
  for cmd in "${cmds[@]}"; do
    t=$((t + 1000))
    # shellcheck disable=SC2086
    printf '(1700000000.%06d) vcan0 %s\n' "$t" "$("$bin/diffbot-canframe" $cmd --counter "$c")" >> "$log"
  done
done
"$bin/diffbot-candecode" --dbc "$dbc" --json "$log" > "$work/decoded.jsonl"
NODE_PATH=$modules node "$here/candied_crosscheck.cjs" "$dbc" "$log" "$work/decoded.jsonl"

vesc_log=$work/vesc.log
t=0
for ((i = 0; i < per_message; i++)); do
  for id in 10 11 255 12; do
    cmds=(
      "vesc-duty --duty $(uniform -1 1 5)"
      "vesc-current --current $(uniform -2000 2000 3)"
      "vesc-status --erpm $(uniform -2147483648 2147483647 0) --current $(uniform -3276.8 3276.7 1) --duty $(uniform -1 1 3)"
      "vesc-status4 --temp-fet $(uniform -3276.8 3276.7 1) --temp-motor $(uniform -40 150 1) --current-in $(uniform -3276.8 3276.7 1) --pid-pos $(uniform -655.36 655.34 2)"
      "vesc-status5 --tacho $(uniform -2147483648 2147483647 0) --vin $(uniform -3276.8 3276.7 1)"
    )
    for cmd in "${cmds[@]}"; do
      # Status frames have no broadcast form.
      if [ "$id" = 255 ] && [[ "$cmd" == vesc-status* ]]; then continue; fi
      t=$((t + 1000))
      # shellcheck disable=SC2086
      printf '(1700000000.%06d) vcan0 %s\n' "$t" "$("$bin/diffbot-canframe" $cmd --id "$id")" >> "$vesc_log"
    done
  done
done
"$bin/diffbot-candecode" --dbc "$dbc" --vesc-dbc "$vesc_dbc" --json "$vesc_log" > "$work/vesc_decoded.jsonl"
NODE_PATH=$modules node "$here/candied_crosscheck.cjs" "$vesc_dbc" "$vesc_log" "$work/vesc_decoded.jsonl"
