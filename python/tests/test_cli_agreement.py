"""The bindings give the command line's numbers and key names, on every shipped robot."""

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import robot_energy as re
from conftest import REPO, angles

SHIPPED = re.Robot.shipped()


def test_every_shipped_robot_is_listed(cli):
    # The registry the CLI takes names from is the one the bindings use.
    for name in SHIPPED:
        assert re.Robot.load(name).model == "generated"
        assert cli.run("inspect", name).returncode == 0
    assert "kr5_arc" in SHIPPED


def test_done_when_one_liner(cli):
    """The issue's done-when: the one-liner prints the CLI's number."""
    code = (
        "import robot_energy as re; "
        "print(re.Robot.load('kr5_arc').energy('start', 'goal', 1.5).energy_j)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.strip()
    doc = cli.json("energy", "kr5_arc", "--from", "start", "--to", "goal", "--duration", "1.5")
    assert float(out) == doc["energy_j"]
    assert out == repr(doc["energy_j"])


def motions(robot):
    poses = list(robot.poses)
    assert "start" in poses and "goal" in poses, poses
    return [("start", "goal")] + [(a, b) for a, b in zip(poses, poses[1:]) if a != b][:2]


@pytest.mark.parametrize("name", SHIPPED)
def test_energy_matches_cli(cli, name):
    robot = re.Robot.load(name)
    for a, b in motions(robot):
        for t in (0.8, 1.5, 3.0):
            py = robot.energy(a, b, t).to_dict()
            doc = cli.json(
                "energy", name, "--from", a, "--to", b, "--duration", repr(t), ok=(0, 1)
            )
            assert py == doc, (name, a, b, t)


@pytest.mark.parametrize(
    "options",
    [
        dict(profile="quintic"),
        dict(profile="scurve", jerk_fraction=0.3),
        dict(regen="none"),
        dict(regen=0.6),
        dict(accel_fraction=0.4, dc_link="per_drive"),
        dict(payload=2.5),
        dict(accel_fraction="limits"),
        dict(via=["home"]),
    ],
)
def test_energy_options_match_cli(cli, options):
    robot = re.Robot.load("kr5_arc")
    args = []
    for k, v in options.items():
        if k == "via":
            for p in v:
                args += ["--via", p]
        else:
            flag = "payload-mass" if k == "payload" else k.replace("_", "-")
            args += ["--" + flag, str(v)]
    p = cli.run(
        "energy", "kr5_arc", "--from", "start", "--to", "goal", "--duration", "1.7", *args,
        "--json", ok=(0, 1, 2),
    )
    if p.returncode == 2 or not p.stdout:
        # Bad input (exit 2) or no trajectory at all (exit 1 without a report): the CLI's
        # message, as the matching exception.
        error = re.InputError if p.returncode == 2 else re.InfeasibleError
        with pytest.raises(error) as info:
            robot.energy("start", "goal", 1.7, **options)
        assert str(info.value) == p.stderr.rstrip("\n")
        return
    assert robot.energy("start", "goal", 1.7, **options).to_dict() == json.loads(p.stdout)


def test_energy_by_angles_and_by_path(cli):
    """A file by path uses the numeric model, as the CLI does; angles work like poses."""
    path = REPO / "generated" / "robots" / "kr5_arc.yaml"
    robot = re.Robot.load(path)
    assert robot.model == "numeric"
    start, goal = robot.poses["start"], robot.poses["goal"]
    py = robot.energy(start, goal, 1.5).to_dict()
    doc = cli.json(
        "energy", str(path), "--from", angles(start), "--to", angles(goal),
        "--duration", "1.5",
    )
    assert py == doc
    # The generated and the numeric model agree closely (not bitwise: other arithmetic).
    gen = re.Robot.load("kr5_arc").energy("start", "goal", 1.5)
    assert abs(gen.energy_j - py["energy_j"]) <= 1e-9 * abs(gen.energy_j) + 1e-9


def test_infeasible_motion_is_a_result(cli):
    robot = re.Robot.load("kr5_arc")
    r = robot.energy("start", "goal", 0.2)
    assert not r.feasible and r.violations
    doc = cli.json(
        "energy", "kr5_arc", "--from", "start", "--to", "goal", "--duration", "0.2", ok=(1,)
    )
    assert r.to_dict() == doc
    assert r.reason == doc["reason"]
    assert [v.kind for v in r.violations] == [v["kind"] for v in doc["violations"]]


def test_attributes_are_the_dict(cli):
    r = re.Robot.load("kr5_arc").energy("start", "goal", 1.5)
    d = r.to_dict()
    for k, v in d.items():
        if k in ("drives", "violations"):
            continue
        assert getattr(r, k) == v, k
    for drive, dd in zip(r.drives, d["drives"]):
        for k, v in dd.items():
            assert getattr(drive, k) == v, k


@pytest.mark.parametrize("name", SHIPPED)
def test_sweep_matches_cli(cli, name):
    robot = re.Robot.load(name)
    s = robot.sweep("start", "goal", [0.5, 1.0, 1.5, 2.0], optimize=(0.5, 3.0))
    doc = cli.json(
        "sweep", name, "--from", "start", "--to", "goal", "--durations", "0.5,1,1.5,2",
        "--optimize", "0.5..3", ok=(0, 1),
    )
    assert s.to_dict() == doc
    assert list(s.duration_s) == [p["duration_s"] for p in doc["points"]]
    assert list(s.energy_j) == [p["energy_j"] for p in doc["points"]]


def test_paper_sweep_matches_cli(cli):
    robot = re.Robot.load("kr5_arc")
    s = robot.sweep("paper_start", "paper_goal", objective="drives", optimize_accel=True)
    doc = cli.json(
        "sweep", "kr5_arc", "--from", "paper_start", "--to", "paper_goal",
        "--objective", "drives", "--optimize-accel",
    )
    assert s.to_dict() == doc
    assert s.optimum is not None and s.accel_optimum is not None
    assert s.optimum.to_dict() == doc["optimum"]
    np.testing.assert_array_equal(s.total_j, [p["total_j"] for p in doc["points"]])


@pytest.mark.parametrize("name", SHIPPED)
def test_dynamics_match_cli(cli, name):
    robot = re.Robot.load(name)
    rng = np.random.default_rng(7)
    n = robot.dof
    for _ in range(3):
        q, qd, qdd = rng.uniform(-2, 2, (3, n))
        doc = cli.json(
            "dynamics", name, "--q", angles(q), "--qd", angles(qd), "--qdd", angles(qdd)
        )
        assert robot.mass_matrix(q).tolist() == doc["mass_matrix"]
        assert robot.coriolis_matrix(q, qd).tolist() == doc["coriolis_matrix"]
        assert robot.gravity(q).tolist() == doc["gravity"]
        assert robot.inverse_dynamics(q, qd, qdd).tolist() == doc["tau"]
        doc = cli.json(
            "dynamics", name, "--q", angles(q), "--qd", angles(qd), "--qdd", angles(qdd),
            "--payload-mass", "1.25",
        )
        assert robot.inverse_dynamics(q, qd, qdd, payload=1.25).tolist() == doc["tau"]


def test_simulation_matches_cli(cli):
    robot = re.Robot.load("planar2")
    sim = robot.simulate("start", "goal", 2.0)
    doc = cli.json(
        "simulate", "planar2", "--from", "start", "--to", "goal", "--duration", "2", ok=(0, 1)
    )
    assert sim.to_dict() == doc
    # Traces: one row per sample, one column per joint, ending at the goal.
    assert sim.q.shape == (len(sim.t), robot.dof) == sim.i_q.shape
    assert sim.bus_power.shape == sim.t.shape
    assert np.allclose(sim.q_ref[-1], robot.poses["goal"])
    assert abs(sim.energy_j - sim.algebraic_energy_j) <= 0.05 * abs(sim.algebraic_energy_j)
