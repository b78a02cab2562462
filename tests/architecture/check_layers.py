#!/usr/bin/env python3
"""Checks that every quoted #include follows the layer rule of docs/architecture.md.

The rule lives in the ```layers block of that document; this script only reads it, so the document and the
check cannot disagree. Every quoted include of a C or C++ file is resolved to the real file the way the
compiler would (next to the including file, then through the include roots the CMake files declare with
target_include_directories) and the component of the includer must be allowed to include the component of
the included file. Angle-bracket includes are system or third-party headers and are not checked.

Exit status: 0 clean, 1 at least one violation (one line each on stdout), 2 bad usage or a malformed rule.
"""

from __future__ import annotations

import argparse
import fnmatch
import os
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

SOURCE_SUFFIXES = (".hpp", ".h", ".cpp", ".c")
# Generated or vendored trees that are not part of any component.
SKIPPED_PREFIXES = ("tests/fuzz/corpus/",)
SKIPPED_DIR_NAMES = {".git", "out", "node_modules", "__pycache__"}
# Headers generated in the build tree, with the source file whose layer they belong to: the robot profile's
# constants (cmake/DiffbotRobotProfile.cmake) are core's RobotProfile and include nothing else.
GENERATED_INCLUDES = {"diffbot/robot/": "firmware/core/include/diffbot/core/robot_profile.hpp"}
ANY = "*"

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*"([^"]*)"')
CMAKE_INCLUDE_DIRS_RE = re.compile(r"\btarget_include_directories\s*\(([^)]*)\)", re.IGNORECASE)
CMAKE_KEYWORDS = {"SYSTEM", "BEFORE", "AFTER", "PUBLIC", "PRIVATE", "INTERFACE"}


class RuleError(Exception):
    """The rule block is missing or malformed (exit 2)."""


@dataclass
class Pattern:
    component: str
    segments: tuple[str, ...]

    @property
    def specificity(self) -> tuple[int, int]:
        # Deeper patterns win; at equal depth, literal segments beat wildcards (hal/include beats hal/*).
        literal = sum(1 for s in self.segments if not any(c in s for c in "*?["))
        return (len(self.segments), literal)

    def matches(self, path: PurePosixPath) -> bool:
        parts = path.parts
        if len(parts) < len(self.segments):
            return False
        return all(fnmatch.fnmatchcase(p, s) for p, s in zip(parts, self.segments))


@dataclass
class Rule:
    patterns: list[Pattern] = field(default_factory=list)
    allowed: dict[str, set[str]] = field(default_factory=dict)
    components: list[str] = field(default_factory=list)

    def component_of(self, path: str) -> str | None:
        p = PurePosixPath(path)
        hits = [pat for pat in self.patterns if pat.matches(p)]
        if not hits:
            return None
        best = max(pat.specificity for pat in hits)
        winners = {pat.component for pat in hits if pat.specificity == best}
        if len(winners) > 1:
            raise RuleError(f"{path} matches {', '.join(sorted(winners))} equally; make one pattern more "
                            f"specific")
        return winners.pop()

    def may_include(self, src: str, dst: str) -> bool:
        return src == dst or ANY in self.allowed[src] or dst in self.allowed[src]


def parse_rule(text: str, origin: str) -> Rule:
    blocks = re.findall(r"^```layers[ \t]*\n(.*?)^```[ \t]*$", text, re.MULTILINE | re.DOTALL)
    if len(blocks) != 1:
        raise RuleError(f"{origin}: expected exactly one ```layers block, found {len(blocks)}")
    rule = Rule()
    allow_lines: dict[str, tuple[int, list[str]]] = {}
    name_re = re.compile(r"^[a-z][a-z0-9_-]*$")
    for lineno, raw in enumerate(blocks[0].splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        where = f"{origin}: layers block line {lineno}"
        if "->" in line:
            name, _, rest = line.partition("->")
            name = name.strip()
            if not name_re.match(name):
                raise RuleError(f"{where}: bad component name '{name}'")
            if name in allow_lines:
                raise RuleError(f"{where}: second '->' line for '{name}'")
            allow_lines[name] = (lineno, rest.split())
        elif ":" in line:
            name, _, rest = line.partition(":")
            name = name.strip()
            if not name_re.match(name):
                raise RuleError(f"{where}: bad component name '{name}'")
            paths = rest.split()
            if not paths:
                raise RuleError(f"{where}: component '{name}' has no paths")
            for p in paths:
                segments = PurePosixPath(p).parts
                if p.startswith("/") or ".." in segments or not segments:
                    raise RuleError(f"{where}: bad path pattern '{p}'")
                rule.patterns.append(Pattern(name, segments))
            if name not in rule.components:  # a second line for a component adds paths
                rule.components.append(name)
        else:
            raise RuleError(f"{where}: expected 'component: paths' or 'component -> components', "
                            f"got '{line}'")
    if not rule.components:
        raise RuleError(f"{origin}: the layers block defines no component")
    defined = set(rule.components)
    for name in rule.components:
        if name not in allow_lines:
            raise RuleError(f"{origin}: no '{name} -> ...' line")
    for name, (lineno, targets) in allow_lines.items():
        if name not in defined:
            raise RuleError(f"{origin}: layers block line {lineno}: '{name}' is not a component")
        for t in targets:
            if t != ANY and t not in defined:
                raise RuleError(f"{origin}: layers block line {lineno}: '{t}' is not a component")
        if ANY in targets and len(targets) > 1:
            raise RuleError(f"{origin}: layers block line {lineno}: '*' stands alone")
        rule.allowed[name] = set(targets)
    check_acyclic(rule, origin)
    return rule


def check_acyclic(rule: Rule, origin: str) -> None:
    """Layers have one direction: the allowed-include graph, '*' aside, must have no cycle."""
    edges = {c: {d for d in rule.allowed[c] if d not in (ANY, c)} for c in rule.components}
    state: dict[str, int] = {}

    def visit(c: str, stack: list[str]) -> None:
        state[c] = 1
        for d in sorted(edges[c]):
            if state.get(d) == 1:
                cycle = stack[stack.index(d):] + [d] if d in stack else [c, d]
                raise RuleError(f"{origin}: the rule has a cycle: {' -> '.join(cycle)}")
            if d not in state:
                visit(d, stack + [d])
        state[c] = 2

    for c in rule.components:
        if c not in state:
            visit(c, [c])
    # A '*' component includes everything, so nothing else may include it.
    for c in rule.components:
        if ANY in rule.allowed[c]:
            for other in rule.components:
                if other != c and (c in rule.allowed[other] or ANY in rule.allowed[other]):
                    raise RuleError(f"{origin}: '{other}' may include '{c}', which may include everything")


def list_files(root: Path) -> list[str]:
    """Repository files, as paths relative to root with '/' separators."""
    try:
        out = subprocess.run(
            ["git", "-C", str(root), "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            check=True, capture_output=True).stdout
        top = subprocess.run(["git", "-C", str(root), "rev-parse", "--show-toplevel"], check=True,
                             capture_output=True, text=True).stdout.strip()
        in_git = Path(top).resolve() == root.resolve()
    except (OSError, subprocess.CalledProcessError):
        in_git = False
    if in_git:
        # Untracked files that are not ignored are checked too, so a header not yet added is no way around it;
        # deleted files still in the index are not.
        files = sorted({f for f in out.decode().split("\0") if f and (root / f).is_file()})
    else:
        files = []
        for dirpath, dirnames, filenames in os.walk(root):
            dirnames[:] = sorted(d for d in dirnames if not is_skipped_dir(Path(dirpath, d)))
            for name in filenames:
                files.append(Path(dirpath, name).relative_to(root).as_posix())
        files.sort()
    return [f for f in files if not f.startswith(SKIPPED_PREFIXES)]


def is_skipped_dir(path: Path) -> bool:
    name = path.name
    if name in SKIPPED_DIR_NAMES or name == "build" or name.startswith(("build-", "build_")):
        return True
    return (path / "CMakeCache.txt").is_file()  # a build tree under another name


def include_roots(root: Path, files: list[str]) -> list[str]:
    """Directories the CMake files add with target_include_directories, relative to root, in file order."""
    roots: list[str] = []
    for f in files:
        name = PurePosixPath(f).name
        if name != "CMakeLists.txt" and not name.endswith(".cmake"):
            continue
        here = PurePosixPath(f).parent
        text = re.sub(r"#[^\n]*", "", (root / f).read_text(encoding="utf-8", errors="replace"))
        for call in CMAKE_INCLUDE_DIRS_RE.finditer(text):
            for token in call.group(1).split()[1:]:
                token = token.strip('"')
                if token.upper() in CMAKE_KEYWORDS:
                    continue
                for var in ("CMAKE_CURRENT_SOURCE_DIR", "CMAKE_CURRENT_LIST_DIR"):
                    token = token.replace("${" + var + "}", "/" + here.as_posix())
                for var in ("PROJECT_SOURCE_DIR", "CMAKE_SOURCE_DIR"):
                    token = token.replace("${" + var + "}", "/")
                if "$" in token:
                    continue  # a third-party or generated directory: nothing of ours
                path = normalise(token.lstrip("/") if token.startswith("/") else (here / token).as_posix())
                if path is not None and (root / path).is_dir() and path not in roots:
                    roots.append(path)
    return roots


def normalise(path: str) -> str | None:
    """'a/b/../c' -> 'a/c'; None when the path leaves the repository."""
    out: list[str] = []
    for part in PurePosixPath(path).parts:
        if part == ".":
            continue
        if part == "..":
            if not out:
                return None
            out.pop()
        else:
            out.append(part)
    return "/".join(out)


def check(root: Path, rule: Rule) -> list[str]:
    files = list_files(root)
    known = set(files)
    roots = include_roots(root, files)
    problems: list[str] = []
    for f in files:
        if not f.endswith(SOURCE_SUFFIXES):
            continue
        src = rule.component_of(f)
        if src is None:
            problems.append(f"{f}: belongs to no component of the layers rule")
            continue
        here = PurePosixPath(f).parent.as_posix()
        lines = (root / f).read_text(encoding="utf-8", errors="replace").splitlines()
        for lineno, line in enumerate(lines, 1):
            m = INCLUDE_RE.match(line)
            if not m:
                continue
            name = m.group(1)
            generated = next((src_file for prefix, src_file in GENERATED_INCLUDES.items()
                              if name.startswith(prefix)), None)
            target = generated if generated is not None else resolve(name, here, roots, known)
            if isinstance(target, list):
                problems.append(f"{f}:{lineno}: ambiguous include \"{name}\": {', '.join(target)}")
                continue
            if target is None:
                problems.append(f"{f}:{lineno}: cannot resolve \"{name}\" (not next to the file nor under an "
                                f"include root)")
                continue
            dst = rule.component_of(target)
            if dst is None:
                problems.append(f"{f}:{lineno}: {src} may not include {target} (no component)")
            elif not rule.may_include(src, dst):
                problems.append(f"{f}:{lineno}: {src} may not include {target} ({dst})")
    return problems


def resolve(name: str, here: str, roots: list[str], known: set[str]) -> str | list[str] | None:
    # The compiler looks next to the including file first, then along the include path.
    local = normalise(f"{here}/{name}" if here else name)
    if local is not None and local in known:
        return local
    hits = []
    for r in roots:
        candidate = normalise(f"{r}/{name}")
        if candidate is not None and candidate in known and candidate not in hits:
            hits.append(candidate)
    if len(hits) > 1:
        return hits  # which one a target sees depends on its include order: rename one
    return hits[0] if hits else None


def main(argv: list[str]) -> int:
    here = Path(__file__).resolve().parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=here.parent.parent, help="repository root")
    parser.add_argument("--rule", type=Path, help="document with the ```layers block "
                        "(default: ROOT/docs/architecture.md)")
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return 0 if e.code == 0 else 2
    root = args.root.resolve()
    rule_path = args.rule or root / "docs" / "architecture.md"
    if not root.is_dir():
        print(f"check_layers: not a directory: {root}", file=sys.stderr)
        return 2
    try:
        rule = parse_rule(rule_path.read_text(encoding="utf-8"), str(rule_path))
        problems = check(root, rule)
    except OSError as e:
        print(f"check_layers: {e}", file=sys.stderr)
        return 2
    except RuleError as e:
        print(f"check_layers: {e}", file=sys.stderr)
        return 2
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
