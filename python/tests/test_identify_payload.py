"""Identification, excitation and full payloads from Python: the command line's documents."""

import csv

import numpy as np
import pytest

import robot_energy as re
from conftest import REPO

NOMINAL = REPO / "tests" / "fixtures" / "recorded" / "panda_drives.yaml"
LOG = REPO / "tests" / "fixtures" / "recorded" / "panda_excite.csv"


def test_identify_equals_the_cli(cli, tmp_path):
    out_cli = tmp_path / "cli.yaml"
    out_py = tmp_path / "py.yaml"
    doc = cli.json("identify", str(NOMINAL), str(LOG), "--out", str(out_cli))
    robot = re.Robot.load(NOMINAL)
    r = robot.identify(str(LOG), out=out_py)
    got = r.to_dict()
    # Where each side wrote its file; every other key is the command line's.
    assert got.pop("out") == str(out_py)
    assert doc.pop("out") == str(out_cli)
    assert got == doc
    assert r.parameters == doc["parameters"]
    assert r.rigid == doc["rigid"] and r.power == doc["power"]
    assert r.logs == doc["logs"] and r.notes == doc["notes"]
    # The same calibrated description, written and as text.
    assert out_py.read_text() == out_cli.read_text() == r.yaml
    calibrated = r.robot()
    e = calibrated.energy("start", "goal", 2.0)
    assert e.energy_j == cli.json(
        "energy", str(out_cli), "--from", "start", "--to", "goal", "--duration", "2"
    )["energy_j"]
    # A list of logs, and no output file.
    r2 = robot.identify([LOG])
    assert r2.out is None and r2.to_dict()["parameters"] == doc["parameters"]


def test_identify_a_urdf_arm_equals_the_cli(cli, tmp_path):
    """A UR5 whose arm comes from a URDF: the calibrated URDF beside the YAML, as the CLI."""
    nominal = REPO / "tests" / "fixtures" / "recorded" / "ur5_drives.yaml"
    robot = re.Robot.load(nominal)
    e = robot.excite(4.0, 3, iterations=5)
    tau = robot.inverse_dynamics(e.q, e.qd, e.qdd)
    log = tmp_path / "ur5.csv"
    with open(log, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t"] + [f"{k}_{j}" for j in robot.joint_names for k in ("q", "tau")])
        for i, t in enumerate(e.t):
            w.writerow([repr(float(t))] + [repr(float(x)) for j in range(robot.dof) for x in (e.q[i, j], tau[i, j])])
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    out_cli, out_py = tmp_path / "cli" / "cal.yaml", tmp_path / "py" / "cal.yaml"
    doc = cli.json("identify", str(nominal), str(log), "--out", str(out_cli))
    r = robot.identify(log, out=out_py)
    got = r.to_dict()
    assert got.pop("out") == r.out == str(out_py) and doc.pop("out") == str(out_cli)
    assert got.pop("out_urdf") == r.out_urdf == str(out_py.with_suffix(".urdf"))
    assert doc.pop("out_urdf") == str(out_cli.with_suffix(".urdf"))
    assert got == doc
    assert out_py.read_text() == out_cli.read_text() == r.yaml
    assert "urdf:" in r.yaml
    assert out_py.with_suffix(".urdf").read_text() == out_cli.with_suffix(".urdf").read_text() == r.urdf
    # The calibrated robot loads from the written pair and equals the returned one.
    q = e.q[5]
    np.testing.assert_array_equal(
        re.Robot.load(out_py).mass_matrix(q), r.robot().mass_matrix(q)
    )
    # A DH robot has no URDF.
    assert robot.identify(log).urdf is not None
    assert re.Robot.load(NOMINAL).identify(LOG).urdf is None
    # The URDF beside the output may not overwrite an input either: here the nominal's own.
    arm = tmp_path / "arm"
    arm.mkdir()
    (arm / "ur5.urdf").write_text((REPO / "generated" / "robots" / "urdf" / "ur5.urdf").read_text())
    (arm / "nominal.yaml").write_text(
        nominal.read_text().replace("urdf: ../../../generated/robots/urdf/ur5.urdf", "urdf: ur5.urdf")
    )
    with pytest.raises(re.InputError) as err:
        re.Robot.load(arm / "nominal.yaml").identify(log, out=arm / "ur5.yaml")
    assert "the URDF written beside it" in str(err.value) and "input" in str(err.value)
    assert (arm / "ur5.urdf").read_text() == (REPO / "generated" / "robots" / "urdf" / "ur5.urdf").read_text()


def test_identify_errors(tmp_path):
    robot = re.Robot.load(NOMINAL)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,q_nope\n0,1\n")
    with pytest.raises(re.InputError) as e:
        robot.identify(bad)
    assert "bad.csv" in str(e.value)
    with pytest.raises(re.InputError):
        robot.identify(LOG, min_speed=-1.0)
    with pytest.raises(re.InputError):
        robot.identify(LOG, stride=0)
    with pytest.raises(TypeError):
        robot.identify(3)
    # The output may not overwrite an input.
    with pytest.raises(re.InputError) as e:
        robot.identify(LOG, out=LOG)
    assert "input" in str(e.value)


def test_excite_equals_the_cli(cli, tmp_path):
    args = ["--duration", "4", "--harmonics", "3", "--iterations", "5"]
    out_cli = tmp_path / "cli.csv"
    out_py = tmp_path / "py.csv"
    doc = cli.json("excite", str(NOMINAL), *args, "--out", str(out_cli))
    robot = re.Robot.load(NOMINAL)
    e = robot.excite(4.0, 3, iterations=5, out=out_py)
    got = e.to_dict()
    assert got.pop("out") == str(out_py)
    assert doc.pop("out") == str(out_cli)
    assert got == doc
    assert e.condition_number == doc["condition_number"]
    assert out_py.read_text() == out_cli.read_text()
    # The arrays are the CSV's rows, bit for bit.
    with open(out_cli) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], np.array(rows[1:], dtype=float)
    n = robot.dof
    assert e.q.shape == e.qd.shape == e.qdd.shape == (len(body), n)
    assert e.t.dtype == np.float64 and np.array_equal(e.t, body[:, 0])
    for j, name in enumerate(robot.joint_names):
        for arr, prefix in [(e.q, "q_"), (e.qd, "qd_"), (e.qdd, "qdd_")]:
            col = head.index(prefix + name)
            assert np.array_equal(arr[:, j], body[:, col]), prefix + name
    # Starts at rest.
    assert np.all(e.qd[0] == 0.0) or np.allclose(e.qd[0], 0.0, atol=1e-12)
    with pytest.raises(re.InputError):
        robot.excite(4.0, 1)
    with pytest.raises(re.InputError):
        robot.excite(4.0, 3, rate=0.0)
    assert robot.excite(4.0, 3, iterations=5).out is None


KR5 = REPO / "generated" / "robots" / "kr5_arc.yaml"


def payload_file(tmp_path, payload_yaml):
    """The shipped KR 5 arc file (which has no payload) with `payload_yaml` as its payload."""
    text = KR5.read_text()
    assert not any(line.startswith("payload:") for line in text.splitlines())
    path = tmp_path / "kr5_payload.yaml"
    path.write_text(text.rstrip("\n") + "\npayload: " + payload_yaml + "\n")
    return path


PAYLOAD = {
    "mass": 4.0,
    "com": [0.01, -0.02, 0.08],
    "inertia": {"xx": 0.02, "yy": 0.03, "zz": 0.015, "xy": 0.001, "xz": 0.0, "yz": -0.002},
}
PAYLOAD_YAML = (
    "{mass: 4.0, com: [0.01, -0.02, 0.08], inertia: {xx: 0.02, yy: 0.03, zz: 0.015, "
    "xy: 0.001, xz: 0.0, yz: -0.002}}"
)


def test_a_full_payload_equals_the_description_payload(cli, tmp_path):
    path = payload_file(tmp_path, PAYLOAD_YAML)
    with_payload = re.Robot.load(path)
    plain = re.Robot.load(KR5)
    assert with_payload.payload_mass == 4.0 and plain.payload_mass == 0.0
    # Energy: the dict on the payload-free file is the file with that payload.
    doc = cli.json("energy", str(path), "--from", "start", "--to", "goal", "--duration", "1.5")
    got = plain.energy("start", "goal", 1.5, payload=PAYLOAD).to_dict()
    assert got["energy_j"] == pytest.approx(doc["energy_j"], rel=1e-12)
    assert got["copper_j"] == pytest.approx(doc["copper_j"], rel=1e-12)
    # Dynamics: the same, and the inertia and centre of mass matter.
    q = with_payload.poses["start"]
    qd = np.linspace(0.1, 0.6, 6)
    qdd = np.linspace(-1.0, 1.0, 6)
    a = plain.inverse_dynamics(q, qd, qdd, payload=PAYLOAD)
    b = with_payload.inverse_dynamics(q, qd, qdd)
    assert np.allclose(a, b, rtol=1e-12, atol=1e-12)
    point = plain.inverse_dynamics(q, qd, qdd, payload={"mass": 4.0})
    assert not np.allclose(a, point, rtol=1e-6)
    np.testing.assert_allclose(
        plain.mass_matrix(q, payload=PAYLOAD), with_payload.mass_matrix(q), rtol=1e-12, atol=1e-12
    )
    # A batch takes the same payload.
    batch = plain.gravity(np.stack([q, q]), payload=PAYLOAD)
    assert np.allclose(batch[1], with_payload.gravity(q), rtol=1e-12, atol=1e-12)


def test_payload_errors():
    robot = re.Robot.load("kr5_arc")
    q = robot.poses["start"]
    with pytest.raises(re.InputError) as e:
        robot.gravity(q, payload={"mas": 1.0})
    assert "did you mean `mass`" in str(e.value)
    with pytest.raises(re.InputError) as e:
        robot.gravity(q, payload={"com": [0, 0, 0]})
    assert "missing key `mass`" in str(e.value)
    with pytest.raises(re.InputError):
        robot.gravity(q, payload={"mass": 1.0, "com": [0, 0]})
    with pytest.raises(re.InputError):
        robot.gravity(q, payload={"mass": 1.0, "inertia": {"xx": -1.0}})
    with pytest.raises(re.InputError) as e:
        robot.gravity(q, payload={"mass": 1.0, "inertia": {"xz": 0.1, "zx": 0.1}})
    assert "zx" in str(e.value)
    with pytest.raises(re.InputError):
        robot.energy("start", "goal", 1.5, payload={"mass": float("nan")})
    with pytest.raises(re.InputError):
        robot.energy("start", "goal", 1.5, payload="heavy")
