#!/usr/bin/env python3
"""Checks the build's link graph against the layer rule of docs/architecture.md.

cmake/DiffbotLinkGraph.cmake writes the graph at configure time (build/<preset>/link_graph.tsv): every target
of the project with its sources and its direct link libraries. Each target is placed in the component of its
sources (component_of() says how a mixed or header-only target is placed), and for every target every library in its link closure must be one its component may include. So
a shipped program (component `programs`) that links anything of sim/, directly or through another library,
fails, and so does any other edge that points up. Imported and external targets (CLI11::CLI11, PNG::PNG, system
libraries) are not ours and are not followed.

Exit status: 0 clean, 1 at least one violation (one line each on stdout), 2 bad usage, a malformed rule or an
unreadable graph.
"""

from __future__ import annotations

import argparse
import re
import sys
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import check_layers  # noqa: E402  (the rule's parser, shared with the include check)

LINK_ONLY_RE = re.compile(r"^\$<LINK_ONLY:([^>]*)>$")


class GraphError(Exception):
    """The graph file is missing or malformed (exit 2)."""


@dataclass
class Target:
    name: str
    kind: str
    directory: str
    sources: list[str]
    links: list[str]


def parse_graph(text: str, origin: str) -> dict[str, Target]:
    targets: dict[str, Target] = {}
    for lineno, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        fields = line.split("\t")
        if len(fields) != 5:
            raise GraphError(f"{origin}:{lineno}: expected 5 tab-separated fields, got {len(fields)}")
        name, kind, directory, sources, links = fields
        targets[name] = Target(name, kind, directory, [s for s in sources.split(";") if s],
                               [link_name(l) for l in links.split(";") if l])
    if not targets:
        raise GraphError(f"{origin}: no targets")
    return targets


def link_name(item: str) -> str:
    """'$<LINK_ONLY:diffbot_core>' -> 'diffbot_core'; other generator expressions are left as they are."""
    m = LINK_ONLY_RE.match(item)
    return m.group(1) if m else item


def component_of(rule: check_layers.Rule, t: Target) -> tuple[str | None, str]:
    """The target's component and why; None with the reason when it cannot be placed.

    By its sources (an interface library's include directories, written "dir/"), when they agree; a target
    whose sources lie in several components (a test compiling a rig's file) belongs to its directory's
    component if that is one of them; a target with no sources of ours to its directory's."""
    places = {s: place(rule, s) for s in t.sources}
    here = rule.component_of(t.directory + "/CMakeLists.txt") if t.directory else None
    if not places:
        return here, "its directory"
    found = set(places.values())
    if len(found) == 1 and None not in found:
        return found.pop(), "its sources"
    if here is not None and here in found:
        return here, "its directory, among its sources' components"
    if None in found:
        return None, "source " + next(s for s, c in places.items() if c is None) + " belongs to no component"
    return None, "its sources lie in " + ", ".join(sorted(found))


def place(rule: check_layers.Rule, source: str) -> str | None:
    """A source file's component; an include directory ("dir/") is its headers'; a generated one
    ("<generated>/") is the component of the files the headers generated there belong to."""
    if source == "<generated>/":
        found = {rule.component_of(f) for f in check_layers.GENERATED_INCLUDES.values()}
        return found.pop() if len(found) == 1 else None
    if source.endswith("/"):
        return rule.component_of(source + "x.hpp") or rule.component_of(source + "CMakeLists.txt")
    return rule.component_of(source)


def closure(targets: dict[str, Target], start: str) -> dict[str, list[str]]:
    """Every target of ours `start` links, with one chain that reaches it."""
    chains: dict[str, list[str]] = {}
    todo = [(start, [start])]
    while todo:
        name, chain = todo.pop()
        for dep in targets[name].links:
            if dep in targets and dep not in chains and dep != start:
                chains[dep] = chain + [dep]
                todo.append((dep, chain + [dep]))
    return chains


def check(targets: dict[str, Target], rule: check_layers.Rule) -> list[str]:
    problems: list[str] = []
    placed: dict[str, str] = {}
    for t in targets.values():
        comp, why = component_of(rule, t)
        if comp is not None:
            placed[t.name] = comp
        elif t.sources:  # a library without sources outside every component only passes its links on
            problems.append(f"{t.name}: cannot be placed in a component ({why})")
    for t in sorted(targets.values(), key=lambda x: x.name):
        if t.name not in placed:
            continue
        src = placed[t.name]
        for dep, chain in sorted(closure(targets, t.name).items()):
            dst = placed.get(dep)
            if dst is not None and not rule.may_include(src, dst):
                problems.append(f"{t.name} ({src}) may not link {dep} ({dst}): {' -> '.join(chain)}")
    return problems


def main(argv: list[str]) -> int:
    here = Path(__file__).resolve().parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--graph", type=Path, required=True, help="link_graph.tsv of a configured build")
    parser.add_argument("--rule", type=Path, default=here.parent.parent / "docs" / "architecture.md",
                        help="document with the ```layers block")
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return 0 if e.code == 0 else 2
    try:
        rule = check_layers.parse_rule(args.rule.read_text(encoding="utf-8"), str(args.rule))
        targets = parse_graph(args.graph.read_text(encoding="utf-8"), str(args.graph))
    except (OSError, check_layers.RuleError, GraphError) as e:
        print(f"check_links: {e}", file=sys.stderr)
        return 2
    problems = check(targets, rule)
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
