# Guest script of robot_vm_test.sh (busy box sh in the VM, working directory $OUT): the robot as three
# processes on vcan0 with candump -L alongside. Settings come from $SHARE/robot_vm.conf (written by the host
# script): time scale, durations, the command frames, the vision options.
#
#  1. the open errors: missing interface, interface down, permission denied (seccomp), for each process;
#  2. the paper scenario: driver emulator, vision rendering from SimTruthPose, firmware; enable with cansend;
#     the vision process is killed at KILL_AT (simulated s after enable), a new one started at RESTART_AT, the
#     latched reference timeout cleared with cansend, and the run goes on to the goal until END_AT;
#  3. SIGTERM to diffbot-fw-sim (its exit status and last motor command are checked on the host), then the others;
#  4. canplayer replays the log onto vcan1, recorded again by candump, for the host to compare;
#  5. with --drive vesc, canplayer replays a VESC run's log written by diffbot-sim onto vcan1 the same way.
set -u
. "$SHARE/robot_vm.conf"
status=0
note() { echo "robot_guest: $*"; echo "$*" >>events.log; }
# sleep_sim SECONDS: waits that many simulated seconds, counted in SimTruthPose frames (100 per second): the
# emulator's clock, in lock-step as in (scaled) real time.
# Gives up after 10 s of wall time without one (the emulator is gone).
sleep_sim() {
  candump -n "$(awk -v s="$1" 'BEGIN { printf "%d", s * 100 + 0.5 }')" -T 10000 vcan0,7D2:7FF >/dev/null 2>&1
}
uptime_s() { cut -d' ' -f1 /proc/uptime; }
# wait_listener IFACE: until a socket receives on IFACE (a receiver line in rcvlist_all, not "(IFACE: no entry)").
wait_listener() {
  i=0
  while ! grep -qE "^ +$1 +[0-9A-Fa-f]+ " /proc/net/can/rcvlist_all 2>/dev/null; do
    i=$((i + 1)); [ "$i" -gt 200 ] && return 1
    sleep 0.05
  done
}

# --- 1. open errors ----------------------------------------------------------------------------------------
ip link add dev vcandown type vcan
: >errors.log
for iface in can9 vcandown vcan0; do
  for prog in "diffbot-fw" "diffbot-drive-emu" "diffbot-vision-sim --desired-render 3.8,-0.8,0 --render-from-can"; do
    name=${prog%% *}
    if [ "$iface" = vcan0 ]; then
      # shellcheck disable=SC2086
      deny_can_socket $prog --can vcan0 >/dev/null 2>err.txt
      code=$?
      case_name=permission-denied
    else
      # shellcheck disable=SC2086
      $prog --can "$iface" >/dev/null 2>err.txt
      code=$?
      case_name=$([ "$iface" = can9 ] && echo missing-interface || echo interface-down)
    fi
    echo "$case_name $name exit=$code lines=$(wc -l <err.txt) stderr=$(head -1 err.txt)" >>errors.log
  done
done
cat errors.log

# --- 2. the robot ----------------------------------------------------------------------------------------
candump -L vcan0 >bus.log 2>candump.err &
dump=$!
wait_listener vcan0 || { note "candump did not start"; exit 3; }
common="--can vcan0"
mkfifo /tmp/lockstep.fifo
note "start $(uptime_s)"
# shellcheck disable=SC2086
diffbot-drive-emu $common --scenario "$SHARE/paper.yaml" $DRIVE_ARGS >drive.out 2>drive.log &
drive=$!
# shellcheck disable=SC2086
diffbot-vision-sim $common --desired-render 3.8,-0.8,0 --render-from-can $VISION_ARGS >vision1.out 2>vision1.log &
vision=$!
# shellcheck disable=SC2086
diffbot-fw-sim $common --scenario "$SHARE/paper.yaml" $FW_ARGS >fw.out 2>fw.log &
fw=$!

# Enable once references flow (the firmware faults at once when it runs without a fresh reference).
counter=0
send_command() {  # send_command enable|clear: the next alive counter of the command stream
  eval "frame=\$$(echo "$1" | tr a-z A-Z)_$counter"
  cansend vcan0 "$frame"
  note "cansend vcan0 $frame ($1, counter $counter) at $(uptime_s)"
  counter=$(((counter + 1) % 16))
}
heartbeat_state() { candump -n 1 -T "$1" -L vcan0,701:7FF 2>/dev/null | sed -n 's/.*#..\(.\).*/\1/p'; }
wait_reference() { candump -n 1 -T "$1" -L vcan0,103:7FF 2>/dev/null | grep -q '#'; }
if ! wait_reference 60000; then note "no reference frame within 60 s"; status=1; fi
tries=0
while [ "$status" -eq 0 ]; do
  send_command enable
  sleep_sim 0.3
  [ "$(heartbeat_state 5000)" = 2 ] && break
  tries=$((tries + 1))
  [ "$tries" -ge 5 ] && { note "the controller did not enter running"; status=1; }
done
note "running $(uptime_s)"

if [ "$status" -eq 0 ]; then
  sleep_sim "$KILL_AT"
  kill -KILL "$vision"
  note "vision killed $(uptime_s)"
  wait "$vision" 2>/dev/null
  sleep_sim "$(awk -v a="$RESTART_AT" -v b="$KILL_AT" 'BEGIN { print a - b }')"
  # shellcheck disable=SC2086
  diffbot-vision-sim $common --desired-render 3.8,-0.8,0 --render-from-can $VISION_ARGS >vision2.out 2>vision2.log &
  vision=$!
  note "vision restarted $(uptime_s)"
  if wait_reference 60000; then
    # The new process's first frame restarts the alive counter and is not used: clear once the stream is
    # usable again (a clear is refused while the reference is still stale).
    sleep_sim 0.2
    tries=0
    while :; do
      send_command clear
      sleep_sim 0.3
      [ "$(heartbeat_state 5000)" = 2 ] && break
      tries=$((tries + 1))
      [ "$tries" -ge 3 ] && { note "the controller did not resume running after clear"; status=1; break; }
    done
  else
    note "the restarted vision sent no reference"; status=1
  fi
  note "resumed $(uptime_s)"
  sleep_sim "$(awk -v a="$END_AT" -v b="$RESTART_AT" 'BEGIN { print a - b }')"
fi

# --- 3. stop: the firmware first (its last frame must be 0 V, disabled), then the others --------------------
kill -TERM "$fw"
wait "$fw"
echo "$?" >fw.exit
note "fw stopped $(uptime_s), exit $(cat fw.exit)"
sleep_sim 0.1
kill -TERM "$vision" "$drive"
wait "$vision"; echo "$?" >vision.exit
wait "$drive"; echo "$?" >drive.exit
kill -TERM "$dump"
wait "$dump"
note "stopped $(uptime_s)"

# --- 4. replay: canplayer reads the log back onto vcan1 -----------------------------------------------------
candump -r 67108864 -L vcan1 >replay.log 2>replay.err &
dump=$!
wait_listener vcan1 || note "candump on vcan1 did not start"
canplayer -I bus.log -t vcan1=vcan0 2>canplayer.err
echo "$?" >canplayer.exit
sleep 0.5
kill -TERM "$dump"
wait "$dump"
note "replayed $(wc -l <replay.log) of $(wc -l <bus.log) frames $(uptime_s)"

# --- 5. a log the simulator wrote (diffbot-sim --canlog, VESC drives): canplayer must take every line -------
if [ -f "$SHARE/sim_vesc.log" ]; then
  candump -r 67108864 -L vcan1 >sim_replay.log 2>sim_replay.err &
  dump=$!
  wait_listener vcan1 || note "candump on vcan1 did not start"
  canplayer -I "$SHARE/sim_vesc.log" vcan1=vbus0 2>sim_canplayer.err
  echo "$?" >sim_canplayer.exit
  sleep 0.5
  kill -TERM "$dump"
  wait "$dump"
  note "replayed the simulator's log: $(wc -l <sim_replay.log) of $(wc -l <"$SHARE/sim_vesc.log") frames"
fi
cp /proc/net/can/stats can_stats.txt 2>/dev/null
exit "$status"
