#!/usr/bin/env python3
"""Report on a C kernel's object for the Cortex-M4F: the code of its f32 and f64 functions
(one section each, -ffunction-sections; the static math functions they call counted with
their precision), what the object leaves to the C runtime, and proof that no f32 function
calls double-precision soft float (__aeabi_d*). Exits non-zero if one does.

usage: c_report.py OBJECT PREFIX"""
import re
import subprocess
import sys

obj, prefix = sys.argv[1], sys.argv[2]
sizes = {}
for line in subprocess.run(["llvm-size-14", "-A", obj], capture_output=True, text=True, check=True).stdout.splitlines():
    # Cold functions are in .text.unlikely.NAME.
    m = re.match(r"^\.text\.(?:unlikely\.)?(\S+)\s+(\d+)", line)
    if m:
        sizes[m.group(1)] = int(m.group(2))

def precision(fn):
    """32 or 64 for a kernel function or a math helper, None otherwise."""
    if fn.startswith(prefix + "_"):
        return 32 if fn.endswith("_f32") else 64 if fn.endswith("_f64") else None
    m = re.match(r"^leg_.*?(32|64)$", fn)
    return int(m.group(1)) if m else None

calls = {}
section = None
for line in subprocess.run(["llvm-objdump-14", "-r", obj], capture_output=True, text=True, check=True).stdout.splitlines():
    m = re.match(r"^RELOCATION RECORDS FOR \[\.text\.(?:unlikely\.)?(\S+)\]:", line)
    if m:
        section = m.group(1)
        continue
    m = re.match(r"^[0-9a-f]+\s+R_ARM_THM_(CALL|JUMP24)\s+(\S+)", line)
    if m and section:
        calls.setdefault(section, set()).add(m.group(2))

by = {32: 0, 64: 0}
for fn, size in sizes.items():
    p = precision(fn)
    if p:
        by[p] += size
print(f"{obj}: .text {sum(sizes.values())} bytes; f32 functions and their math {by[32]} bytes, f64 {by[64]} bytes")
runtime = sorted({c for cs in calls.values() for c in cs if c not in sizes})
print(f"  left to the C runtime: {', '.join(runtime) or 'nothing'}")
bad = sorted(f"{fn} calls {c}" for fn, cs in calls.items() if precision(fn) == 32 for c in cs if c.startswith("__aeabi_d"))
if bad:
    print("  f32 functions calling double-precision soft float:\n    " + "\n    ".join(bad))
    sys.exit(1)
f32 = sum(1 for fn in sizes if precision(fn) == 32 and fn.startswith(prefix))
print(f"  no __aeabi_d* in the {f32} f32 functions or the math they call")
