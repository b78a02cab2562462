#!/usr/bin/python3
"""Host-side checks of the robot VM run (robot_vm_test.sh): reads the decoded bus log (diffbot-candecode
--json), the processes' logs and the guest's notes from the run directory, prints a summary and the fault
excerpt, and exits 1 with one line per failed check.

Simulated time on the bus is counted in SimTruthPose frames (the driver emulator sends one every 10 ms of
simulated time, in lock-step as in real time): a frame's time is that of the SimTruthPose before it.
"""
import argparse
import json
import math
import re
import sys

FAULT_REFERENCE_TIMEOUT = 1 << 0
FAULT_SATURATION = 1 << 5
FAULT_SEQUENCE = 1 << 11
STATES = {0: "boot", 1: "idle", 2: "running", 3: "fault", 4: "estop"}

failures = []


def fail(text):
    failures.append(text)
    print(f"FAILED: {text}")


def ok(text):
    print(f"ok: {text}")


def load_frames(path, vesc_ids=None):
    frames = []
    with open(path) as f:
        for line in f:
            if line.strip():
                frames.append(json.loads(line))
    if vesc_ids:
        vesc_frames(frames, vesc_ids[0], vesc_ids[1], 1.0, 62.55, 24.0)
    # The controller's other frames of a tick (heartbeat, telemetry) follow its motor command and may reach the
    # log after the next SimTruthPose: they take the time of the tick's motor command.
    step = -1
    tick_t = 0.0
    for fr in frames:
        if fr.get("message") == "SimTruthPose":
            step += 1
        fr["t"] = max(step, 0) * 0.01
        if fr.get("message") == "MotorCommand":
            tick_t = fr["t"]
        elif (fr.get("message") or "").startswith(("Heartbeat", "Telemetry")):
            fr["t"] = tick_t
    return frames


def raw(fr):
    return f"({fr['time']}) {fr['interface']} {fr['id']:0{8 if fr.get('extended') else 3}X}#{fr['data']}"


def vesc_frames(frames, right_id, left_id, pole_pairs, gear_ratio, vin):
    """Gives the VESC frames (29-bit; vesc.dbc names them, diffbot.dbc does not) the roles of the native ones,
    so that the checks read them alike: SET_DUTY/SET_CURRENT as MotorCommand (one wheel per frame,
    SET_CURRENT = disabled), STATUS as MotorFeedbackRight/Left. Decodes the payload here, whatever the
    decoder named it (kept as dbc_message). Returns the number of VESC frames."""
    n = 0
    rpm_to_wheel = 2 * math.pi / (60 * pole_pairs * gear_ratio)
    for fr in frames:
        if not fr.get("extended"):
            continue
        packet, ctrl = (fr["id"] >> 8) & 0xFF, fr["id"] & 0xFF
        if ctrl not in (right_id, left_id) or fr["id"] > 0xFFFF:
            continue
        data = bytes.fromhex(fr["data"])
        right = ctrl == right_id
        fr["vesc"] = ctrl
        fr["dbc_message"] = fr.get("message")
        if packet == 0 and len(data) >= 4:  # SET_DUTY, duty x 1e5
            u = int.from_bytes(data[:4], "big", signed=True) * 1e-5 * vin
            fr["message"], fr["signals"] = "MotorCommand", {"u1": u if right else 0.0, "u2": 0.0 if right else u, "enable": 1}
        elif packet == 1 and len(data) >= 4:  # SET_CURRENT, mA; 0 releases the motor
            current = int.from_bytes(data[:4], "big", signed=True)
            fr["message"], fr["signals"] = "MotorCommand", {"u1": 0.0, "u2": 0.0, "enable": 0 if current == 0 else 1}
        elif packet == 9 and len(data) >= 8:  # STATUS: ERPM, current x 10, duty x 1000
            erpm = int.from_bytes(data[:4], "big", signed=True)
            fr["message"] = "MotorFeedbackRight" if right else "MotorFeedbackLeft"
            fr["signals"] = {"wheel_speed": erpm * rpm_to_wheel,
                             "current": int.from_bytes(data[4:6], "big", signed=True) / 10}
        elif packet == 27 and len(data) >= 6:  # STATUS_5: tachometer, V_in x 10
            fr["message"] = "VescStatus5"
            fr["signals"] = {"tachometer": int.from_bytes(data[:4], "big", signed=True),
                             "vin": int.from_bytes(data[4:6], "big", signed=True) / 10}
        else:
            continue
        n += 1
    return n


def describe(fr):
    s = fr["signals"]
    m = fr["message"]
    if m == "Reference":
        return f"v_r={s['v_r']:+.3f} m/s omega_r={s['omega_r']:+.3f} rad/s"
    if m == "MotorCommand":
        return f"u1={s['u1']:+.3f} V u2={s['u2']:+.3f} V enable={int(s['enable'])}"
    if m == "Heartbeat":
        return f"state={STATES.get(int(s['state']), '?')} faults=0x{int(s['faults']):04X} invalid_frames={int(s['invalid_frames'])}"
    if m.startswith("MotorFeedback"):
        return f"wheel_speed={s['wheel_speed']:+.3f} rad/s current={s['current']:+.4f} A"
    if m == "SimTruthPose":
        return f"x={s['x']:.3f} y={s['y']:.3f} theta={s['theta']:+.4f}"
    return ""


def check_cycle(frames, deadline_ms):
    """The cycle statistics the firmware reports while the robot runs: every window's feedback ages within
    the SYNC deadline at the median, and at most 10 % late ticks in any window."""
    state = None
    windows = []
    for fr in frames:
        if fr["message"] == "Heartbeat":
            state = STATES.get(int(fr["signals"]["state"]))
        elif fr["message"] == "TelemetryCycle" and state == "running" and fr["signals"]["age_max"] > 0:
            # Every heartbeat repeats the last closed window: count each window once.
            w = {k: fr["signals"][k] for k in ("age_min", "age_median", "age_max", "late")}
            if not windows or w != windows[-1]:
                windows.append(w)
    if len(windows) < 5:
        fail(f"only {len(windows)} TelemetryCycle windows while running")
        return
    lo = min(w["age_min"] for w in windows)
    med = sorted(w["age_median"] for w in windows)[len(windows) // 2]
    hi = max(w["age_max"] for w in windows)
    late = sum(int(w["late"]) for w in windows)
    worst = max(int(w["late"]) for w in windows)
    text = (f"SYNC cycle over {len(windows)} windows of 100 ticks: feedback age min {lo:.2f} ms, median of the "
            f"medians {med:.2f} ms, max {hi:.2f} ms; late ticks {late} in all, at most {worst} in a window")
    # The youngest age may round to 0.00 ms: on a fast host the task runs within 10 us of the second
    # feedback frame. What must hold is that ages are measured at all and sit within the deadline.
    if hi <= 0.0 or not lo <= med <= hi or med > deadline_ms or worst > 10:
        fail(f"{text} (wanted ages measured, a median age of at most {deadline_ms:.1f} ms and at most 10 late "
             f"ticks per window)")
    else:
        ok(text)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", required=True, help="directory the guest's files came back to")
    ap.add_argument("--decoded", required=True, help="diffbot-candecode --json output of bus.log")
    ap.add_argument("--replay-decoded", help="diffbot-candecode --json output of replay.log")
    ap.add_argument("--goal", default="3.8,-0.8")
    ap.add_argument("--goal-tolerance", type=float, default=0.05)
    ap.add_argument("--reference-timeout", type=float, default=0.25)
    ap.add_argument("--period", type=float, default=0.01)
    ap.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep")
    ap.add_argument("--scale", type=float, default=1.0, help="realtime: the processes' --time-scale")
    ap.add_argument("--heartbeat-jitter", type=float, default=0.01,
                    help="how far a heartbeat interval may stray from 100 ms [s]")
    ap.add_argument("--vesc", metavar="RIGHT_ID,LEFT_ID", default="",
                    help="the drives are two VESCs with these controller ids (pole pairs 1, gear 62.55, 24 V)")
    ap.add_argument("--expect-sync", type=float, default=0.0, metavar="DEADLINE_MS",
                    help="the SYNC cycle with this deadline: check the TelemetryCycle windows while running")
    args = ap.parse_args()
    run = args.run
    vesc_ids = tuple(int(v) for v in args.vesc.split(",")) if args.vesc else None
    frames = load_frames(args.decoded, vesc_ids)
    gx, gy = (float(v) for v in args.goal.split(","))
    by = {}
    for fr in frames:
        by.setdefault(fr["message"], []).append(fr)
    counts = {k: len(v) for k, v in sorted(by.items(), key=lambda kv: str(kv[0]))}
    span = frames[-1]["t"] if frames else 0.0
    print(f"bus log: {len(frames)} frames over {span:.2f} s of simulated time: {counts}")

    # --- every frame known, CRC intact, counters in sequence ------------------------------------------------
    unknown = [fr for fr in frames if fr["message"] is None]
    bad_crc = [fr for fr in frames if fr.get("crc_ok") is False]
    if unknown:
        fail(f"{len(unknown)} frames of no DBC message, first: {raw(unknown[0])}")
    if bad_crc:
        fail(f"{len(bad_crc)} frames with a bad CRC, first: {raw(bad_crc[0])}")
    bad_seq = [fr for fr in frames if fr.get("e2e") not in (None, "initial", "ok")]
    # The restarted vision process starts its alive counter afresh: one step on the Reference stream is
    # the injected fault's own doing.
    injected_seq = [fr for fr in bad_seq if fr["message"] == "Reference"][:1]
    bad_seq = [fr for fr in bad_seq if fr not in injected_seq]
    if bad_seq:
        fail(f"{len(bad_seq)} frames out of counter sequence, first: {raw(bad_seq[0])} ({bad_seq[0]['e2e']})")
    if not unknown and not bad_crc and not bad_seq:
        ok(f"every frame is a DBC message with a good CRC and its counter in sequence "
           f"({len(injected_seq)} counter restart on Reference, the restarted vision process)")

    # --- heartbeat at 10 Hz +- 10 % --------------------------------------------------------------------------
    # In lock-step a tick is exactly one period of simulated time and the controller sends one motor command
    # per tick: a heartbeat's time is its tick's. In real time it is the wall clock times the time scale.
    hb = by.get("Heartbeat", [])
    if args.mode == "lockstep":
        ticks = 0
        for fr in frames:
            if fr["message"] == "MotorCommand":
                ticks += 1
            elif fr["message"] == "Heartbeat":
                fr["tick_t"] = (ticks - 1) * args.period
    else:
        for fr in hb:
            fr["tick_t"] = float(fr["time"]) * args.scale
    if len(hb) < 20:
        fail(f"only {len(hb)} heartbeats")
    else:
        gaps = [b["tick_t"] - a["tick_t"] for a, b in zip(hb, hb[1:])]
        rate = (len(hb) - 1) / (hb[-1]["tick_t"] - hb[0]["tick_t"])
        jitter = args.heartbeat_jitter
        outside = [g for g in gaps if not 0.1 - jitter - 1e-9 <= g <= 0.1 + jitter + 1e-9]
        text = (f"heartbeat {len(hb)} frames, {rate:.3f} Hz over {hb[-1]['tick_t'] - hb[0]['tick_t']:.2f} s, intervals "
                f"{min(gaps) * 1000:.0f}..{max(gaps) * 1000:.0f} ms")
        if abs(rate - 10.0) > 1.0 or outside:
            fail(f"{text}; {len(outside)} intervals outside {100 - jitter * 1000:.0f}..{100 + jitter * 1000:.0f} ms")
        else:
            ok(text)

    # --- the SYNC cycle: TelemetryCycle, one window of 100 ticks per second -----------------------------------
    if args.expect_sync > 0.0:
        check_cycle(frames, args.expect_sync)

    # --- the injected fault: last reference, brake, heartbeat with the fault bit -----------------------------
    refs = by.get("Reference", [])
    events = open(f"{run}/events.log").read()
    fw_log = open(f"{run}/fw.log").read()
    running = [h for h in hb if int(h["signals"]["state"]) == 2]
    t_running = running[0]["t"] if running else None
    gap = None
    for a, b in zip(refs, refs[1:]):
        if t_running is not None and a["t"] > t_running and b["t"] - a["t"] > args.reference_timeout:
            gap = (a, b)
            break
    window = None
    if gap is None:
        fail("no gap in the Reference stream: the vision process was not killed, or not noticed")
    else:
        last_ref, first_new = gap
        t_kill = last_ref["t"]
        faulted = [h for h in hb if h["t"] > t_kill and int(h["signals"]["state"]) == 3]
        if not faulted:
            fail("no heartbeat in state fault after the reference stream stopped")
        else:
            h = faulted[0]
            faults = int(h["signals"]["faults"])
            delay = h["t"] - t_kill
            limit = args.reference_timeout + args.period + 0.1 + 1e-9
            text = (f"heartbeat {describe(h)} {delay * 1000:.0f} ms after the last reference "
                    f"(timeout {args.reference_timeout * 1000:.0f} ms + one tick + one heartbeat period)")
            if not faults & FAULT_REFERENCE_TIMEOUT or delay > limit:
                fail(text)
            else:
                ok(text)
        m = re.search(r"state running -> fault, latched reference-timeout \(0x0001\), reference age ([0-9.]+) ms", fw_log)
        if not m:
            fail("diffbot-fw did not log 'running -> fault' with the reference timeout alone")
        else:
            age = float(m.group(1)) / 1000
            # In the SYNC cycle a tick computes when its feedback is in, up to the deadline after its release,
            # so two ticks can be a period plus that much apart.
            wait = args.expect_sync / 1000
            text = (f"diffbot-fw braked at reference age {age * 1000:.1f} ms (timeout {args.reference_timeout * 1000:.0f} ms, "
                    f"one tick {args.period * 1000:.0f} ms" + (f", SYNC deadline {wait * 1000:.0f} ms)" if wait else ")"))
            if not args.reference_timeout < age <= args.reference_timeout + args.period + wait + 1e-9:
                fail(text)
            else:
                ok(text)
        # Active brake: the commands stay enabled and the robot comes to rest before the new vision process.
        t_brake = t_kill + args.reference_timeout
        cmds = [c for c in by.get("MotorCommand", []) if t_brake <= c["t"] < first_new["t"]]
        truth = [p for p in by.get("SimTruthPose", []) if t_brake <= p["t"] < first_new["t"]]
        if not cmds or not truth:
            fail("no motor commands or true poses between the brake and the new reference")
        else:
            enabled = all(int(c["signals"]["enable"]) == 1 for c in cmds)
            if len(truth) >= 2:
                a, b = truth[-2], truth[-1]
                speed = math.hypot(b["signals"]["x"] - a["signals"]["x"], b["signals"]["y"] - a["signals"]["y"]) / max(b["t"] - a["t"], 1e-9)
            else:
                speed = float("nan")
            fb = [f for f in by.get("MotorFeedbackRight", []) + by.get("MotorFeedbackLeft", []) if t_brake <= f["t"] < first_new["t"]]
            last_fb = sorted(fb, key=lambda f: f["line"])[-2:]
            wheel = max(abs(f["signals"]["wheel_speed"]) for f in last_fb) if last_fb else float("nan")
            text = (f"active brake: {len(cmds)} motor commands over {first_new['t'] - t_brake:.2f} s all enabled: {enabled}; "
                    f"robot speed {speed * 100:.2f} cm/s and wheel speed {wheel:.3f} rad/s before the new reference")
            if not enabled or not speed < 0.01 or not wheel < 0.1:
                fail(text)
            else:
                ok(text)
        resumed = [h for h in hb if h["t"] > first_new["t"] and int(h["signals"]["state"]) == 2]
        window = (t_kill, resumed[0]["t"] if resumed else float("inf"))
        # The excerpt for the report: last references, commands around the brake, the fault heartbeat.
        print("--- fault excerpt (candump -L lines with their decoded values; t = simulated time) ---")
        pick = [fr for fr in refs if t_kill - 0.1 <= fr["t"] <= t_kill]
        pick += [c for c in by.get("MotorCommand", []) if t_brake - 0.02 <= c["t"] <= t_brake + 0.05]
        pick += faulted[:1]
        pick += [c for c in by.get("MotorCommand", []) if abs(c["t"] - (first_new["t"] - 0.01)) < 0.005]
        pick += [first_new]
        for fr in sorted(pick, key=lambda f: f["line"]):
            print(f"  t={fr['t']:7.2f}  {raw(fr)}  {fr['message']:<13} {describe(fr)}")
        print("--- end of excerpt ---")

    # --- no fault other than those injected ------------------------------------------------------------------
    # VESCs have no counter: the link counts a status gap of over 2.5 status periods as a sequence error
    # (informational bit). The emulator process skips the status releases it was scheduled too late for and
    # says how many in its timing line; only then may the bit appear outside the injected window.
    skipped = 0
    if vesc_ids:
        m = re.search(r"diffbot-drive-emu: timing: releases \d+, missed (\d+)", open(f"{run}/drive.log").read())
        skipped = int(m.group(1)) if m else 0
    stray = []
    for h in hb:
        st = int(h["signals"]["state"])
        faults = int(h["signals"]["faults"]) & ~FAULT_SATURATION
        inside = window is not None and window[0] <= h["t"] < window[1]
        allowed = FAULT_REFERENCE_TIMEOUT | FAULT_SEQUENCE if inside else 0
        if skipped > 0:
            allowed |= FAULT_SEQUENCE
        if st in (0, 4) or (st == 3 and not inside) or faults & ~allowed:
            stray.append(h)
    if stray:
        fail(f"{len(stray)} heartbeats with an unexpected state or fault, first: t={stray[0]['t']:.2f} {describe(stray[0])}")
    else:
        sat = sum(1 for h in hb if int(h["signals"]["faults"]) & FAULT_SATURATION)
        gap = sum(1 for h in hb if int(h["signals"]["faults"]) & FAULT_SEQUENCE and not (window and window[0] <= h["t"] < window[1]))
        extra = (f"; {gap} heartbeats carry the sequence bit of a status gap: the VESC emulator skipped {skipped} "
                 f"status releases it was scheduled too late for") if skipped else ""
        ok(f"no fault but the injected reference timeout (and the restarted stream's counter step) in {len(hb)} heartbeats; "
           f"{sat} heartbeats on a saturated tick{extra}")

    # --- VESC drives: both stream their status, and both were released at the end ---------------------------
    if vesc_ids:
        for ctrl, name in zip(vesc_ids, ("right", "left")):
            st = [f for f in frames if f.get("vesc") == ctrl and f["message"].startswith("MotorFeedback")]
            st5 = [f for f in frames if f.get("vesc") == ctrl and f["message"] == "VescStatus5"]
            cmds = [f for f in frames if f.get("vesc") == ctrl and f["message"] == "MotorCommand"]
            vin = sorted({f["signals"]["vin"] for f in st5})
            rate = len(st) / max(span, 1e-9)
            text = (f"VESC {ctrl} ({name}): {len(st)} STATUS and {len(st5)} STATUS_5 frames ({rate:.0f} per simulated s), "
                    f"V_in {vin[:3]}, {len(cmds)} commands, the last {describe(cmds[-1]) if cmds else 'none'}")
            if not st or not st5 or vin != [24.0] or not cmds or int(cmds[-1]["signals"]["enable"]) != 0:
                fail(text)
            else:
                ok(text)

    # --- the goal ------------------------------------------------------------------------------------------
    truth = by.get("SimTruthPose", [])
    if not truth:
        fail("no SimTruthPose frames")
    else:
        s = truth[-1]["signals"]
        err = math.hypot(s["x"] - gx, s["y"] - gy)
        text = f"final true pose x={s['x']:.3f} y={s['y']:.3f} theta={s['theta']:+.4f} at t={truth[-1]['t']:.2f} s: goal error {err * 1000:.1f} mm"
        if err > args.goal_tolerance:
            fail(f"{text} > {args.goal_tolerance * 1000:.0f} mm")
        else:
            ok(text)

    # --- diffbot-fw stopped cleanly: exit 0 after 0 V, disabled ------------------------------------------------
    fw_exit = open(f"{run}/fw.exit").read().strip()
    cmds = by.get("MotorCommand", [])
    last = cmds[-1]["signals"] if cmds else None
    text = f"diffbot-fw exit status {fw_exit} on SIGTERM, last motor command: {describe(cmds[-1]) if cmds else 'none'}"
    if fw_exit != "0" or last is None or last["u1"] != 0 or last["u2"] != 0 or int(last["enable"]) != 0:
        fail(text)
    else:
        ok(text)
    for name in ("drive", "vision"):
        code = open(f"{run}/{name}.exit").read().strip()
        if code != "0":
            fail(f"{name} process exit status {code} on SIGTERM")

    # --- open errors ------------------------------------------------------------------------------------------
    expect = {
        "missing-interface": "no such CAN interface 'can9'",
        "interface-down": "CAN interface 'vcandown' is down",
        "permission-denied": "permission denied opening CAN interface 'vcan0'",
    }
    lines = [l for l in open(f"{run}/errors.log").read().splitlines() if l.strip()]
    bad = []
    for l in lines:
        case, prog = l.split()[0], l.split()[1]
        if "exit=2 lines=1 " not in l or expect[case] not in l or f"stderr={prog}: " not in l:
            bad.append(l)
    if len(lines) != 9 or bad:
        fail(f"open errors: {len(lines)} cases, {len(bad)} wrong: {bad[:2]}")
    else:
        ok("missing interface, interface down, permission denied: one line naming the interface and exit 2, for each of the 3 processes")

    # --- replay ---------------------------------------------------------------------------------------------
    if args.replay_decoded:
        replay = load_frames(args.replay_decoded, vesc_ids)
        a = [(f["id"], f["data"]) for f in frames]
        b = [(f["id"], f["data"]) for f in replay]
        cp = open(f"{run}/canplayer.exit").read().strip()
        text = f"canplayer replayed {len(b)} of {len(a)} frames onto vcan1 (exit {cp})"
        if a != b or cp != "0":
            first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
            fail(f"{text}; first difference at frame {first + 1}")
        else:
            ok(f"{text}: identifiers and data identical, decoded again by diffbot-candecode")

    print(f"{len(failures)} check(s) failed" if failures else "all robot checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
