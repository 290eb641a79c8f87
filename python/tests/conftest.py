"""Shared fixtures: the release command line, to compare the bindings with.

The CLI is `$ROBOT_ENERGY_CLI` when set, else the workspace's `target/release/robot-energy`,
built with cargo when it is missing. Every comparison runs the CLI at test time, so the tests
follow whatever numbers the shipped robot files hold.
"""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _cli_path() -> pathlib.Path:
    env = os.environ.get("ROBOT_ENERGY_CLI")
    if env:
        return pathlib.Path(env)
    path = REPO / "target" / "release" / "robot-energy"
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "--quiet", "--bin", "robot-energy"],
            cwd=REPO,
            check=True,
        )
    return path


class Cli:
    """Runs the command line and parses its JSON."""

    def __init__(self, path: pathlib.Path):
        self.path = path

    def run(self, *args: str, ok=(0,)) -> subprocess.CompletedProcess:
        p = subprocess.run(
            [str(self.path), *args], capture_output=True, text=True, cwd=REPO
        )
        assert p.returncode in ok, f"{args}: exit {p.returncode}\n{p.stderr}"
        return p

    def json(self, *args: str, ok=(0,)) -> dict:
        return json.loads(self.run(*args, "--json", ok=ok).stdout)

    def error(self, *args: str) -> str:
        """The message of a command that fails on bad input (exit code 2)."""
        p = self.run(*args, ok=(2,))
        return p.stderr.rstrip("\n")


@pytest.fixture(scope="session")
def cli() -> Cli:
    path = _cli_path()
    assert path.exists(), f"no command line at {path}"
    return Cli(path)


def angles(q) -> str:
    """Joint angles as the CLI reads them, exactly (repr round-trips a float)."""
    return ",".join(repr(float(x)) for x in q)
