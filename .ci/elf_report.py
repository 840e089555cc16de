#!/usr/bin/env python3
"""Report on the firmware ELF (32-bit ARM): .text size, the size of each exported kernel
function, and proof of what is *not* linked: no double-precision soft float (__aeabi_d*),
no panic machinery (core::panicking, unwinding, formatting). Standard library only, since CI
has no ARM binutils. Exits non-zero when a forbidden symbol is present."""
import struct
import sys

def sections(data):
    shoff, = struct.unpack_from("<I", data, 0x20)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x2E)
    out = []
    for i in range(shnum):
        name, typ, flags, addr, off, size, link, info, align, entsize = struct.unpack_from(
            "<IIIIIIIIII", data, shoff + i * shentsize)
        out.append(dict(name=name, type=typ, off=off, size=size, link=link, entsize=entsize))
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
        yield data[strtab["off"] + name:end].decode(errors="replace"), size, info & 0xF

def main(path, exported):
    data = open(path, "rb").read()
    assert data[:4] == b"\x7fELF" and data[4] == 1, "not a 32-bit ELF"
    secs = sections(data)
    text = sum(s["size"] for s in secs if s["name"].startswith(".text"))
    syms = list(symbols(data, secs))
    funcs = {n: size for n, size, typ in syms if typ == 2}
    print(f".text: {text} bytes ({text / 1024:.1f} KiB)")
    print(f"{'function':<28} {'bytes':>7}")
    for name in exported:
        print(f"{name:<28} {funcs.get(name, 0):>7}")
    others = sorted((size, n) for n, size in funcs.items() if n not in exported and n != "_start")
    print("other functions linked:", ", ".join(f"{n} ({s})" for s, n in others) or "none")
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
