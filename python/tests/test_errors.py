"""Errors are Python exceptions with the command line's messages, never a crash."""

import pathlib

import pytest

import robot_energy as re
from conftest import REPO

BAD = """name: bad_arm
dh_convention: standard
joints:
  - name: q1
    a: 0.5
    alpha: 0.0
    d: 0.0
    link: {mass: -3.0, com: [-0.25, 0, 0], inertia: {xx: 0, yy: 0.02, zz: 0.02, xy: 0, xz: 0, yz: 0}}
"""


def test_spec_error_is_located_like_the_cli(cli, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD)
    with pytest.raises(re.SpecError) as info:
        re.Robot.load(str(path))
    e = info.value
    assert isinstance(e, re.RobotEnergyError) and isinstance(e, ValueError)
    assert e.file == str(path)
    assert e.line == 8 and e.column > 0
    assert e.path.startswith("joints[0].link")
    assert e.errors and e.errors[0]["line"] == 8
    assert str(e) == cli.error("inspect", str(path))


def test_syntax_error(cli, tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("name: [unclosed\n")
    with pytest.raises(re.SpecError) as info:
        re.Robot.load(path)
    assert info.value.file == str(path) and info.value.line >= 1
    assert str(info.value) == cli.error("inspect", str(path))


def test_missing_file(cli):
    with pytest.raises(re.SpecError) as info:
        re.Robot.load("no/such/robot.yaml")
    assert info.value.line == 0 and info.value.path == ""
    assert str(info.value) == cli.error("inspect", "no/such/robot.yaml")


def test_unknown_robot(cli):
    with pytest.raises(re.InputError) as info:
        re.Robot.load("kr5_ark")
    assert str(info.value) == cli.error("inspect", "kr5_ark")
    assert "did you mean `kr5_arc`" in str(info.value)


def test_unknown_pose_and_bad_options():
    robot = re.Robot.load("kr5_arc")
    with pytest.raises(re.InputError, match="unknown pose `nowhere`"):
        robot.energy("nowhere", "goal", 1.5)
    with pytest.raises(ValueError, match=r"from_: expected shape \(6,\)"):
        robot.energy([0.0, 0.0], "goal", 1.5)
    for kwargs, match in [
        (dict(profile="cubic"), "profile"),
        (dict(regen="some"), "regeneration"),
        (dict(regen=1.5), "regeneration"),
        (dict(accel_fraction=0.9), "accel_fraction"),
        (dict(dc_link="ring"), "dc_link"),
        (dict(payload=-2.0), "payload"),
    ]:
        with pytest.raises(re.InputError, match=match):
            robot.energy("start", "goal", 1.5, **kwargs)
    for t in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(re.InputError, match="duration"):
            robot.energy("start", "goal", t)
    with pytest.raises(re.InputError, match="LO must be below HI"):
        robot.sweep(optimize=(2.0, 1.0))
    with pytest.raises(re.InputError, match="objective"):
        robot.sweep(objective="cost")


def test_errors_from_the_library_keep_its_message(cli):
    """A pose outside the joint limits: the library's message, as the CLI prints it."""
    robot = re.Robot.load("kr5_arc")
    far = [10.0] * 6
    with pytest.raises(re.InputError) as info:
        robot.energy(far, "goal", 1.5)
    msg = cli.error(
        "energy", "kr5_arc", "--from", ",".join(["10"] * 6), "--to", "goal", "--duration", "1.5"
    )
    assert str(info.value) == msg


def test_exceptions_are_exported():
    assert issubclass(re.SpecError, re.RobotEnergyError)
    assert issubclass(re.InputError, re.RobotEnergyError)
    assert issubclass(re.InfeasibleError, re.RobotEnergyError)
    assert issubclass(re.InternalError, RuntimeError)
