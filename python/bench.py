"""Speed of the Python bindings (issue 18, point 4). Run on an idle machine:

    python python/bench.py            # prints the numbers and whether the targets are met
    python python/bench.py --check    # exit code 1 when a target is missed

1. Per-call overhead of `inverse_dynamics` from Python (target <= 1.5 us): the time of one
   call with float64 arrays of shape (n,), minus the time the same model spends in Rust on
   one state (from the Rust loop below). Pinocchio's binding adds about 1 us.
2. A batched call over 10^5 states (target within 1.5x of the Rust loop): the time of
   `inverse_dynamics(Q, QD, QDD)` with (10^5, n) arrays against a plain Rust loop over the
   same states into a preallocated buffer (`Robot._rust_loop_inverse_dynamics`, timed inside
   Rust, no Python or numpy in the loop).

Each number is the best of several repetitions (the least disturbed one). The load average is
printed beside them: timings taken while other processes compete for the cores are not the
binding's speed.
"""

import argparse
import os
import sys
import timeit

import numpy as np

import robot_energy as re


def best(fn, number, repeat):
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robot", default="kr5_arc")
    ap.add_argument("--states", type=int, default=100_000)
    ap.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    args = ap.parse_args()

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    cores = os.cpu_count() or 1
    robot = re.Robot.load(args.robot)
    n = robot.dof
    rng = np.random.default_rng(1)
    q, qd, qdd = rng.uniform(-2.0, 2.0, (3, n))
    Q, QD, QDD = rng.uniform(-2.0, 2.0, (3, args.states, n))

    # The Rust loop: seconds for all states, best of 7.
    rust_batch = min(robot._rust_loop_inverse_dynamics(Q, QD, QDD) for _ in range(7))
    rust_one = rust_batch / args.states

    single = best(lambda: robot.inverse_dynamics(q, qd, qdd), 20_000, 7)
    overhead = single - rust_one
    batched = best(lambda: robot.inverse_dynamics(Q, QD, QDD), 1, 7)
    ratio = batched / rust_batch

    ok_overhead = overhead <= 1.5e-6
    ok_ratio = ratio <= 1.5
    print(f"robot {robot.name} ({robot.model} model), {n} joints")
    print(f"load average (1 min) {load:.2f} on {cores} cores", end="")
    if load > 0.5 * cores:
        print("  -- the machine is busy: these timings are not the binding's speed")
    else:
        print()
    print(f"inverse_dynamics, one state from Python: {single * 1e6:8.3f} us per call")
    print(f"  the model in Rust, per state:          {rust_one * 1e6:8.3f} us")
    print(
        f"  per-call overhead:                     {overhead * 1e6:8.3f} us  "
        f"(target <= 1.5 us: {'met' if ok_overhead else 'MISSED'})"
    )
    print(f"inverse_dynamics over {args.states} states:")
    print(f"  batched call from Python:              {batched * 1e3:8.3f} ms")
    print(f"  Rust loop:                             {rust_batch * 1e3:8.3f} ms")
    print(
        f"  ratio:                                 {ratio:8.3f}     "
        f"(target <= 1.5: {'met' if ok_ratio else 'MISSED'})"
    )
    if args.check and not (ok_overhead and ok_ratio):
        sys.exit(1)


if __name__ == "__main__":
    main()
