#!/usr/bin/env python3
"""Stack frame sizes and stack traffic of the generated functions, read from the assembly of
the release-built dynamics bench (where they are compiled exactly as a user's release build
compiles them), next to CasADi's C functions in the same binary.

    python3 benches/stack_frames.py

For each function: the frame (pushes + every `sub rsp, N` of the prologue, including the
4 KiB stack-probe steps, + the return address), the instruction count, and how many
instructions read or write the stack (`[rsp+...]`), i.e. spills and reloads, since the big
straight-line functions are load/store bound. A trait method whose body was not inlined is
followed into the inherent function it calls.
"""
import re
import subprocess
import sys
import os

from bench_exe import dynamics_bench

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def functions(exe):
    asm = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-M", "intel", "-C", exe],
                         check=True, capture_output=True, text=True).stdout
    body, cur = {}, None
    for line in asm.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if m:
            cur = m.group(1)
            body[cur] = []
        elif cur and "\t" in line:
            body[cur].append(line.split("\t", 1)[-1].strip())
    return body


def frame(lines):
    size, seen_sub = 8, False
    for ins in lines[:40]:
        if ins.startswith("push "):
            size += 8
        elif m := re.match(r"sub\s+rsp,(0x[0-9a-f]+|\d+)$", ins):
            size += int(m.group(1), 0)
            seen_sub = True
        elif seen_sub and not ins.startswith("mov    QWORD PTR [rsp],0x0"):
            break
    return size


def stats(body, name):
    lines = body[name]
    callee = None
    if len(lines) < 400:  # a thin wrapper: follow the call into the inherent function
        for ins in lines:
            m = re.match(r"(call|jmp)\s+[0-9a-f]+ <(.*)>$", ins)
            if m and m.group(2) in body and len(body[m.group(2)]) > len(lines):
                callee = m.group(2)
    own = frame(lines)
    total_frame = own + (frame(body[callee]) if callee else 0)
    src = body[callee] if callee else lines
    stack_ops = sum(1 for i in src if "[rsp" in i and not i.startswith(("push", "pop")))
    return total_frame, len(src), stack_ops, callee


def main():
    body = functions(dynamics_bench())
    print(f"{'function':<62}{'frame B':>9}{'insns':>8}{'[rsp] ops':>11}")
    for ty, robot in (("Kr5Arc", "kr5_arc"), ("Panda", "panda")):
        for f in ["mass_matrix", "coriolis_matrix", "gravity", "inverse_dynamics", "forward_kinematics",
                  "tcp_velocity", "inverse_dynamics_derivatives", "pmsm_derivatives"]:
            name = f"<robot_generated::{ty} as robot_core::RobotDynamics>::{f}"
            if name not in body:
                continue
            fr, n, sp, callee = stats(body, name)
            print(f"{'generated ' + robot + ' ' + f:<62}{fr:>9}{n:>8}{sp:>11}")
        for k in ["B", "C", "g", "tau", "tau_rnea"]:
            name = f"casadi_{robot}_{k}"
            if name in body:
                fr, n, sp, callee = stats(body, name)
                print(f"{'casadi   ' + robot + ' ' + k:<62}{fr:>9}{n:>8}{sp:>11}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
