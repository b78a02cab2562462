#!/usr/bin/env bash
# Host side of the V4L2 VM test: Debian's kernel with its vivid virtual video driver (three instances of one
# HDMI capture and one HDMI output, looped back), diffbot-v4l2-feed writing a rendered pair into the outputs
# and diffbot-vision capturing it through V4L2 (guest_vivid.sh), its references on vcan0. check_vivid_run.py
# then checks what came back: pairs, formats, driver time stamps, the pose against the same pair rendered on
# the host, the Reference frames, and the clean errors. Exit 77 (skipped) when the VM cannot be set up here (no kernel package, no QEMU).
# Usage: vivid_vm_test.sh BIN_DIR [run_vm_test.sh options...]   (BIN_DIR holds diffbot-vision, diffbot-v4l2-feed,
# diffbot-calibrate, and diffbot-vision-sim and diffbot-render-chessboards for the pairs rendered on the host)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
[ $# -ge 1 ] && [ -x "$1/diffbot-vision" ] && [ -x "$1/diffbot-v4l2-feed" ] &&
  [ -x "$1/diffbot-calibrate" ] && [ -x "$1/diffbot-vision-sim" ] && [ -x "$1/diffbot-render-chessboards" ] ||
  { echo "usage: vivid_vm_test.sh BIN_DIR [harness options]" >&2; exit 2; }
bin="$1"
shift
tmp="$(mktemp -d "${TMPDIR:-/tmp}/diffbot-vivid-vm.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
out="$tmp/vm"

# Per instance: node_types 0x101 = video capture + video output; one input of type 3 (HDMI), one output of
# type 1 (HDMI); no crop, compose or scaler, so the capture size is the HDMI timings' size.
params="n_devs=3 node_types=0x101,0x101,0x101 num_inputs=1,1,1 input_types=0x3,0x3,0x3"
params+=" num_outputs=1,1,1 output_types=0x1,0x1,0x1 ccs_cap_mode=0,0,0 ccs_out_mode=0,0,0"

# A chessboard pair of the rendered distorted rig for the live calibration capture.
cb="$tmp/chessboard"
"$bin/diffbot-render-chessboards" --dir "$cb" --count 1 --noise 0 >/dev/null
# The desired pairs the shipped node is given (as a user records them at the goal): the two cameras' rig and
# the side-by-side camera's half-width eyes.
"$bin/diffbot-vision-sim" --desired-render 3.8,-0.8,0 --render 3.8,-0.8,0 --save-dir "$tmp/desired" >/dev/null
"$bin/diffbot-vision-sim" --desired-render 3.8,-0.8,0 --render 3.8,-0.8,0 --width 320 --focal 200 --cx 160 \
  --save-dir "$tmp/desired_sbs" >/dev/null
start=$(date +%s)
status=0
"$here/run_vm_test.sh" --script "$here/guest_vivid.sh" --bin "$bin/diffbot-vision" --bin "$bin/diffbot-v4l2-feed" \
  --bin "$bin/diffbot-calibrate" --file "$cb/left_000.png" --file "$cb/right_000.png" \
  --file "$tmp/desired/desired_left.png" --file "$tmp/desired/desired_right.png" \
  --file "$tmp/desired_sbs/desired_left.png=/opt/diffbot/share/sbs_desired_left.png" \
  --file "$tmp/desired_sbs/desired_right.png=/opt/diffbot/share/sbs_desired_right.png" \
  --module "vivid:$params" --out "$out" "$@" || status=$?
if [ "$status" -eq 3 ]; then
  echo "vivid_vm_test: SKIPPED: the VM could not be set up here (see the run_vm_test line above)" >&2
  exit 77
fi
[ -f "$out/devices.txt" ] && sed 's/^/guest device: /' "$out/devices.txt"
for f in pair sbs calib_live; do [ -f "$out/$f.err" ] && sed "s/^/guest $f: /" "$out/$f.err"; done
[ "$status" -eq 0 ] || { echo "vivid_vm_test: VM run failed with status $status" >&2; exit 1; }
echo "vivid_vm_test: VM run took $(($(date +%s) - start)) s"

# The reference: the same pair rendered on the host, straight into the pipeline (no V4L2, no YUYV).
"$bin/diffbot-vision-sim" --desired-render 3.8,-0.8,0 --render 1.8,-0.4,0 --noise 0 --json >"$out/host_pair.json"
"$bin/diffbot-vision-sim" --desired-render 3.8,-0.8,0 --render 1.8,-0.4,0 --noise 0 --json \
  --width 320 --focal 200 --cx 160 >"$out/host_sbs.json"
python3 "$here/check_vivid_run.py" "$out"
