#!/usr/bin/env python3
"""The layer order of docs/architecture.md holds: no source includes a header of a higher layer.

Reads the order from the doc's line "Layers, bottom to top: `a < b < ...`" (so the doc and the
check cannot drift), maps every source file under sim/, analysis/ and pipeline/ to its layer and
checks each `#include "..."` of a project header against it. Exit 1 with one line per include
that runs upward (file:line: layer -> higher layer: header), or with a line naming a folder the
order does not place.
"""
import pathlib
import re
import sys

args = sys.argv[1:]
given = None
if len(args) >= 2 and args[0] == "--order":  # another order than the doc's (the check's own test)
    given, args = args[1], args[2:]
root = pathlib.Path(args[0] if args else ".").resolve()
if given is None:
    doc = (root / "docs" / "architecture.md").read_text()
    m = re.search(r"Layers, bottom to top: `([^`]+)`", doc)
    if not m:
        sys.exit("docs/architecture.md: no line 'Layers, bottom to top: `a < b < ...`'")
    given = m.group(1)
order = [name.strip() for name in given.split("<")]
rank = {name: i for i, name in enumerate(order)}


def layer_of(rel: str):
    """The layer of a project path (a source file or an included header), or None."""
    parts = rel.split("/")
    if parts[0] == "sim" and len(parts) > 2:
        return parts[1]
    if parts[0] == "analysis":
        return "apps" if len(parts) > 2 and parts[1] == "apps" else "analysis"
    if parts[0] == "pipeline" and len(parts) > 2 and parts[1] == "sweep":
        return "apps"
    return None


problems = []
sources = [p for d in ("sim", "analysis", "pipeline/sweep") for p in (root / d).rglob("*")
           if p.suffix in (".hpp", ".cpp")]
if len(sources) < 50:
    sys.exit(f"only {len(sources)} sources found under {root}: wrong folder?")
include = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
for path in sorted(sources):
    rel = path.relative_to(root).as_posix()
    own = layer_of(rel)
    if own not in rank:
        problems.append(f"{rel}: folder '{own}' is not in the layer order of docs/architecture.md")
        continue
    for n, line in enumerate(path.read_text().splitlines(), 1):
        inc = include.match(line)
        if not inc:
            continue
        target = layer_of(inc.group(1))
        if target is None:
            continue  # a generated header or a system-style include
        if target not in rank:
            problems.append(f"{rel}:{n}: includes {inc.group(1)} of unplaced folder '{target}'")
        elif rank[target] > rank[own]:
            problems.append(f"{rel}:{n}: {own} -> {target} (higher): {inc.group(1)}")

for p in problems:
    print(p)
if problems:
    sys.exit(1)
print(f"{len(sources)} sources, layers {' < '.join(order)}: no include runs upward")
