# shellcheck shell=sh disable=SC2086 # $desired and $sbs are lists of options, split on purpose
# Guest script for vivid_vm_test.sh (busybox sh in the VM, working directory $OUT). vivid was loaded with
# three instances of one HDMI capture and one HDMI output each: instances 0 and 1 are the left and right
# cameras, instance 2 a side-by-side stereo camera. diffbot-v4l2-feed writes a rendered pair into the outputs
# and switches on vivid's loop-back; diffbot-vision captures it back through V4L2 (references on vcan0).
node() {  # node INSTANCE cap|out -> /dev/videoN
  for n in /sys/class/video4linux/video*; do
    [ "$(cat "$n/name")" = "vivid-00$1-vid-$2" ] && { echo "/dev/$(basename "$n")"; return; }
  done
  echo "/dev/missing-vivid-$1-$2"
}
for n in /sys/class/video4linux/video*; do echo "/dev/$(basename "$n") $(cat "$n/name")"; done >devices.txt
cat devices.txt
cap0=$(node 0 cap) out0=$(node 0 out) cap1=$(node 1 cap) out1=$(node 1 out) cap2=$(node 2 cap) out2=$(node 2 out)
status=0
desired="--desired-left $SHARE/desired_left.png --desired-right $SHARE/desired_right.png"
pose="1.8,-0.4,0"
sbs="--width 320 --focal 200 --cx 160"  # each eye half of a 640x480 frame

wait_feed() {  # wait_feed LOG LINES: until the feeder has set up its outputs
  i=0
  while [ "$(grep -c 'YUYV' "$1" 2>/dev/null)" -lt "$2" ]; do
    i=$((i + 1))
    [ "$i" -gt 100 ] && { echo "feeder did not start:"; cat "$1"; return 1; }
    sleep 0.1
  done
}

diffbot-v4l2-feed --output "$out0" --output "$out1" --vivid-loop "$cap0" --vivid-loop "$cap1" \
  --render "$pose" --noise 0 >feed.log 2>&1 &
feed=$!
diffbot-v4l2-feed --output "$out2" --vivid-loop "$cap2" --side-by-side --render "$pose" --noise 0 $sbs \
  >feed_sbs.log 2>&1 &
feed_sbs=$!
wait_feed feed.log 2 && wait_feed feed_sbs.log 1 || status=1

# Two cameras, paired by driver time stamp, references on vcan0 (candump -L watches them).
candump -L vcan0 >candump.log 2>candump.err &
candump_pid=$!
i=0
while ! grep -q "vcan0" /proc/net/can/rcvlist_all 2>/dev/null; do
  i=$((i + 1)); [ "$i" -gt 100 ] && { echo "candump did not start"; status=1; break; }; sleep 0.05
done
start=$(date +%s)
diffbot-vision $desired --left "$cap0" --right "$cap1" --frames 30 --json --can vcan0 >pair.jsonl 2>pair.err
echo "$?" >pair.exit
kill -TERM "$candump_pid"  # flushes its buffered -L output
wait "$candump_pid"
echo "two cameras: exit $(cat pair.exit), $(($(date +%s) - start)) s"
cat pair.err
tail -1 pair.jsonl

# One side-by-side device.
diffbot-vision --desired-left "$SHARE/sbs_desired_left.png" --desired-right "$SHARE/sbs_desired_right.png" \
  --stereo "$cap2" $sbs --frames 10 --json >sbs.jsonl 2>sbs.err
echo "$?" >sbs.exit
echo "side by side: exit $(cat sbs.exit)"
cat sbs.err
tail -1 sbs.jsonl

# Busy: the left camera streams for another reader.
diffbot-vision $desired --left "$cap0" --right "$cap1" --frames 0 >/dev/null 2>busy_holder.err &
holder=$!
i=0
while ! grep -q "time stamps" busy_holder.err 2>/dev/null; do
  i=$((i + 1)); [ "$i" -gt 100 ] && break; sleep 0.1
done
run_err() {  # run_err NAME ARGS...: one line on stderr and the exit status
  name=$1
  shift
  diffbot-vision $desired "$@" --frames 1 >/dev/null 2>"err_$name.txt"
  echo "$?" >"err_$name.exit"
  echo "$name: exit $(cat "err_$name.exit"): $(cat "err_$name.txt")"
}
run_err busy --left "$cap0" --right "$cap1"
kill -TERM "$holder"
wait "$holder"
run_err missing --left /dev/video9 --right "$cap1"
run_err output --left "$out0" --right "$cap1"
run_err mjpeg --left "$cap0" --right "$cap1" --format mjpeg
run_err size --left "$cap0" --right "$cap1" --width 800 --height 600

kill -TERM "$feed" "$feed_sbs"
wait "$feed"
wait "$feed_sbs"
cat feed.log feed_sbs.log

# Live calibration capture: a rendered chessboard pair on the two cameras, diffbot-calibrate keeping the
# pairs that show the board (capture only; the pairs go to /tmp, only their listing comes back).
diffbot-v4l2-feed --output "$out0" --output "$out1" --vivid-loop "$cap0" --vivid-loop "$cap1" \
  --left "$SHARE/left_000.png" --right "$SHARE/right_000.png" >feed_cb.log 2>&1 &
feed_cb=$!
wait_feed feed_cb.log 2 || status=1
diffbot-calibrate --left "$cap0" --right "$cap1" --capture-count 3 --capture-interval 0.1 --save-dir /tmp/cb \
  >calib_live.out 2>calib_live.err
echo "$?" >calib_live.exit
echo "live calibration capture: exit $(cat calib_live.exit)"
cat calib_live.err
ls /tmp/cb >calib_live.files 2>/dev/null
diffbot-calibrate --stereo /dev/video9 --save-dir /tmp/cb9 >/dev/null 2>err_calib_missing.txt
echo "$?" >err_calib_missing.exit
kill -TERM "$feed_cb"
wait "$feed_cb"
echo "$cap0 $cap1 $cap2 $out0" >nodes.txt
exit "$status"
