"""Copies the UR5 and Panda URDFs of the PyPI package `example-robot-data` (BSD-3-Clause)
into generated/robots/urdf/, without meshes: `visual` and `collision` elements are removed,
and the Panda's finger joints are made fixed (fingers locked, arm only).

    pip install example-robot-data
    python tools/urdf/import_example_robot_data.py

The text is otherwise copied line for line, so a diff against the package shows only these
removals and the finger edit.
"""

import pathlib
import re
import sys

import cmeel  # noqa: F401  (example-robot-data installs under cmeel's prefix)

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "generated" / "robots" / "urdf"


def package_robots() -> pathlib.Path:
    for p in sys.path:
        d = pathlib.Path(p) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if d.is_dir():
            return d
    raise SystemExit("example-robot-data is not installed (pip install example-robot-data)")


def strip(text: str) -> str:
    text = re.sub(r"[ \t]*<(visual|collision)\b.*?</\1>[ \t]*\n", "", text, flags=re.S)
    text = re.sub(r"[ \t]*<(visual|collision)\b[^>]*/>[ \t]*\n", "", text)
    return text


def lock_fingers(text: str) -> str:
    text = re.sub(
        r'(<joint name="panda_finger_joint[12]") type="prismatic"', r'\1 type="fixed"', text
    )
    return re.sub(r"[ \t]*<mimic\b[^>]*/>[ \t]*\n", "", text)


def main() -> None:
    robots = package_robots()
    OUT.mkdir(parents=True, exist_ok=True)
    ur5 = (robots / "ur_description" / "urdf" / "ur5_robot.urdf").read_text()
    (OUT / "ur5.urdf").write_text(strip(ur5))
    panda = (robots / "panda_description" / "urdf" / "panda.urdf").read_text()
    (OUT / "panda.urdf").write_text(lock_fingers(strip(panda)))


if __name__ == "__main__":
    main()
