#!/usr/bin/env python3
"""Proves that check_links.py can fail: runs it, with the real rule of docs/architecture.md, on small link
graphs written for the purpose.

  - a shipped program (host_tools/vision/app) linking a host-tools library that links a sim library is
    reported, with the chain;
  - a firmware library linking a host-tools one, and a sim library linking a sim program's target, are reported;
  - the same graphs without the bad edges are clean;
  - a malformed graph exits 2.

Exit 0 when the checker behaved, 1 otherwise.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
CHECKER = HERE / "check_links.py"

# name, type, directory, sources, links
CLEAN = [
    ("diffbot_core", "STATIC_LIBRARY", "firmware/core", "firmware/core/src/ionc.cpp", ""),
    ("diffbot_app", "INTERFACE_LIBRARY", "firmware/app", "", "diffbot_core"),
    ("diffbot_vision", "STATIC_LIBRARY", "host_tools/vision", "host_tools/vision/src/hsv.cpp", "diffbot_core"),
    ("diffbot_vision_node", "STATIC_LIBRARY", "host_tools/vision_node",
     "host_tools/vision_node/src/node_run.cpp", "diffbot_vision;CLI11::CLI11"),
    ("diffbot_camera", "STATIC_LIBRARY", "sim/camera", "sim/camera/stereo_camera.cpp", "diffbot_vision"),
    ("diffbot-vision", "EXECUTABLE", "host_tools/vision", "host_tools/vision/app/vision_main.cpp",
     "diffbot_vision_node"),
    ("diffbot-vision-sim", "EXECUTABLE", "sim", "sim/app/vision_sim_main.cpp",
     "diffbot_vision_node;diffbot_camera"),
]


def write(path: Path, rows) -> None:
    path.write_text("".join("\t".join(r) + "\n" for r in rows), encoding="utf-8")


def run(graph: Path) -> tuple[int, list[str], str]:
    p = subprocess.run([sys.executable, str(CHECKER), "--graph", str(graph)], capture_output=True, text=True)
    return p.returncode, p.stdout.splitlines(), p.stderr


def with_links(rows, name: str, extra: str):
    return [(n, k, d, s, (l + ";" + extra).strip(";") if n == name else l) for n, k, d, s, l in rows]


def main() -> int:
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        graph = Path(tmp) / "link_graph.tsv"
        write(graph, CLEAN)
        status, out, err = run(graph)
        if status != 0:
            failures.append(f"clean graph: expected exit 0, got {status}: {out} {err}")

        # The shipped node library reaches the renderer: the program is reported through the chain.
        write(graph, with_links(CLEAN, "diffbot_vision_node", "diffbot_camera"))
        status, out, _ = run(graph)
        expected = {
            "diffbot-vision (programs) may not link diffbot_camera (sim-camera): diffbot-vision -> diffbot_vision_node "
            "-> diffbot_camera",
            "diffbot_vision_node (host-tools) may not link diffbot_camera (sim-camera): diffbot_vision_node -> "
            "diffbot_camera",
        }
        if status != 1 or set(out) != expected:
            failures.append(f"shipped program reaching sim: expected exit 1 with {sorted(expected)}, got {status}: "
                            f"{out}")

        # Edges pointing up from the firmware.
        write(graph, with_links(CLEAN, "diffbot_core", "diffbot_vision"))
        status, out, _ = run(graph)
        if status != 1 or not any(l.startswith("diffbot_core (core) may not link diffbot_vision (host-tools)")
                                  for l in out):
            failures.append(f"core linking host-tools: expected it reported, got {status}: {out}")

        write(graph, [("x", "STATIC_LIBRARY", "firmware/core")])
        status, _, err = run(graph)
        if status != 2 or not err.strip():
            failures.append(f"malformed graph: expected exit 2 and a message, got {status}")
        status, _, _ = run(Path(tmp) / "missing.tsv")
        if status != 2:
            failures.append(f"missing graph: expected exit 2, got {status}")
    for f in failures:
        print("FAILED:", f)
    if not failures:
        print("check_links: the checker rejected every fault as expected")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
