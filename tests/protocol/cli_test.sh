#!/usr/bin/env bash
# Checks diffbot-canframe and diffbot-candecode end to end: output formats, exit status, bad input.
# Usage: cli_test.sh <diffbot-canframe> <diffbot-candecode> <dbc> <data dir> <vesc dbc>
set -u
canframe=$1
candecode=$2
dbc=$3
data=$4
vesc_dbc=$5
failures=0

check() {  # check <description> <expected exit status> <expected stdout regex> -- command...
  local what=$1 want_status=$2 want_out=$3
  shift 4
  local out status
  out=$("$@" 2>/tmp/cli_test_stderr.$$)
  status=$?
  if [ "$status" -ne "$want_status" ]; then
    echo "FAIL: $what: exit status $status, expected $want_status ($(cat /tmp/cli_test_stderr.$$))"
    failures=$((failures + 1))
  elif ! printf '%s\n' "$out" | grep -Eq -- "$want_out"; then
    echo "FAIL: $what: output '$out' does not match '$want_out'"
    failures=$((failures + 1))
  else
    echo "ok: $what"
  fi
}

# diffbot-canframe: byte layout (CRC byte left open), node ids, refusals.
check "reference example" 0 '^103#[0-9A-F]{2}03C80000000000$' -- "$canframe" reference --v 0.2 --omega 0 --counter 3
check "command enable" 0 '^011#[0-9A-F]{2}00010000000000$' -- "$canframe" command enable
check "command estop" 0 '^011#[0-9A-F]{2}00040000000000$' -- "$canframe" command estop
check "command clear-faults" 0 '^011#[0-9A-F]{2}00030000000000$' -- "$canframe" command clear-faults
check "vision node id" 0 '^109#' -- "$canframe" --vision-id 9 reference --v 0 --omega 0
check "controller node id after the message" 0 '^01F#' -- "$canframe" command disable --controller-id 15
check "motor command" 0 '^041#[0-9A-F]{2}10D2042EFB0000$' -- "$canframe" motor-command --u1 1.234 --u2 -1.234 --enable
check "left feedback" 0 '^062#' -- "$canframe" motor-feedback --wheel left --speed 1 --current 0 --encoder 7
check "sync: header alone" 0 '^081#[0-9A-F]{2}05000000000000$' -- "$canframe" sync --counter 5
check "sync counter before the message" 0 '^081#[0-9A-F]{2}0F000000000000$' -- "$canframe" --counter 15 sync
check "sync follows the controller id" 0 '^08F#[0-9A-F]{2}00000000000000$' -- "$canframe" sync --controller-id 15
check "sync counter 16 refused" 2 '^$' -- "$canframe" sync --counter 16
check "sync takes no values" 2 '^$' -- "$canframe" sync --v 0.1
check "NaN refused" 2 '^$' -- "$canframe" reference --v nan --omega 0
check "out of range refused" 2 '^$' -- "$canframe" reference --v 5.5 --omega 0
check "beyond range 3 refused" 2 '^$' -- "$canframe" motor-command --u1 32000.5 --u2 0
check "48 V command at range 1" 0 '^041#[0-9A-F]{2}30C01200000000$' -- "$canframe" motor-command --u1 48 --u2 0 --enable
check "range 1 -> candecode" 0 'MotorCommand +crc ok #0 initial +enable=1 +range=1 +u1_x10=48.00 V +u2_x10=0.00 V' -- bash -c \
  "echo \"(1.0) can0 \$('$canframe' motor-command --u1 48 --u2 0 --enable)\" | '$candecode' --dbc '$dbc'"
check "counter 16 refused" 2 '^$' -- "$canframe" reference --v 0 --omega 0 --counter 16
check "unknown command refused" 2 '^$' -- "$canframe" command launch
check "no message" 2 '^$' -- "$canframe"
check "help" 0 'reference' -- "$canframe" --help
check "help lists sync" 0 'sync' -- "$canframe" --help

# Every frame diffbot-canframe prints decodes with crc ok through the DBC.
frame=$("$canframe" telemetry-clf --margin -0.5 --lyapunov 2 --valid --counter 9)
check "canframe -> candecode" 0 'TelemetryClf +crc ok #9 initial +valid=1 .*margin=-0.500000' -- \
  bash -c "echo '(1.000000) can0 $frame' | '$candecode' --dbc '$dbc'"
sync3=$("$canframe" sync --counter 3)
sync5=$("$canframe" sync --counter 5)
check "sync -> candecode table" 0 '0x081 +Sync +crc ok #5 some_lost' -- \
  bash -c "printf '(1.000000) can0 %s\n(1.010000) can0 %s\n' '$sync3' '$sync5' | '$candecode' --dbc '$dbc' | tail -1"
check "sync -> candecode json" 0 '"counter":3,"crc_ok":true,.*"message":"Sync".*"signals":\{"counter":3\.0,"crc":[0-9.]+\}' -- \
  bash -c "echo '(1.000000) can0 $sync3' | '$candecode' --dbc '$dbc' --json"
check "sync under another controller id" 0 '0x084 +Sync +crc ok #3 initial' -- bash -c \
  "echo \"(1.0) can0 \$('$canframe' --controller-id 4 sync --counter 3)\" | '$candecode' --dbc '$dbc' --controller-id 4"

# diffbot-candecode: the bench log decodes to the recorded JSON (exit 1: the log has two malformed lines).
check "bench log json" 0 '^same$' -- bash -c "'$candecode' --dbc '$dbc' --json '$data/bench.log' 2>/dev/null > /tmp/cli_test_json.$$; \
  test \$? -eq 1 && diff -q /tmp/cli_test_json.$$ '$data/bench.jsonl' >/dev/null && echo same"
check "bad lines named with their numbers" 0 'bench.log:29: .*bench.log:30: ' -- bash -c \
  "'$candecode' --dbc '$dbc' '$data/bench.log' 2>&1 >/dev/null | tr '\n' ' '"
check "table has every message" 1 'TelemetryIdentDrive +crc ok #0 initial +e_nu1=2.047 rad/s' -- \
  "$candecode" --dbc "$dbc" "$data/bench.log"
check "table has the SYNC stream" 1 '0x081 +Sync +crc ok #1 ok' -- "$candecode" --dbc "$dbc" "$data/bench.log"
check "stdin" 0 'Heartbeat' -- bash -c "head -1 '$data/bench.log' | '$candecode' --dbc '$dbc' -"
check "unreadable log" 2 '^$' -- "$candecode" --dbc "$dbc" /nonexistent.log
check "unreadable dbc" 2 '^$' -- "$candecode" --dbc /nonexistent.dbc "$data/bench.log"
check "node id remap" 0 'Reference +crc ok #0 initial +v_r=0.100' -- bash -c \
  "echo \"(1.0) can0 \$('$canframe' --vision-id 7 reference --v 0.1 --omega 0)\" | '$candecode' --dbc '$dbc' --vision-id 7"
check "bad option" 2 '^$' -- "$candecode" --no-such-option

# VESC frames (extended identifiers, big-endian, no CRC): diffbot-canframe's bytes, refusals, and their
# decoding through the VESC DBC next to the diffbot one.
check "vesc comm_can.md example: 51 A to VESC 23" 0 '^00000117#0000C738$' -- "$canframe" vesc-current --id 23 --current 51
check "vesc duty" 0 '^0000000A#0000C350$' -- "$canframe" vesc-duty --id 10 --duty 0.5
check "vesc duty to every VESC" 0 '^000000FF#FFFF3CB0$' -- "$canframe" vesc-duty --id 255 --duty -0.5
check "vesc status" 0 '^0000090A#FFFFFC18007B01F4$' -- "$canframe" vesc-status --id 10 --erpm -1000 --current 12.3 --duty 0.5
check "vesc status4" 0 '^0000100B#01C7FF9C00202328$' -- \
  "$canframe" vesc-status4 --id 11 --temp-fet 45.5 --temp-motor -10 --current-in 3.2 --pid-pos 180
check "vesc status5" 0 '^00001B0B#075BCD1501E20000$' -- "$canframe" vesc-status5 --id 11 --tacho 123456789 --vin 48.2
check "vesc duty beyond 1 refused" 2 '^$' -- "$canframe" vesc-duty --id 10 --duty 1.5
check "vesc status duty beyond 1 refused" 2 '^$' -- "$canframe" vesc-status --id 10 --erpm 0 --current 0 --duty -1.01
check "vesc NaN refused" 2 '^$' -- "$canframe" vesc-current --id 10 --current nan
check "vesc erpm beyond int32 refused" 2 '^$' -- "$canframe" vesc-status --id 10 --erpm 3000000000 --current 0 --duty 0
check "vesc id 256 refused" 2 '^$' -- "$canframe" vesc-duty --id 256 --duty 0
check "vesc id required" 2 '^$' -- "$canframe" vesc-duty --duty 0
check "help lists the vesc frames" 0 'vesc-status5' -- "$canframe" --help
vstatus=$("$canframe" vesc-status --id 10 --erpm -1000 --current 12.3 --duty 0.5)
vstatus5=$("$canframe" vesc-status5 --id 11 --tacho 123456789 --vin 48.2)
vduty=$("$canframe" vesc-duty --id 11 --duty -0.25)
check "vesc -> candecode table" 0 '0000090A +VescStatusRight +- +erpm=-1000 erpm +current=12.3 A +duty=0.500$' -- \
  bash -c "echo '(1.000000) can0 $vstatus' | '$candecode' --dbc '$dbc' --vesc-dbc '$vesc_dbc' | tail -1"
check "vesc -> candecode json" 0 '"message":"VescStatus5Left".*"signals":\{"input_voltage":48\.2,"tachometer":123456789\.0\}' -- \
  bash -c "echo '(1.000000) can0 $vstatus5' | '$candecode' --dbc '$dbc' --vesc-dbc '$vesc_dbc' --json"
check "vesc and native frames in one log" 0 'Sync +crc ok #3 initial.*VescSetDutyLeft +- +duty=-0.25000' -- \
  bash -c "printf '(1.0) can0 %s\n(1.1) can0 %s\n' '$sync3' '$vduty' | '$candecode' --dbc '$dbc' --vesc-dbc '$vesc_dbc' | tr '\n' ' '"
check "vesc id not in the DBC stays undecoded" 0 '0000090C +\? ' -- bash -c \
  "echo \"(1.0) can0 \$('$canframe' vesc-status --id 12 --erpm 1 --current 0 --duty 0)\" | '$candecode' --dbc '$dbc' --vesc-dbc '$vesc_dbc' | tail -1"
check "--no-vesc decodes with --dbc alone" 0 '0000090A +\? ' -- \
  bash -c "echo '(1.000000) can0 $vstatus' | '$candecode' --dbc '$dbc' --no-vesc | tail -1"
check "bench log json unchanged with the vesc dbc" 0 '^same$' -- bash -c "'$candecode' --dbc '$dbc' --vesc-dbc '$vesc_dbc' --json '$data/bench.log' 2>/dev/null > /tmp/cli_test_json.$$; \
  test \$? -eq 1 && diff -q /tmp/cli_test_json.$$ '$data/bench.jsonl' >/dev/null && echo same"
check "unreadable vesc dbc" 2 '^$' -- "$candecode" --dbc "$dbc" --vesc-dbc /nonexistent.dbc "$data/bench.log"

rm -f /tmp/cli_test_stderr.$$ /tmp/cli_test_json.$$
if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"
