"""Pinocchio's answers for URDF robots: committed fixtures for `cargo test`, and a direct
check of the robot-energy CLI on any URDF.

Pinocchio (`pip install pin`) parses the URDF itself (`pinocchio.buildModelFromUrdf`: every
movable joint, fixed joints merged), gravity -9.81 along the root's z. Per seeded random state
it gives

- `tau`: rnea(q, qd, qdd);
- `mass_matrix`: crba(q), made symmetric;
- `gravity_torque`: computeGeneralizedGravity(q);
- `coriolis_qd`: nonLinearEffects(q, qd) - gravity (the Coriolis and centrifugal torque
  `C(q, qd) qd`, the same for every valid factorisation of `C`);
- `tip_pose`: the tip frame's placement (updateFramePlacements), 4 x 4;
- `dtau_dq`, `dtau_dqd`: computeRNEADerivatives(q, qd, qdd), rows the torques;
- `dqdd_dq`, `dqdd_dqd`, `dqdd_dtau`: computeABADerivatives(q, qd, tau) (the forward
  dynamics at this state's `tau`, whose acceleration is `qdd`), rows the accelerations.

    python tools/urdf/pinocchio_check.py fixtures
        writes tests/fixtures/urdf/pinocchio_{ur5,panda,prismatic_arm}.json
    python tools/urdf/pinocchio_check.py check FILE.urdf [--tip LINK] [--bin target/debug/robot-energy]
        runs `robot-energy dynamics FILE --q .. --qd .. --qdd .. --json` and `fk` on random
        states and prints the largest differences from Pinocchio.
"""

import argparse
import json
import pathlib
import subprocess
import sys

import numpy as np
import pinocchio as pin

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHIPPED = [
    ("ur5", "generated/robots/urdf/ur5.urdf", "tool0"),
    ("panda", "generated/robots/urdf/panda.urdf", "panda_hand_tcp"),
    # Not shipped: a made-up arm with prismatic joints (skewed axes, a continuous joint).
    ("prismatic_arm", "tests/fixtures/urdf/prismatic_arm.urdf", "tool"),
]
SAMPLES = 8


def model_of(path: pathlib.Path):
    model = pin.buildModelFromUrdf(str(path))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    return model, model.createData()


def states(model, seed: int, count: int):
    rng = np.random.default_rng(seed)
    n = model.nv
    for _ in range(count):
        yield (
            rng.uniform(-np.pi, np.pi, n),
            rng.uniform(-2.0, 2.0, n),
            rng.uniform(-5.0, 5.0, n),
        )


def configuration(model, angles):
    """Pinocchio's q for joint angles: a continuous joint is stored as (cos, sin)."""
    q = []
    for j in model.joints[1:]:
        a = angles[j.idx_v : j.idx_v + j.nv]
        if j.nq == 2 * j.nv:
            q.extend([np.cos(a[0]), np.sin(a[0])])
        else:
            q.extend(a)
    return np.array(q)


def answers(model, data, tip: str, angles, qd, qdd):
    q = configuration(model, angles)
    tau = pin.rnea(model, data, q, qd, qdd).copy()
    b = pin.crba(model, data, q)
    b = np.triu(b) + np.triu(b, 1).T
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    nle = pin.nonLinearEffects(model, data, q, qd).copy()
    dtau_dq, dtau_dqd, _ = (x.copy() for x in pin.computeRNEADerivatives(model, data, q, qd, qdd))
    dqdd_dq, dqdd_dqd, dqdd_dtau = (
        x.copy() for x in pin.computeABADerivatives(model, data, q, qd, tau)
    )
    dqdd_dtau = np.triu(dqdd_dtau) + np.triu(dqdd_dtau, 1).T
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    pose = data.oMf[model.getFrameId(tip)].homogeneous
    return {
        "q": angles.tolist(),
        "qd": qd.tolist(),
        "qdd": qdd.tolist(),
        "tau": tau.tolist(),
        "mass_matrix": b.tolist(),
        "gravity_torque": g.tolist(),
        "coriolis_qd": (nle - g).tolist(),
        "tip_pose": pose.tolist(),
        "dtau_dq": dtau_dq.tolist(),
        "dtau_dqd": dtau_dqd.tolist(),
        "dqdd_dq": dqdd_dq.tolist(),
        "dqdd_dqd": dqdd_dqd.tolist(),
        "dqdd_dtau": dqdd_dtau.tolist(),
    }


def fixtures() -> None:
    out = ROOT / "tests" / "fixtures" / "urdf"
    out.mkdir(parents=True, exist_ok=True)
    for seed, (name, rel, tip) in enumerate(SHIPPED):
        model, data = model_of(ROOT / rel)
        doc = {
            "source": "tools/urdf/pinocchio_check.py fixtures",
            "pinocchio": pin.__version__,
            "urdf": rel,
            "tip": tip,
            "joints": [model.names[i] for i in range(1, model.njoints)],
            "samples": [
                answers(model, data, tip, *s) for s in states(model, 1000 + seed, SAMPLES)
            ],
        }
        (out / f"pinocchio_{name}.json").write_text(json.dumps(doc, indent=1) + "\n")
        print(f"wrote {out / f'pinocchio_{name}.json'}")


def run(binary: str, args):
    p = subprocess.run([binary, *args], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)}: {p.stderr}")
    return json.loads(p.stdout)


def vec(v) -> str:
    return ",".join(repr(float(x)) for x in v)


def check(path: str, tip, binary: str, count: int) -> None:
    model, data = model_of(pathlib.Path(path))
    tip_args = ["--tip", tip] if tip else []
    worst = {}
    for q, qd, qdd in states(model, 7, count):
        ref = answers(model, data, tip or model.frames[-1].name, q, qd, qdd)
        d = run(
            binary,
            ["dynamics", path, "--q", vec(q), "--qd", vec(qd), "--qdd", vec(qdd), "--json", *tip_args],
        )
        ours = {
            "tau": np.array(d["tau"]),
            "mass_matrix": np.array(d["mass_matrix"]),
            "gravity_torque": np.array(d["gravity"]),
        }
        for k, v in ours.items():
            diff = float(np.max(np.abs(v - np.array(ref[k]))))
            worst[k] = max(worst.get(k, 0.0), diff)
        if tip:
            f = run(binary, ["fk", path, "--q", vec(q), "--json", *tip_args])
            diff = float(np.max(np.abs(np.array(f["transform"]) - np.array(ref["tip_pose"]))))
            worst["tip_pose"] = max(worst.get("tip_pose", 0.0), diff)
    print(f"{path}: {model.nv} joints, {count} states, largest |ours - Pinocchio|:")
    for k, v in worst.items():
        print(f"  {k:16} {v:.2e}")


def main() -> None:
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("fixtures")
    c = sub.add_parser("check")
    c.add_argument("urdf")
    c.add_argument("--tip")
    c.add_argument("--bin", default=str(ROOT / "target" / "debug" / "robot-energy"))
    c.add_argument("--count", type=int, default=20)
    a = ap.parse_args()
    if a.cmd == "fixtures":
        fixtures()
    else:
        check(a.urdf, a.tip, a.bin, a.count)


if __name__ == "__main__":
    main()
