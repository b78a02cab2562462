#!/usr/bin/env python3
"""Checks the files guest_vivid.sh brought back from the VM (vivid_vm_test.sh): diffbot-vision's JSON
reports on the two looped-back cameras and on the side-by-side one, and its clean errors."""
import json
import sys
from pathlib import Path

failures = []


def check(ok, what):
    print(("ok: " if ok else "FAILED: ") + what)
    if not ok:
        failures.append(what)


def read_run(out, name, host_ref, frames, devices):
    status = int((out / f"{name}.exit").read_text().strip())
    check(status == 0, f"{name}: diffbot-vision exit 0 (got {status})")
    lines = [json.loads(l) for l in (out / f"{name}.jsonl").read_text().splitlines() if l.strip()]
    if not lines or "capture" not in lines[-1]:
        check(False, f"{name}: a capture summary as the last line")
        return []
    cap, reports = lines[-1]["capture"], lines[:-1]
    check(len(reports) == frames and cap["pairs"] == frames,
          f"{name}: {frames} pairs through the pipeline (reports {len(reports)}, pairs {cap['pairs']})")
    check(len(cap["devices"]) == devices, f"{name}: {devices} device(s)")
    ref = json.loads(host_ref.read_text())
    for d in cap["devices"]:
        tag = f"{name} {d['path']}"
        # Both device kinds are 640x480: two eyes of 320 side by side on the stereo one.
        check(d["format"] == "yuyv" and d["width"] == 640 and d["height"] == 480,
              f"{tag}: negotiated yuyv {d['width']}x{d['height']}")
        check(d["timestamps"] == "monotonic", f"{tag}: driver time stamps {d['timestamps']}")
        check(d["not_increasing"] == 0, f"{tag}: time stamps strictly increasing")
        check(d["corrupt"] == 0, f"{tag}: no corrupt frames")
        # vivid has an autogain control but neither auto exposure nor auto white balance.
        check("gain_automatic=off" in d["controls"] and "exposure_auto: no control" in d["controls"],
              f"{tag}: controls {d['controls']}")
        fps = d["fps"]
        period_ms = 1000.0 / fps if fps > 0 else 0
        check(fps > 0, f"{tag}: frame rate {fps:.2f}/s")
        # The span matches the sequence numbers: frames seen plus frames the driver dropped, one period each.
        # Single intervals are not checked against the period: vivid stamps a buffer when its thread fills
        # it, and that thread, late under TCG, catches up with frames 0.3 ms apart. No stall: every gap
        # under a second.
        check(d["max_interval_ms"] < 1000.0,
              f"{tag}: intervals {d['min_interval_ms']:.2f}..{d['max_interval_ms']:.2f} ms, none over 1 s")
        span_ms = (d["last_us"] - d["first_us"]) / 1000.0
        steps = d["frames"] - 1 + d["dropped"]
        check(steps > 0 and abs(span_ms / steps - period_ms) < 0.2 * period_ms,
              f"{tag}: {span_ms:.1f} ms over {steps} sequence steps ({d['frames']} frames, {d['dropped']} "
              f"dropped) ~ {period_ms:.2f} ms each")
    print(f"{name}: pairs {cap['pairs']}, unpaired {cap['unpaired']}, dropped {cap['dropped']}")
    ok = [r for r in reports if r["ok"]]
    check(len(ok) >= 0.9 * len(reports), f"{name}: {len(ok)} of {len(reports)} pairs with a pose")
    for r in ok:
        dx = abs(r["pose"]["x"] - ref["pose"]["x"])
        dy = abs(r["pose"]["y"] - ref["pose"]["y"])
        if dx > 0.03 or dy > 0.03:
            check(False, f"{name} frame {r['frame']}: pose {r['pose']} vs host {ref['pose']}")
            break
    else:
        if ok:
            check(True, f"{name}: every pose within 3 cm of the host's ({ref['pose']['x']:.3f}, "
                  f"{ref['pose']['y']:.3f}); first ({ok[0]['pose']['x']:.3f}, {ok[0]['pose']['y']:.3f})")
    times = [r["t"] for r in reports]
    check(all(b > a for a, b in zip(times, times[1:])), f"{name}: report times increase")
    return reports


def check_can(out, reports):
    """The pairs' references on vcan0, one Reference frame for each report that says it sent one."""
    frames = [l.split() for l in (out / "candump.log").read_text().splitlines() if l.strip()]
    sent = sum(1 for r in reports if r["sent"])
    ids = {f[2].split("#")[0] for f in frames}
    check(sent > 0 and len(frames) == sent and len(ids) == 1 and all(f[1] == "vcan0" for f in frames),
          f"pair: {len(frames)} CAN frames on vcan0 (ids {sorted(ids)}) for {sent} references sent")


def check_error(out, name, device, words):
    status = int((out / f"err_{name}.exit").read_text().strip())
    text = (out / f"err_{name}.txt").read_text(errors="replace").strip()
    lines = text.splitlines()
    check(status == 2 and len(lines) == 1 and device in text and all(w in text for w in words),
          f"error {name}: exit {status}, {text!r}")


def check_calibration_capture(out):
    """diffbot-calibrate on the looped-back chessboard pair: three pairs with the board, saved as PNGs."""
    status = int((out / "calib_live.exit").read_text().strip())
    err = (out / "calib_live.err").read_text(errors="replace")
    files = sorted((out / "calib_live.files").read_text().split())
    want = sorted([f"{side}_{k:03d}.png" for side in ("left", "right") for k in range(3)])
    check(status == 0 and "board found (3 of 3)" in err,
          f"calibrate: live capture exit {status}, {err.count('board found')} pairs with the board")
    check(files == want, f"calibrate: saved {files}")


def main():
    out = Path(sys.argv[1])
    cap0, cap1, cap2, out0 = (out / "nodes.txt").read_text().split()
    check_can(out, read_run(out, "pair", out / "host_pair.json", 30, 2))
    read_run(out, "sbs", out / "host_sbs.json", 10, 1)
    check_error(out, "missing", "/dev/video9", ["no such device"])
    check_error(out, "output", out0, ["not a video capture device"])
    check_error(out, "mjpeg", cap0, ["unsupported format", "MJPG"])
    check_error(out, "size", cap0, ["asked for YUYV 800x600", "gave YUYV 640x480"])
    check_error(out, "busy", cap0, ["busy"])
    check_calibration_capture(out)
    check_error(out, "calib_missing", "/dev/video9", ["no such device"])
    if failures:
        print(f"check_vivid_run: {len(failures)} check(s) failed", file=sys.stderr)
        sys.exit(1)
    print("check_vivid_run: all checks passed")


if __name__ == "__main__":
    main()
