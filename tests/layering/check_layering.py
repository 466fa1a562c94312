#!/usr/bin/python3
"""Checks ARCHITECTURE.md's layering on the source tree and the link lines.

1. Includes: no module includes a module above it. Modules that do not link
   the readers (core, core/sim, representations, costs, solvers) may include
   from core/io only the header-only interface core/io/sequence.h.
2. Link lines: costs_tests (the costs target's whole link interface) names no
   HDF5, lz4, bz2 or reader/simulator/sweep library.
3. Type names: no class/struct name is defined in two headers (one program
   links every module; a duplicate is an ODR violation waiting to happen).

usage: check_layering.py SOURCE_DIR [BINARY_DIR]
"""
import collections
import os
import re
import sys

src = sys.argv[1]
build = sys.argv[2] if len(sys.argv) > 2 else None
errors = []

# module -> (folders it owns, module prefixes it may include)
BASE = ["core/"]
ALLOWED = collections.OrderedDict([
    ("core/sim", ["core/sim/"]),  # may include the header-only core/io/sequence.h
    ("core/io", ["core/io/", "core/sim/"]),
    ("core", []),
    ("representations", ["representations/"]),
    ("costs", ["representations/", "costs/"]),
    ("solvers/study", ["representations/", "costs/", "solvers/", "core/io/"]),
    ("solvers", ["representations/", "costs/", "solvers/"]),
    ("apps", None),  # anything
])
INTERFACE_ONLY = {"core/io/sequence.h"}
include_re = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def module_of(rel):
    for m in ALLOWED:
        if rel.startswith(m + "/"):
            return m
    return None


def allowed(mod, inc):
    rules = ALLOWED[mod]
    if rules is None:
        return True
    if not inc.split("/")[0] in ("core", "representations", "costs", "solvers", "apps"):
        return True  # not a project header
    if any(inc.startswith(p) for p in rules):
        return True
    if inc.startswith("core/io/") or inc.startswith("core/sim/"):
        return inc in INTERFACE_ONLY and mod != "core"
    if inc.startswith("core/"):
        return True  # the base library
    return False


for top in ALLOWED:
    root = os.path.join(src, top)
    if not os.path.isdir(root):
        continue
    for dirpath, _, files in os.walk(root):
        for f in files:
            if not f.endswith((".h", ".cc")):
                continue
            path = os.path.join(dirpath, f)
            rel = os.path.relpath(path, src)
            mod = module_of(rel)
            if mod != top:
                continue
            with open(path, encoding="utf-8", errors="replace") as fh:
                for n, line in enumerate(fh, 1):
                    m = include_re.match(line)
                    if m and not allowed(mod, m.group(1)):
                        errors.append(f"{rel}:{n}: module '{mod}' includes '{m.group(1)}' (a module above it "
                                      "or a reader library it does not link)")

# 3. Unique type names across headers (namespace-level definitions).
type_re = re.compile(r"^(?:struct|class)\s+([A-Z][A-Za-z0-9_]*)\s*(?:final\s*)?(?:\{|:[^:])")
where = collections.defaultdict(list)
for top in ("core", "representations", "costs", "solvers", "apps"):
    for dirpath, _, files in os.walk(os.path.join(src, top)):
        for f in files:
            if f.endswith(".h"):
                path = os.path.join(dirpath, f)
                with open(path, encoding="utf-8", errors="replace") as fh:
                    for line in fh:
                        m = type_re.match(line)
                        if m:
                            where[m.group(1)].append(os.path.relpath(path, src))
for name, files in sorted(where.items()):
    if len(set(files)) > 1:
        errors.append(f"type '{name}' is defined in several headers: {', '.join(sorted(set(files)))}")

# 2. Link line of costs_tests.
if build:
    link = os.path.join(build, "tests/costs/CMakeFiles/costs_tests.dir/link.txt")
    if not os.path.exists(link):
        errors.append(f"{link}: missing (configure the build first)")
    else:
        text = open(link).read()
        for bad in ("hdf5", "lz4", "bz2", "libevtrack_io", "libevtrack_sim", "libevtrack_study"):
            if bad in text:
                errors.append(f"{link}: the costs tests link '{bad}'; the costs target must not pull it in")

for e in errors:
    print(e)
print(f"layering: {len(errors)} problem(s)")
sys.exit(1 if errors else 0)
