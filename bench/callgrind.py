#!/usr/bin/env python3
"""Instructions per kernel call, from callgrind: runs `instructions <kernel> <n>` and counts only
inside its `repeat` loop (`--toggle-collect`), so set-up, which varies from run to run (hash
seeds), does not enter; the count per call includes the loop and the argument copies (a few
instructions). Usage: python3 bench/callgrind.py [kernel ...] (build first:
cargo build --release -p leg-bench --bin instructions)."""
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "instructions")
CALLS = 2000

def per_call(kernel):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        run = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                              "--toggle-collect=instructions::repeat*", BIN, kernel, str(CALLS)],
                             capture_output=True, text=True, check=True)
        m = re.search(r"Collected : (\d+)", run.stderr)
        if not m:
            sys.exit(f"no instruction count in callgrind's output:\n{run.stderr}")
        return int(m.group(1)) / CALLS

def main(kernels):
    if not os.path.exists(BIN):
        sys.exit(f"{BIN} missing: cargo build --release -p leg-bench --bin instructions")
    print(f"{'kernel':<28} {'instructions per call':>22}")
    for k in kernels:
        print(f"{k:<28} {per_call(k):>22.0f}")

if __name__ == "__main__":
    every = subprocess.run([BIN, "--list"], capture_output=True, text=True, check=True).stdout.split() \
        if os.path.exists(BIN) else []
    main(sys.argv[1:] or every)
