#!/usr/bin/env python3
"""Instructions per kernel call, from callgrind: runs `instructions <kernel> <n>` at two call
counts and divides the difference in total instructions by the difference in calls, so process
start-up and set-up cancel. Counts include the loop and the argument copies (a few
instructions). Usage: python3 bench/callgrind.py [kernel ...] (build first:
cargo build --release -p leg-bench --bin instructions)."""
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "instructions")
KERNELS = ["inverse_dynamics_derived", "inverse_dynamics_paper", "forward_dynamics_derived",
           "forward_dynamics_paper", "mass_matrix_paper", "mass_matrix_derived", "foot_position_paper",
           "foot_jacobian_derived", "inverse_kinematics", "reference_rnea", "dynibo_rnea", "dynibo_crba",
           "dynibo_aba", "k_inverse_kinematics"]
LOW, HIGH = 1000, 3000

def total(kernel, calls):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        run = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", BIN, kernel, str(calls)],
                             capture_output=True, text=True, check=True)
        m = re.search(r"Collected : (\d+)", run.stderr)
        if not m:
            sys.exit(f"no instruction count in callgrind's output:\n{run.stderr}")
        return int(m.group(1))

def main(kernels):
    if not os.path.exists(BIN):
        sys.exit(f"{BIN} missing: cargo build --release -p leg-bench --bin instructions")
    print(f"{'kernel':<28} {'instructions per call':>22}")
    for k in kernels:
        per_call = (total(k, HIGH) - total(k, LOW)) / (HIGH - LOW)
        print(f"{k:<28} {per_call:>22.0f}")

if __name__ == "__main__":
    main(sys.argv[1:] or KERNELS)
