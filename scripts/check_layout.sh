#!/usr/bin/env bash
# scripts/check_layout.sh [REPO_ROOT]: checks buckle's folder layout from its #include "..." lines.
#
#   1. every #include "engine/...", "tests/...", "bench/..." names a file that exists;
#   2. a folder includes only itself and the folders below it (the table ALLOWED below:
#      cli -> optimize -> runner -> parallel -> evaluation -> sampling -> study -> simulate
#      -> control -> model, with io and numerics below everything); tests/<folder> is held to
#      the rules of engine/<folder> (and may use tests/support and the test helpers of the
#      folders below it), tests/fuzz to those of study, bench/ and python/ (the Python module)
#      to those of cli;
#   3. no cycle between folders, and no cycle between the concepts (a .h/.cc pair) of a folder.
#
# Prints one line per violation and exits 1 if there is any, else prints a summary and exits 0.
set -euo pipefail
root=${1:-.}
exec python3 - "$root" <<'PY'
import os
import re
import sys

root = os.path.abspath(sys.argv[1])

# The pipeline, top (may include everything below) to bottom. io and numerics sit below every
# stage; numerics includes no other folder of buckle, io only numerics (the random streams of
# its bootstrap intervals).
PIPELINE = ["cli", "optimize", "runner", "parallel", "evaluation", "sampling", "study",
            "simulate", "control", "model"]
BOTTOM = ["io", "numerics"]
ALLOWED = {}
for i, f in enumerate(PIPELINE):
    ALLOWED[f] = set(PIPELINE[i + 1:]) | set(BOTTOM)
ALLOWED["io"] = {"numerics"}
ALLOWED["numerics"] = set()
# Test-only folders: what they stand for in the table.
TEST_ALIAS = {"fuzz": "study"}
SUPPORT_MAY_INCLUDE = set(BOTTOM)  # tests/support is linked into every test executable

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
SOURCE = (".h", ".cc", ".h.in")

violations = []


def files_under(top):
    out = []
    base = os.path.join(root, top)
    for dirpath, dirnames, filenames in os.walk(base):
        dirnames[:] = [d for d in dirnames if not d.startswith("build")]
        for name in filenames:
            if name.endswith(SOURCE):
                out.append(os.path.relpath(os.path.join(dirpath, name), root))
    return sorted(out)


def unit_of(path):
    """A concept: the .h/.cc pair (tests: the file itself), as 'tree/folder/stem'."""
    for ext in SOURCE:
        if path.endswith(ext):
            return path[: -len(ext)]
    return path


def folder_of(path):
    """(tree, folder) of a repository path: ('engine', 'study'), ('tests', 'support'), ('bench', '')."""
    parts = path.split("/")
    if parts[0] in ("bench", "python"):
        return parts[0], ""
    return parts[0], parts[1] if len(parts) > 2 else ""


def stage_of(tree, folder):
    """The table row a file is held to (None: not in the table)."""
    if tree in ("bench", "python"):
        return "cli"
    if tree == "tests":
        if folder == "support":
            return "support"
        folder = TEST_ALIAS.get(folder, folder)
    return folder if folder in ALLOWED else None


scanned = files_under("engine") + files_under("tests") + files_under("bench") + files_under("python")
edges = {}  # unit -> {unit: (file, line, include)}
count = 0
for path in scanned:
    tree, folder = folder_of(path)
    stage = stage_of(tree, folder)
    if tree == "engine" and stage is None:
        violations.append(f"{path}: folder engine/{folder} is not in the layout table (check_layout.sh ALLOWED)")
    if tree == "tests" and stage is None:
        violations.append(f"{path}: folder tests/{folder} mirrors no engine folder of the layout table")
    with open(os.path.join(root, path), encoding="utf-8", errors="replace") as fh:
        for lineno, text in enumerate(fh, 1):
            m = INCLUDE.match(text)
            if not m:
                continue
            inc = m.group(1)
            itree = inc.split("/")[0]
            if itree not in ("engine", "tests", "bench", "python"):
                continue  # generated headers (buckle_version.h, results_schema_text.h)
            count += 1
            where = f"{path}:{lineno}"
            if not os.path.isfile(os.path.join(root, inc)):
                violations.append(f"{where}: includes missing file {inc}")
                continue
            edges.setdefault(unit_of(path), {}).setdefault(unit_of(inc), (where, inc))
            jtree, jfolder = folder_of(inc)
            if stage is None:
                continue
            if jtree == "bench":
                if tree != "bench":
                    violations.append(f"{where}: {inc}: only bench/ includes bench/")
                continue
            if jtree == "tests" and jfolder == "support":
                if tree == "engine":
                    violations.append(f"{where}: engine code includes test support {inc}")
                continue
            if jtree == "tests":
                if tree == "engine":
                    violations.append(f"{where}: engine code includes test file {inc}")
                    continue
                target = TEST_ALIAS.get(jfolder, jfolder)
            else:
                target = jfolder
            if tree == "tests" and jtree == "engine" and stage == "support":
                if target not in SUPPORT_MAY_INCLUDE:
                    violations.append(f"{where}: tests/support (linked by every test folder) includes {inc}; "
                                      f"it may include only engine/{{{', '.join(sorted(SUPPORT_MAY_INCLUDE))}}}")
                continue
            if stage == "support":
                violations.append(f"{where}: tests/support includes test folder file {inc}")
                continue
            if jtree == "python":
                if tree != "python":
                    violations.append(f"{where}: {inc}: nothing outside python/ includes the Python module's sources")
                continue
            if target == stage or (tree == "bench"):
                continue
            if target not in ALLOWED:
                violations.append(f"{where}: includes {inc} from folder {target}, which is not in the layout table")
            elif target not in ALLOWED[stage]:
                kind = "a later pipeline stage" if target in PIPELINE and stage in PIPELINE and \
                    PIPELINE.index(target) < PIPELINE.index(stage) else "a folder it may not use"
                allowed = ", ".join(sorted(ALLOWED[stage])) or "nothing else"
                violations.append(f"{where}: {stage} includes {inc} ({kind}: {target}); {stage} may include {allowed}")


def cycles(graph):
    """Strongly connected components with more than one node (Tarjan, iterative)."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]
    nodes = set(graph) | {v for vs in graph.values() for v in vs}
    for start in sorted(nodes):
        if start in index:
            continue
        work = [(start, iter(sorted(graph.get(start, ()))))]
        index[start] = low[start] = counter[0]
        counter[0] += 1
        stack.append(start)
        on.add(start)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                    advanced = True
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return out


# Cycles between folders (engine folders; tests and bench only use them).
fgraph = {}
fwhy = {}
for u, vs in edges.items():
    ut, uf = folder_of(u + ".h")
    if ut != "engine":
        continue
    for v, why in vs.items():
        vt, vf = folder_of(v + ".h")
        if vt == "engine" and vf != uf:
            fgraph.setdefault(uf, set()).add(vf)
            fwhy.setdefault((uf, vf), why)
for comp in cycles(fgraph):
    links = [f"{a} -> {b} ({fwhy[(a, b)][0]}: {fwhy[(a, b)][1]})"
             for a in comp for b in sorted(fgraph.get(a, ())) if b in comp]
    violations.append("cycle between folders " + ", ".join(comp) + ": " + "; ".join(links))

# Cycles between the concepts of one folder (and any other unit-level cycle).
ugraph = {u: set(vs) - {u} for u, vs in edges.items()}
for comp in cycles(ugraph):
    links = [f"{a} -> {b} ({edges[a][b][0]})" for a in comp for b in sorted(ugraph.get(a, ())) if b in comp]
    violations.append("include cycle between " + ", ".join(comp) + ": " + "; ".join(links))

for v in violations:
    print("layout violation: " + v)
if violations:
    print(f"check_layout: {len(violations)} violation(s) in {root}")
    sys.exit(1)
print(f"check_layout: OK ({len(scanned)} files, {count} buckle includes, folders "
      + " -> ".join(PIPELINE) + "; " + ", ".join(BOTTOM) + " below)")
PY
