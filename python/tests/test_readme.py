"""The README's Python quick start runs as printed (the plot when matplotlib is installed)."""

import importlib.util
import os
import re as regex

import robot_energy as re
from conftest import REPO


def quick_start() -> str:
    text = (REPO / "README.md").read_text()
    section = text[text.index("## Python") :]
    return regex.search(r"```python\n(.*?)```", section, regex.S).group(1)


def test_quick_start_reproduces_the_paper_sweep(tmp_path, capsys, cli):
    code = quick_start()
    assert len(code.strip().splitlines()) <= 5
    if importlib.util.find_spec("matplotlib") is None:
        code = code[: code.index("import matplotlib")]
    else:
        import matplotlib

        matplotlib.use("Agg")
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    lines = capsys.readouterr().out.rstrip("\n").splitlines()
    doc = cli.json("sweep", "kr5_arc", "--from", "paper_start", "--to", "paper_goal")
    assert len(lines) == len(doc["points"])
    for line, p in zip(lines, doc["points"]):
        assert line == f"{p['duration_s']:4.1f} s {p['energy_j']:7.2f} J {p['total_j']:8.1f} J"
    if "import matplotlib" in code:
        assert (tmp_path / "sweep.png").stat().st_size > 0
