#!/usr/bin/env python3
"""Instructions per call of every dynamics function, counted by valgrind's callgrind: a
noise-free complement to the Criterion timings on a shared machine.

    python3 benches/callgrind.py [K]      # K calls per function (default 2000)

Builds the dynamics bench (`cargo bench --no-run`), runs it in its `--instructions K ROBOT`
mode under `valgrind --tool=callgrind` once per robot, and divides each function's inclusive
instruction count by K. The generated and numeric models are counted through their
`RobotDynamics` trait methods (the generated ones include the slice-length checks and the copy
into the caller's slice, a few dozen instructions); CasADi through its exported C functions.
"""
import os
import re
import subprocess
import sys
import tempfile

from bench_exe import dynamics_bench

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBOTS = {"kr5_arc": "Kr5Arc", "panda": "Panda"}
TRAIT_FNS = ["mass_matrix", "coriolis_matrix", "gravity", "inverse_dynamics", "forward_kinematics",
             "tcp_velocity"]
CASADI_FNS = {"B": "mass_matrix", "C": "coriolis_matrix", "g": "gravity", "tau": "inverse_dynamics",
              "tau_rnea": "inverse_dynamics (RNEA)"}


def inclusive(exe, k, robot):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "cg.out")
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", exe,
                        "--instructions", str(k), robot], check=True, capture_output=True)
        ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out],
                             check=True, capture_output=True, text=True).stdout
    costs = {}
    for line in ann.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\([^)]*\)\s+(.*)$", line) or re.match(r"\s*([\d,]+)\s+(.*)$", line)
        if m:
            name = m.group(2).split(":", 1)[-1].strip() if ":" in m.group(2) else m.group(2).strip()
            name = re.sub(r"\s*\[.*\]$", "", name)
            costs[name] = costs.get(name, 0) + int(m.group(1).replace(",", ""))
    return costs


def find(costs, pattern):
    hits = [v for n, v in costs.items() if re.search(pattern, n)]
    return max(hits) if hits else None


def main():
    k = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    exe = dynamics_bench()
    print(f"callgrind, {k} calls per function; instructions per call\n")
    print(f"{'robot':<9}{'function':<26}{'generated':>11}{'numeric':>11}{'casadi_c':>11}{'casadi_rnea':>13}")
    for robot, ty in ROBOTS.items():
        c = inclusive(exe, k, robot)
        for f in TRAIT_FNS:
            gen = find(c, rf"<robot_generated::{ty} as robot_core::RobotDynamics>::{f}$")
            num = find(c, rf"<robot_spec::numeric::NumericModel as robot_core::RobotDynamics>::{f}$")
            cas = {v: find(c, rf"^casadi_{robot}_{kk}$") for kk, v in CASADI_FNS.items()}
            row = [gen, num, cas.get(f)]
            rnea = cas.get("inverse_dynamics (RNEA)") if f == "inverse_dynamics" else None
            fmt = lambda x, w: f"{x / k:>{w}.0f}" if x else f"{'-':>{w}}"
            print(f"{robot:<9}{f:<26}{fmt(row[0], 11)}{fmt(row[1], 11)}{fmt(row[2], 11)}{fmt(rnea, 13)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
