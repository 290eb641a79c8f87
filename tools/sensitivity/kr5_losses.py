#!/usr/bin/env python3
"""One-at-a-time sensitivity of the shipped KR 5 arc's drive energy to its loss parameters.

Each case changes one group of numbers in generated/robots/kr5_arc.yaml (or one CLI option),
writes the changed file to a temporary folder, runs `robot-energy energy <file> ... --json` on
the paper's motion (paper_start -> paper_goal) and on the default motion (start -> goal), and
prints the drives' energy (`energy_j`, regeneration `net` unless the case says otherwise) with
its change from the shipped file, as a Markdown table.

    cargo build --release
    python3 tools/sensitivity/kr5_losses.py [--bin target/release/robot-energy] [--durations 1.3,1.5,2]

Needs PyYAML (tools/casadi/requirements.txt). The changed files lose the YAML comments; the
numbers are read and written unchanged apart from the case's own change.
"""
import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# The gear ratios of earlier releases, sized by speed only (628.3 rad/s / qd_max).
SPEED_SIZED_RATIOS = [233.76, 233.76, 157.89, 104.96, 93.75, 49.93]


def each_joint(g):
    return lambda r: [g(j) for j in r["joints"]]


def scale_friction(k):
    def g(j):
        j["friction"] = {key: v * k for key, v in j["friction"].items()}
    return each_joint(g)


def ideal_gears(r):
    for j in r["joints"]:
        j["drive"]["gear_efficiency"] = 1.0
        j["drive"]["gear_efficiency_backward"] = 1.0


def symmetric_gears(r):
    for j in r["joints"]:
        j["drive"]["gear_efficiency_backward"] = j["drive"]["gear_efficiency"]


def windings(t):
    return each_joint(lambda j: j["drive"]["motor"].__setitem__("winding_temperature", t))


def no_inverters(r):
    for j in r["joints"]:
        del j["drive"]["inverter"]


def switching(f):
    return each_joint(lambda j: j["drive"]["inverter"].__setitem__("switching_frequency", f))


def ideal_supply(r):
    r["cabinet"]["supply_efficiency"] = 1.0


def speed_sized(r):
    for j, n in zip(r["joints"], SPEED_SIZED_RATIOS):
        j["drive"]["gear_ratio"] = n


def loss_free(r):
    scale_friction(0.0)(r)
    ideal_gears(r)
    windings(20.0)(r)
    no_inverters(r)
    ideal_supply(r)


CASES = [
    ("shipped file", None, []),
    ("regen none (shared link)", None, ["--regen", "none"]),
    ("regen none, per-drive links", None, ["--regen", "none", "--dc-link", "per_drive"]),
    ("no joint friction", scale_friction(0.0), []),
    ("joint friction x0.5", scale_friction(0.5), []),
    ("joint friction x2", scale_friction(2.0), []),
    ("gear efficiency 1", ideal_gears, []),
    ("gear backward = forward", symmetric_gears, []),
    ("windings at 20 C", windings(20.0), []),
    ("windings at 100 C", windings(100.0), []),
    ("no inverter loss", no_inverters, []),
    ("inverter at 4 kHz", switching(4000.0), []),
    ("inverter at 16 kHz", switching(16000.0), []),
    ("supply efficiency 1", ideal_supply, []),
    ("speed-sized gear ratios", speed_sized, []),
    ("all drive-chain losses off", loss_free, []),
    ("all losses off, regen none", loss_free, ["--regen", "none"]),
]
MOTIONS = [("paper", ["--from", "paper_start", "--to", "paper_goal"]), ("start-goal", [])]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "target/release/robot-energy"))
    ap.add_argument("--durations", default="1.3,1.5,2")
    args = ap.parse_args()
    durations = [float(x) for x in args.durations.split(",")]
    with open(os.path.join(ROOT, "generated/robots/kr5_arc.yaml")) as f:
        base = yaml.safe_load(f)
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "kr5_arc.yaml")
        for name, change, options in CASES:
            robot = copy.deepcopy(base)
            if change is not None:
                change(robot)
            with open(path, "w") as f:
                yaml.safe_dump(robot, f, sort_keys=False)
            row = []
            for _, motion in MOTIONS:
                for t in durations:
                    run = subprocess.run(
                        [args.bin, "energy", path, *motion, "--duration", repr(t), "--json", *options],
                        capture_output=True, text=True)
                    if run.returncode not in (0, 1):
                        sys.exit(f"{name}: {run.stderr.strip()}")
                    d = json.loads(run.stdout)
                    row.append((d["energy_j"], d["feasible"]))
            results.append((name, row))
    cols = [f"{m} {t:g} s" for m, _ in MOTIONS for t in durations]
    print("| case | " + " | ".join(cols) + " |")
    print("|---" * (1 + len(cols)) + "|")
    shipped = results[0][1]
    for name, row in results:
        cells = [
            f"{e:.1f} ({100 * (e - e0) / e0:+.0f} %)" + ("" if ok else ", infeasible")
            for (e, ok), (e0, _) in zip(row, shipped)
        ]
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
