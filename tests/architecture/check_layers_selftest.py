#!/usr/bin/env python3
"""Proves that check_layers.py can fail: runs it on a copy of the repository with one kind of fault added.

  check_layers_selftest.py forbidden   a firmware -> sim and a host_tools -> sim include are reported
  check_layers_selftest.py shipped     a shipped program (diffbot-vision, diffbot-canframe) including sim is reported
  check_layers_selftest.py sim_stack   each back-edge the simulator's folders once had is reported again
  check_layers_selftest.py unresolved  a quoted include that names no file is reported
  check_layers_selftest.py unplaced    a source file under no component's path is reported
  check_layers_selftest.py malformed   broken rule blocks and bad usage exit 2

The faults are judged against a run on the unchanged copy, so the cases hold whatever the tree itself
reports. Exit 0 when the checker behaved, 1 otherwise.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
CHECKER = HERE / "check_layers.py"
SOURCE_ROOT = HERE.parent.parent

sys.path.insert(0, str(HERE))
import check_layers  # noqa: E402  (the file list the checker itself would scan)


def run(root: Path, *args: str) -> tuple[int, list[str], str]:
    p = subprocess.run([sys.executable, str(CHECKER), "--root", str(root), *args], capture_output=True,
                       text=True)
    return p.returncode, p.stdout.splitlines(), p.stderr


def copy_tree(dest: Path) -> None:
    for f in check_layers.list_files(SOURCE_ROOT):
        target = dest / f
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(SOURCE_ROOT / f, target)


def append_line(root: Path, rel: str, text: str) -> int:
    """Appends a line to a copied file; returns its line number."""
    path = root / rel
    lines = path.read_text(encoding="utf-8").splitlines()
    path.write_text("\n".join(lines + [text]) + "\n", encoding="utf-8")
    return len(lines) + 1


class Failure(Exception):
    pass


def expect_new_lines(root: Path, baseline: list[str], expected: list[str]) -> None:
    status, out, err = run(root)
    new = [line for line in out if line not in baseline]
    if status != 1 or sorted(new) != sorted(expected):
        raise Failure(f"expected exit 1 with\n  " + "\n  ".join(expected) + f"\ngot exit {status} with new "
                      f"lines\n  " + "\n  ".join(new) + (f"\nstderr: {err}" if err else ""))


def case_forbidden(root: Path, baseline: list[str]) -> None:
    task = "firmware/app/include/diffbot/app/control_task.hpp"
    tool = "host_tools/vision/include/diffbot/vision/stereo_pipeline.hpp"
    n_task = append_line(root, task, '#include "scenario/scenario.hpp"')
    n_tool = append_line(root, tool, '#include "camera/stereo_camera.hpp"')
    expect_new_lines(root, baseline, [
        f"{task}:{n_task}: app may not include sim/scenario/scenario.hpp (sim-scenario)",
        f"{tool}:{n_tool}: host-tools may not include sim/camera/stereo_camera.hpp (sim-camera)",
    ])


def case_shipped(root: Path, baseline: list[str]) -> None:
    vision = "host_tools/vision/app/vision_main.cpp"
    canframe = "host_tools/canbench/canframe_main.cpp"
    n_vision = append_line(root, vision, '#include "camera/camera_bridge.hpp"')
    n_canframe = append_line(root, canframe, '#include "scenario/scenario.hpp"')
    expect_new_lines(root, baseline, [
        f"{vision}:{n_vision}: programs may not include sim/camera/camera_bridge.hpp (sim-camera)",
        f"{canframe}:{n_canframe}: programs may not include sim/scenario/scenario.hpp (sim-scenario)",
    ])


def case_sim_stack(root: Path, baseline: list[str]) -> None:
    # nodes -> runner, bus -> runner, scenario -> runner, scenario -> nodes, plant -> scenario: the stack is
    # plant, camera, bus, then scenario, then nodes, then runner (docs/architecture.md).
    edges = [
        ("sim/nodes/drive_emulator.hpp", "runner/robot_loop.hpp", "sim-nodes", "sim/runner/robot_loop.hpp",
         "sim-runner"),
        ("sim/bus/local_time_port.hpp", "runner/tick_record.hpp", "sim-bus", "sim/runner/tick_record.hpp",
         "sim-runner"),
        ("sim/scenario/odometry_settings.hpp", "runner/node_configs.hpp", "sim-scenario",
         "sim/runner/node_configs.hpp", "sim-runner"),
        ("sim/scenario/target_placement.hpp", "nodes/bench_node.hpp", "sim-scenario", "sim/nodes/bench_node.hpp",
         "sim-nodes"),
        ("sim/plant/plant.hpp", "scenario/scenario.hpp", "sim-plant", "sim/scenario/scenario.hpp", "sim-scenario"),
    ]
    expected = []
    for includer, name, src, target, dst in edges:
        n = append_line(root, includer, f'#include "{name}"')
        expected.append(f"{includer}:{n}: {src} may not include {target} ({dst})")
    expect_new_lines(root, baseline, expected)


def case_unresolved(root: Path, baseline: list[str]) -> None:
    header = "firmware/core/include/diffbot/core/types.hpp"
    n = append_line(root, header, '#include "diffbot/core/no_such_header.hpp"')
    expect_new_lines(root, baseline, [
        f'{header}:{n}: cannot resolve "diffbot/core/no_such_header.hpp" (not next to the file nor under an '
        f"include root)",
    ])


def case_unplaced(root: Path, baseline: list[str]) -> None:
    (root / "misc").mkdir()
    (root / "misc" / "orphan.cpp").write_text('#include "diffbot/hal/can.hpp"\n', encoding="utf-8")
    expect_new_lines(root, baseline, ["misc/orphan.cpp: belongs to no component of the layers rule"])


MALFORMED_RULES = {
    "no layers block": "# nothing here\n",
    "two layers blocks": "```layers\na: x\na ->\n```\n```layers\nb: y\nb ->\n```\n",
    "an unknown component": "```layers\na: x\na -> b\n```\n",
    "a component without '->' line": "```layers\na: x\nb: y\na -> b\n```\n",
    "a line that is neither form": "```layers\na: x\na ->\nwhat is this\n```\n",
    "a cycle": "```layers\na: x\nb: y\nc: z\na -> b\nb -> c\nc -> a\n```\n",
    "a path leaving the repository": "```layers\na: ../x\na ->\n```\n",
}


def case_malformed(root: Path, baseline: list[str]) -> None:
    del baseline
    rule = root / "rule.md"
    for what, text in MALFORMED_RULES.items():
        rule.write_text(text, encoding="utf-8")
        status, out, err = run(root, "--rule", str(rule))
        if status != 2 or not err.strip():
            raise Failure(f"a rule with {what}: expected exit 2 and a message, got {status}: {out} {err}")
    for args in (["--no-such-option"], ["--rule", str(root / "missing.md")]):
        status, _, _ = run(root, *args)
        if status != 2:
            raise Failure(f"{' '.join(args)}: expected exit 2, got {status}")
    status, _, _ = run(root / "no-such-dir")
    if status != 2:
        raise Failure(f"a missing --root: expected exit 2, got {status}")


CASES = {
    "forbidden": case_forbidden,
    "shipped": case_shipped,
    "sim_stack": case_sim_stack,
    "unresolved": case_unresolved,
    "unplaced": case_unplaced,
    "malformed": case_malformed,
}


def main(argv: list[str]) -> int:
    if len(argv) != 1 or argv[0] not in CASES:
        print(f"usage: {Path(__file__).name} {{{','.join(CASES)}}}", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="diffbot_layers_") as tmp:
        root = Path(tmp) / "tree"
        copy_tree(root)
        status, baseline, err = run(root)
        if status not in (0, 1):
            print(f"the checker failed on the unchanged copy (exit {status}): {err}", file=sys.stderr)
            return 1
        try:
            CASES[argv[0]](root, baseline)
        except Failure as e:
            print(f"{argv[0]}: {e}", file=sys.stderr)
            return 1
    print(f"{argv[0]}: the checker rejected the fault as expected")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
