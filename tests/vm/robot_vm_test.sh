#!/usr/bin/env bash
# The robot as three Linux processes on a real kernel CAN stack: boots Debian's kernel under QEMU
# (run_vm_test.sh) with diffbot-drive-emu, diffbot-vision-sim --render-from-can and diffbot-fw-sim (diffbot-fw's task on the scenario) on vcan0, runs
# the paper scenario with the vision process killed and restarted on the way (robot_guest.sh), and checks the
# candump -L log on the host:
#   - decoded by diffbot-candecode and by candied (npm) with the project's DBC: both agree signal by signal;
#   - every frame a DBC message with a good CRC and its alive counter in sequence; heartbeat at 10 Hz +- 10 %;
#   - the goal reached within 5 cm (from the SimTruthPose frames); no fault but the injected one;
#   - the killed vision: the firmware task brakes within one tick after the reference timeout and its heartbeat
#     carries the fault; the open errors of every process; the canplayer replay of the log.
#
# Usage: robot_vm_test.sh BIN_DIR [--mode lockstep|realtime] [--scale S] [--drive-clock-rate R] [--check ARG]
#                         [--drive native|vesc] [--keep-out DIR] [harness options...]
#   BIN_DIR holds diffbot-fw, diffbot-fw-sim, diffbot-drive-emu, diffbot-vision-sim, diffbot-candecode, diffbot-canframe and
#   deny_can_socket. Default mode lockstep (simulated time advances when every process is done; the emulated
#   CPU renders a camera frame 10-60 times slower than the host). realtime runs the processes on their timers
#   at --scale S of real time (default 0.4) and reports the tick overruns; the firmware runs the SYNC cycle
#   and --drive-clock-rate R runs the drive's clock (1 + R) times as fast as the controller's. --check ARG
#   passes ARG on to check_robot_run.py (repeatable). --drive vesc (realtime only) runs two emulated VESCs
#   (diffbot-drive-emu --protocol vesc, diffbot-fw-sim --drive vesc, ids 10 and 11): candied reads their 29-bit
#   frames with vesc.dbc and the rest with diffbot.dbc; check_robot_run.py --vesc gives them the roles of the
#   native command and feedback frames for the checks.
# Exit status: 0 every check passed; 1 a check or the VM run failed; 2 bad usage.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
[ $# -ge 1 ] && [ -d "$1" ] || { echo "usage: robot_vm_test.sh BIN_DIR [--mode lockstep|realtime] [--scale S] [--drive-clock-rate R] [--check ARG] [--keep-out DIR] [harness options]" >&2; exit 2; }
bin="$(cd "$1" && pwd)"
shift
mode=lockstep
scale=0.4
drive_rate=0
drive=native
keep_out=""
check_args=()
harness=()
while [ $# -gt 0 ]; do
  case "$1" in
    --mode) mode="$2"; shift 2 ;;
    --scale) scale="$2"; shift 2 ;;
    --drive-clock-rate) drive_rate="$2"; shift 2 ;;
    --drive) drive="$2"; shift 2 ;;
    --keep-out) keep_out="$2"; shift 2 ;;
    --check) check_args+=("$2"); shift 2 ;;
    *) harness+=("$1"); shift ;;
  esac
done
case "$mode" in lockstep | realtime) ;; *) echo "robot_vm_test: --mode must be lockstep or realtime" >&2; exit 2 ;; esac
case "$drive" in native) ;; vesc) [ "$mode" = realtime ] || { echo "robot_vm_test: --drive vesc needs --mode realtime" >&2; exit 2; } ;;
  *) echo "robot_vm_test: --drive must be native or vesc" >&2; exit 2 ;; esac
drive_emu_args=""
fw_drive_args=""
if [ "$drive" = vesc ]; then
  drive_emu_args="--protocol vesc"
  fw_drive_args="--drive vesc"
  check_args+=("--vesc=10,11")
fi
for b in diffbot-fw diffbot-fw-sim diffbot-drive-emu diffbot-vision-sim diffbot-candecode diffbot-canframe deny_can_socket; do
  [ -x "$bin/$b" ] || { echo "robot_vm_test: $bin/$b not built" >&2; exit 2; }
done
say() { echo "robot_vm_test: $*"; }
die() { echo "robot_vm_test: FAILED: $*" >&2; exit 1; }

work="$(mktemp -d "${TMPDIR:-/tmp}/diffbot-robot-vm.XXXXXX")"
trap 'rm -rf "$work"' EXIT
out="${keep_out:-$work/out}"
mkdir -p "$out"
dbc="$repo/firmware/protocol/diffbot.dbc"

# The guest's settings. Camera: 320 x 240 (f = 200 px, the same field of view as the default 640 x 480),
# supersampling 4: the emulated CPU renders and processes it in about 50-120 ms.
camera="--width 320 --height 240 --focal 200 --cx 160 --cy 120 --supersampling 4"
{
  if [ "$mode" = lockstep ]; then
    # While a follower is absent the emulator paces itself at a quarter of real time: a restarting vision
    # process then costs less simulated time.
    echo 'DRIVE_ARGS="--lockstep --lockstep-fifo /tmp/lockstep.fifo --lockstep-timeout 2 --time-scale 0.25"'
    echo 'FW_ARGS="--lockstep"'
    echo "VISION_ARGS=\"--lockstep-fifo /tmp/lockstep.fifo $camera\""
  else
    # The drive's oscillator runs (1 + drive_rate) times the controller's: its time scale is that much
    # larger. The SYNC deadline covers the emulator's 2 ms polling step, the answer and the guest's jitter.
    drive_scale=$(awk -v s="$scale" -v r="$drive_rate" 'BEGIN { printf "%.6f", s * (1 + r) }')
    echo "DRIVE_ARGS=\"--time-scale $drive_scale --rt-priority 60 --step-us 2000 $drive_emu_args\""
    echo "FW_ARGS=\"--time-scale $scale --rt-priority 70 --overrun-limit 3 --set bus.sync_deadline_us=4000 $fw_drive_args\""
    echo "VISION_ARGS=\"--time-scale $scale $camera\""
  fi
  # Simulated seconds after enable: kill the vision process, start a new one, stop.
  echo "KILL_AT=10"
  echo "RESTART_AT=10.5"
  echo "END_AT=27"
  # The command frames, by alive counter (cansend lines; docs/bench.md lists them).
  for c in $(seq 0 15); do
    echo "ENABLE_$c=$("$bin/diffbot-canframe" command enable --counter "$c")"
    echo "CLEAR_$c=$("$bin/diffbot-canframe" command clear-faults --counter "$c")"
  done
} >"$work/robot_vm.conf"

# With VESC drives, a log the simulator wrote (29-bit and 11-bit frames) for canplayer in the guest.
sim_files=()
if [ "$drive" = vesc ]; then
  [ -x "$bin/diffbot-sim" ] || { echo "robot_vm_test: $bin/diffbot-sim not built" >&2; exit 2; }
  "$bin/diffbot-sim" --bus virtual --set drive.protocol=vesc --references truth --duration 2 --quiet \
    --canlog "$work/sim_vesc.log" || { echo "robot_vm_test: diffbot-sim could not write the VESC log" >&2; exit 1; }
  sim_files=(--file "$work/sim_vesc.log")
fi

start_s=$(date +%s)
status=0
"$here/run_vm_test.sh" --script "$here/robot_guest.sh" \
  --bin "$bin/diffbot-fw" --bin "$bin/diffbot-fw-sim" --bin "$bin/diffbot-drive-emu" --bin "$bin/diffbot-vision-sim" --bin "$bin/deny_can_socket" \
  --file "$work/robot_vm.conf" --file "$repo/sim/scenarios/paper.yaml" ${sim_files[@]+"${sim_files[@]}"} \
  --vcan vcan0 --vcan vcan1 \
  --smp 2 --out "$out" --console "$work/console.log" "${harness[@]+"${harness[@]}"}" || status=$?
vm_s=$(($(date +%s) - start_s))
[ -f "$out/events.log" ] && sed 's/^/  guest: /' "$out/events.log"
for f in fw drive vision1 vision2; do
  if [ -f "$out/$f.log" ]; then
    grep -E "timing|frame processing|stopping|overrun|missed" "$out/$f.log" | sed "s/^/  $f: /" | cut -c1-260 || true
  fi
done
[ "$status" -eq 0 ] || die "VM run failed with status $status after ${vm_s}s"
say "VM run ${vm_s}s ($mode)"

[ -s "$out/bus.log" ] || die "no candump log came back"
# 1. The project's decoder (DBC alone, CRC and counters per identifier).
"$bin/diffbot-candecode" --dbc "$dbc" --json "$out/bus.log" >"$work/bus.jsonl" ||
  die "diffbot-candecode could not decode every line of the log"
"$bin/diffbot-candecode" --dbc "$dbc" --json "$out/replay.log" >"$work/replay.jsonl" ||
  die "diffbot-candecode could not decode every line of the replayed log"
# 2. The third-party reader with the same DBC, compared signal by signal.
modules="${DIFFBOT_NPM_DIR:-$HOME/.cache/diffbot-npm}/node_modules"
[ -f "$modules/candied/package.json" ] || die "candied is not installed in $modules (run cmake/setup.sh)"
command -v node >/dev/null || die "node is not installed (run cmake/setup.sh)"
candied_log="$out/bus.log"
candied_json="$work/bus.jsonl"
if [ "$drive" = vesc ]; then
  # The VESC frames (29-bit identifiers, 8 hex digits) are not the DBC's: candied reads the others.
  grep -v -E '^\([0-9.]+\) [a-z0-9]+ [0-9A-F]{8}#' "$out/bus.log" >"$work/bus_native.log" || true
  "$bin/diffbot-candecode" --dbc "$dbc" --json "$work/bus_native.log" >"$work/bus_native.jsonl" ||
    die "diffbot-candecode could not decode the log without the VESC frames"
  candied_log="$work/bus_native.log"
  candied_json="$work/bus_native.jsonl"
fi
if NODE_PATH="$modules" node "$repo/host_tools/canbench/candied_crosscheck.cjs" "$dbc" "$candied_log" "$candied_json" \
  >"$work/candied.txt" 2>&1; then
  say "ok: $(tail -1 "$work/candied.txt")"
else
  head -5 "$work/candied.txt" >&2
  die "candied and diffbot-candecode disagree: $(tail -1 "$work/candied.txt")"
fi
if [ "$drive" = vesc ]; then
  # And the VESC frames with vesc.dbc.
  grep -E '^\([0-9.]+\) [a-z0-9]+ [0-9A-F]{8}#' "$out/bus.log" >"$work/bus_vesc.log" || die "no VESC frames in the log"
  "$bin/diffbot-candecode" --json "$work/bus_vesc.log" >"$work/bus_vesc.jsonl" ||
    die "diffbot-candecode could not decode the VESC frames"
  if NODE_PATH="$modules" node "$repo/host_tools/canbench/candied_crosscheck.cjs" "$repo/firmware/protocol/vesc.dbc" \
    "$work/bus_vesc.log" "$work/bus_vesc.jsonl" >"$work/candied_vesc.txt" 2>&1; then
    say "ok: VESC frames: $(tail -1 "$work/candied_vesc.txt")"
  else
    head -5 "$work/candied_vesc.txt" >&2
    die "candied and diffbot-candecode disagree on the VESC frames: $(tail -1 "$work/candied_vesc.txt")"
  fi
fi
if [ "$drive" = vesc ]; then
  # The simulator's log through canplayer: accepted, and every frame back as it was (id width, data).
  [ "$(cat "$out/sim_canplayer.exit" 2>/dev/null)" = 0 ] ||
    die "canplayer refused the simulator's VESC log: $(head -1 "$out/sim_canplayer.err" 2>/dev/null)"
  if ! cmp -s <(cut -d' ' -f3 "$work/sim_vesc.log") <(cut -d' ' -f3 "$out/sim_replay.log"); then
    die "canplayer's replay of the simulator's VESC log differs: $(wc -l <"$out/sim_replay.log") of $(wc -l <"$work/sim_vesc.log") lines"
  fi
  say "ok: canplayer replayed all $(wc -l <"$work/sim_vesc.log") lines of the simulator's VESC log"
fi
# 3. The rest, from the decoded frames.
real_scale=1
[ "$mode" = realtime ] && real_scale="$scale"
/usr/bin/python3 "$here/check_robot_run.py" --run "$out" --decoded "$work/bus.jsonl" \
  --replay-decoded "$work/replay.jsonl" --mode "$mode" --scale "$real_scale" ${check_args[@]+"${check_args[@]}"} ||
  die "robot checks failed"
say "all checks passed in $(($(date +%s) - start_s))s"
