#!/usr/bin/env bash
# The robot processes' command lines where the host can answer without a CAN stack: bad usage and an
# interface that cannot be opened give one line and exit 2. (The VM test checks missing, down and denied
# interfaces on a real CAN stack.) Usage: node_cli_test.sh BIN_DIR
set -uo pipefail
bin="$1"
failures=0
expect() {  # expect CODE PATTERN COMMAND...: exit status CODE, exactly one stderr line matching PATTERN
  local code="$1" pattern="$2" status lines=1
  shift 2
  if [ "$1" = --usage ]; then lines=2; shift; fi  # CLI11 adds "Run with --help for more information."
  "$@" >/dev/null 2>"$tmp"
  status=$?
  if [ "$status" -ne "$code" ] || [ "$(wc -l <"$tmp")" -ne "$lines" ] || ! head -1 "$tmp" | grep -qE "$pattern"; then
    echo "FAILED: $* -> exit $status, stderr:" >&2
    sed 's/^/  /' "$tmp" >&2
    failures=$((failures + 1))
  else
    echo "ok: $(basename "$1") ${*:2} -> exit $status: $(head -1 "$tmp")"
  fi
}
tmp="$(mktemp)"
trap 'rm -rf "$tmp" "$tmp.pairs" "$tmp.profile.yaml"' EXIT
vision=("$bin/diffbot-vision-sim" --desired-render 3.8,-0.8,0 --render-from-can)
for prog in "$bin/diffbot-fw" "$bin/diffbot-drive-emu"; do
  expect 2 "^$(basename "$prog"): .*CAN interface 'diffbotnone0'" "$prog" --can diffbotnone0
  expect 2 "^$(basename "$prog"): permission denied opening CAN interface 'vcan0'" "$bin/deny_can_socket" "$prog" --can vcan0
  expect 2 "^--node-id: Value 16 not in range 0 to 15" --usage "$prog" --can vcan0 --node-id 16
done
expect 2 "^diffbot-vision-sim: .*CAN interface 'diffbotnone0'" "${vision[@]}" --can diffbotnone0
expect 2 "^diffbot-vision-sim: permission denied opening CAN interface 'vcan0'" "$bin/deny_can_socket" "${vision[@]}" --can vcan0
expect 2 "^diffbot-vision-sim: --render-from-can needs --can IFACE" "${vision[@]}"
# The shipped node on recorded pairs: the same one-line answer for an interface it cannot open.
"$bin/diffbot-vision-sim" --desired-render 3.8,-0.8,0 --render 0,0,0 --save-dir "$tmp.pairs" >/dev/null 2>&1
shipped=("$bin/diffbot-vision" --desired-left "$tmp.pairs/desired_left.png" --desired-right "$tmp.pairs/desired_right.png" --dir "$tmp.pairs")
expect 2 "^diffbot-vision: .*CAN interface 'diffbotnone0'" "${shipped[@]}" --can diffbotnone0
expect 2 "^diffbot-vision: permission denied opening CAN interface 'vcan0'" "$bin/deny_can_socket" "${shipped[@]}" --can vcan0
expect 2 "^diffbot-fw: --phase-us 10000 must be below --period-us 10000" "$bin/diffbot-fw" --can vcan0 --phase-us 10000
printf 'schema: 1\nrobot:\n  r: 0.1\n  R: 0.2\n  u_max: 12\n  La: 0\n' >"$tmp.profile.yaml"
expect 2 "^diffbot-fw: .*profile\.yaml:6: robot\.La = 0 is out of range: the armature inductance in \[1e-06, 10\] H" \
  "$bin/diffbot-fw" --can vcan0 --robot "$tmp.profile.yaml"
# What ships has no simulated time, lock-step or scenario: those are diffbot-fw-sim's.
for opt in "--lockstep" "--time-scale 0.5" "--scenario x.yaml" "--set drive.sync=false"; do
  # shellcheck disable=SC2086
  expect 2 "^The following arguments? (was|were) not expected: .*${opt%% *}" --usage "$bin/diffbot-fw" --can vcan0 $opt
done
expect 2 "^diffbot-fw: --vesc-right-id and --vesc-left-id are both 7" \
  "$bin/diffbot-fw" --can vcan0 --drive vesc --vesc-right-id 7 --vesc-left-id 7
expect 2 "^diffbot-fw: --sync-deadline-us 10000 must be below --period-us 10000" \
  "$bin/diffbot-fw" --can vcan0 --sync-deadline-us 10000
expect 2 "^diffbot-fw-sim: bus.sync_deadline_us = 10000 us is not less than T" \
  "$bin/diffbot-fw-sim" --can vcan0 --set bus.sync_deadline_us=10000
expect 2 "^diffbot-fw-sim: --phase-us 10000 must be below --period-us 10000" "$bin/diffbot-fw-sim" --can vcan0 --phase-us 10000
expect 2 "^diffbot-fw-sim: .*controller\.k1" "$bin/diffbot-fw-sim" --can vcan0 --set controller.k1=2
expect 2 "^diffbot-fw-sim: --lockstep needs the native drives" "$bin/diffbot-fw-sim" --can vcan0 --lockstep --drive vesc
expect 2 "must be a multiple" "$bin/diffbot-drive-emu" --can vcan0 --feedback-period-us 10000 --step-us 3000
[ "$failures" -eq 0 ] || { echo "node_cli_test: $failures check(s) failed" >&2; exit 1; }
echo "node_cli_test: all checks passed"
