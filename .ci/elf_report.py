#!/usr/bin/env python3
"""Report on the firmware ELF (32-bit ARM): .text size; per exported kernel function its bytes,
its static instruction count (Thumb-2, literal pools excluded: straight-line code, so about
its cycles on a Cortex-M4F, plus 13 more per VDIV/VSQRT and the functions it calls), the
functions it calls, and its stack frame (from LLVM's .stack_sizes, when the image was built
with -Z emit-stack-sizes); and proof of what is *not* linked: no double-precision soft float
(__aeabi_d*), no panic machinery (core::panicking, unwinding, formatting). Standard library
only, since CI has no ARM binutils. Exits non-zero when a forbidden symbol is present."""
import struct
import sys

def sections(data):
    shoff, = struct.unpack_from("<I", data, 0x20)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x2E)
    out = []
    for i in range(shnum):
        name, typ, flags, addr, off, size, link, info, align, entsize = struct.unpack_from(
            "<IIIIIIIIII", data, shoff + i * shentsize)
        out.append(dict(name=name, type=typ, addr=addr, off=off, size=size, link=link, entsize=entsize))
    strtab = out[shstrndx]
    for s in out:
        end = data.index(b"\0", strtab["off"] + s["name"])
        s["name"] = data[strtab["off"] + s["name"]:end].decode()
    return out

def symbols(data, secs):
    symtab = next(s for s in secs if s["type"] == 2)
    strtab = secs[symtab["link"]]
    for i in range(symtab["size"] // 16):
        name, value, size, info, other, shndx = struct.unpack_from("<IIIBBH", data, symtab["off"] + 16 * i)
        end = data.index(b"\0", strtab["off"] + name)
        yield data[strtab["off"] + name:end].decode(errors="replace"), value, size, info & 0xF

def read_uleb(data, i):
    value, shift = 0, 0
    while True:
        b = data[i]
        i += 1
        value |= (b & 0x7F) << shift
        shift += 7
        if b < 0x80:
            return value, i

def stack_sizes(data, secs):
    """Function address -> frame bytes, from .stack_sizes (address u32, size ULEB128)."""
    out = {}
    for s in secs:
        if s["name"].startswith(".stack_sizes"):
            i, end = s["off"], s["off"] + s["size"]
            while i < end:
                addr, = struct.unpack_from("<I", data, i)
                size, i = read_uleb(data, i + 4)
                out[addr & ~1] = size
    return out

def code(data, secs, addr, size, mapping):
    """The instructions of a Thumb function: (address, first halfword, second halfword or None),
    skipping the data ranges the $d mapping symbols mark."""
    text = next(s for s in secs if s["name"] == ".text")
    base = text["addr"]
    marks = sorted((a, kind) for a, kind in mapping if addr <= a < addr + size)
    def is_data(a):
        kind = "t"
        for m, k in marks:
            if m > a:
                break
            kind = k
        return kind == "d"
    i = addr
    while i < addr + size:
        if is_data(i):
            i += 2
            continue
        hw, = struct.unpack_from("<H", data, text["off"] + i - base)
        if hw >> 11 in (0b11101, 0b11110, 0b11111):
            hw2, = struct.unpack_from("<H", data, text["off"] + i + 2 - base)
            yield i, hw, hw2
            i += 4
        else:
            yield i, hw, None
            i += 2

def bl_target(pc, hw, hw2):
    """The target of a BL (T1 encoding), else None."""
    if hw >> 11 != 0b11110 or hw2 is None or hw2 & 0xD000 != 0xD000:
        return None
    s = (hw >> 10) & 1
    j1, j2 = (hw2 >> 13) & 1, (hw2 >> 11) & 1
    i1, i2 = 1 - (j1 ^ s), 1 - (j2 ^ s)
    offset = (s << 24) | (i1 << 23) | (i2 << 22) | ((hw & 0x3FF) << 12) | ((hw2 & 0x7FF) << 1)
    if s:
        offset -= 1 << 25
    return pc + 4 + offset

def is_slow_fp(hw, hw2):
    """VDIV.F32 or VSQRT.F32: 14 cycles on the M4F's FPU instead of 1."""
    if hw2 is None or hw2 & 0x0E00 != 0x0A00:
        return False
    vdiv = hw & 0xFFB0 == 0xEE80 and hw2 & 0x0050 == 0
    vsqrt = hw & 0xFFBF == 0xEEB1 and hw2 & 0x00D0 == 0x00C0
    return vdiv or vsqrt

def short(name):
    """A readable name for a mangled Rust symbol."""
    for part in ("sincos32", "sqrtf", "atan2f", "atanf", "memcpy", "memclr", "memset"):
        if part in name:
            return part
    return name

def main(path, exported):
    data = open(path, "rb").read()
    assert data[:4] == b"\x7fELF" and data[4] == 1, "not a 32-bit ELF"
    secs = sections(data)
    text = sum(s["size"] for s in secs if s["name"].startswith(".text"))
    syms = list(symbols(data, secs))
    funcs = {n: size for n, _, size, typ in syms if typ == 2}
    addrs = {n: value & ~1 for n, value, _, typ in syms if typ == 2}
    by_addr = {a: n for n, a in addrs.items()}
    mapping = [(value & ~1, n[1]) for n, value, _, _ in syms if n in ("$t", "$d") or n.startswith(("$t.", "$d."))]
    stacks = stack_sizes(data, secs)
    print(f".text: {text} bytes ({text / 1024:.1f} KiB)")
    print(f"{'function':<28} {'bytes':>7} {'instrs':>7} {'div/sqrt':>8} {'stack':>6}  calls")
    totals = [0, 0]
    for name in exported:
        if name not in funcs:
            print(f"{name:<28} missing")
            continue
        instrs, slow, calls = 0, 0, {}
        for pc, hw, hw2 in code(data, secs, addrs[name], funcs[name], mapping):
            instrs += 1
            slow += is_slow_fp(hw, hw2)
            target = bl_target(pc, hw, hw2)
            if target is not None and target in by_addr:
                callee = short(by_addr[target])
                calls[callee] = calls.get(callee, 0) + 1
        stack = stacks.get(addrs[name])
        totals[0] += funcs[name]
        totals[1] += instrs
        called = ", ".join(f"{c} ×{k}" for c, k in sorted(calls.items())) or "-"
        print(f"{name:<28} {funcs[name]:>7} {instrs:>7} {slow:>8} {'-' if stack is None else stack:>6}  {called}")
    print(f"{'exported functions':<28} {totals[0]:>7} {totals[1]:>7}")
    others = sorted((size, n) for n, size in funcs.items() if n not in exported and n != "_start")
    def count(n):
        return sum(1 for _ in code(data, secs, addrs[n], funcs[n], mapping))
    print("other functions linked (bytes, instructions):",
          ", ".join(f"{short(n)} ({s}, {count(n)})" for s, n in others) or "none")
    bad = [n for n in funcs if n.startswith("__aeabi_d") or "panicking" in n or "unwind" in n.lower()
           or "fmt" in n or n.startswith("__aeabi_f2d") or n.startswith("__extendsfdf2")]
    missing = [n for n in exported if n not in funcs]
    if missing:
        print("exported functions missing from the image:", missing)
    if bad:
        print("forbidden symbols linked:", bad)
    if bad or missing:
        return 1
    print("no double-precision soft float, no panic machinery")
    return 0

if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2].split(",")))
