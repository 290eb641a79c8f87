"""Recorded motions, cell programs and URDF robots from Python: the command line's numbers."""

import math

import numpy as np
import pytest

import robot_energy as re
from conftest import REPO


def write_log(path, robot, seconds=1.0, rate=500.0, power=None):
    """A smooth motion of every joint, sampled at `rate` Hz, as the recorded CSV format."""
    t = np.arange(0.0, seconds + 0.5 / rate, 1.0 / rate)
    names = robot.joint_names
    cols = {"t": t}
    for k, n in enumerate(names):
        cols[f"q_{n}"] = 0.2 * (k + 1) * (1.0 - np.cos(math.pi * t / seconds)) / 2.0
    if power is not None:
        cols["power_w"] = power(t)
    keys = list(cols)
    with open(path, "w") as f:
        f.write(",".join(keys) + "\n")
        for i in range(len(t)):
            f.write(",".join(repr(float(cols[k][i])) for k in keys) + "\n")
    return path


def test_recorded_energy_equals_the_cli(cli, tmp_path):
    robot = re.Robot.load("kr5_arc")
    log = write_log(tmp_path / "log.csv", robot, power=lambda t: 300.0 + 10.0 * t)
    r = robot.energy_recorded(log)
    doc = cli.json("energy", "kr5_arc", "--trajectory", str(log))
    got = r.to_dict()
    # The file name is as given on each side; every other key is the CLI's.
    assert got["trajectory"].pop("file") == str(log)
    doc["trajectory"].pop("file")
    assert got == doc
    assert r.energy_j == doc["energy_j"]
    assert r.comparison["power"]["measured_j"] == doc["comparison"]["power"]["measured_j"]
    assert r.t.shape == r.power_w.shape == r.tcp_speed_mps.shape
    assert np.all(np.isfinite(r.power_w))


def test_recorded_errors_name_the_file_and_line(tmp_path):
    robot = re.Robot.load("planar2")
    log = tmp_path / "bad.csv"
    log.write_text("t,q_j1,q_j2\n0,0,0\n0.1,nan,0\n0.2,0,0\n")
    with pytest.raises(re.InputError) as e:
        robot.energy_recorded(log)
    assert "bad.csv" in str(e.value)
    with pytest.raises(re.InputError):
        robot.energy_recorded(write_log(tmp_path / "ok.csv", robot), window=4)


def test_program_equals_the_cli(cli):
    program = REPO / "examples" / "cell" / "pick_and_place.yaml"
    r = re.run_program(program, pareto_points=5)
    doc = cli.json("program", str(program), "--pareto-points", "5")
    assert r.to_dict() == doc
    assert r.fastest_cycle_s == doc["min_cycle_time_s"]
    assert r.optimized_total_j == doc["optimized"]["total_j"]
    assert r.pareto == [(p["cycle_time_s"], p["total_j"]) for p in doc["pareto"]]


def test_program_errors(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("robots: 3\n")
    with pytest.raises(re.SpecError) as e:
        re.run_program(bad)
    assert e.value.file.endswith("bad.yaml")
    with pytest.raises(re.InputError):
        re.run_program(REPO / "examples" / "cell" / "pick_and_place.yaml", pareto_points=1)


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_urdf_dynamics_equal_the_cli(cli, name):
    path = REPO / "generated" / "robots" / "urdf" / f"{name}.urdf"
    robot = re.Robot.load(path)
    assert robot.model == "numeric"
    n = robot.dof
    q = [0.1 * (k + 1) for k in range(n)]
    qd = [0.2 - 0.05 * k for k in range(n)]
    qdd = [0.3 * (-1) ** k for k in range(n)]
    text = lambda v: ",".join(repr(x) for x in v)
    doc = cli.json("dynamics", str(path), "--q", text(q), "--qd", text(qd), "--qdd", text(qdd))
    tau = robot.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(tau, doc["tau"], rtol=1e-12, atol=1e-12)


def test_urdf_options(tmp_path):
    path = REPO / "generated" / "robots" / "urdf" / "panda.urdf"
    with pytest.raises(re.InputError):
        re.Robot.load(path, off_chain="keep")
    with pytest.raises(re.InputError):
        re.Robot.load("kr5_arc", tip="tool0")
    with pytest.raises(re.SpecError):
        re.Robot.load(path, tip="no_such_link")
