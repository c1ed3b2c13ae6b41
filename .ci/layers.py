#!/usr/bin/env python3
"""Checks that the engine crate's modules import only modules below them.

The order is written in docs/architecture.md and repeated here (LAYERS).
A module's imports are every `crate::NAME` path in its files (comments left
out), a folder module counting as one; a module may import any module
earlier in the list, never itself-from-above or a later one. Exit 1 lists
each import that breaks the order, with file and line.
"""
import os
import re
import sys

# Lowest first. Each module may import only modules earlier in this list.
LAYERS = [
    "math", "par", "simd",                    # numbers, loops
    "geometry", "kernel", "grid",             # geometry, kernels, cells
    "def",                                    # scene definitions
    "params",                                 # constants derived from them
    "fluid", "guard", "container", "boundary",  # state
    "neighbourhood",                          # neighbour lists
    "bodies",                                 # rigid coupling state
    "sim",                                    # the step context
    "force", "viscosity", "solver",           # forces and solvers
    "emit", "edit",                           # emitters, runtime edits
    "pipeline",                               # the substep
    "world",                                  # the facade
    "measure",                                # readouts of a world
]

def main(root):
    rank = {m: i for i, m in enumerate(LAYERS)}
    bad = []
    seen = set()
    for dirpath, _, files in os.walk(root):
        for f in sorted(files):
            if not f.endswith(".rs"):
                continue
            path = os.path.join(dirpath, f)
            rel = os.path.relpath(path, root)
            top = rel.split(os.sep)[0]
            top = top[:-3] if top.endswith(".rs") else top
            if top == "lib":
                continue
            if top not in rank:
                bad.append(f"{rel}: module `{top}` is not in the layer list")
                continue
            seen.add(top)
            for n, line in enumerate(open(path, encoding="utf-8"), 1):
                code = line.split("//", 1)[0]
                for m in re.finditer(r"\bcrate::(\w+)", code):
                    dep = m.group(1)
                    if dep == "with_kernel":  # macro exported at the root by kernel
                        dep = "kernel"
                    if dep not in rank:
                        # a re-export at the crate root (lib.rs): allowed only for types
                        continue
                    if dep != top and rank[dep] >= rank[top]:
                        bad.append(f"{rel}:{n}: `{top}` imports `{dep}`, which is not below it")
    missing = [m for m in LAYERS if m not in seen]
    for m in missing:
        bad.append(f"layer list names `{m}`, which has no source file")
    if bad:
        print("layer order broken (see docs/architecture.md):")
        for b in bad:
            print("  " + b)
        return 1
    print(f"layers: {len(seen)} modules, every import goes down")
    return 0

if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "crates/rill/src"))
