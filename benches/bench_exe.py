"""The optimised executable of `cargo bench --bench dynamics`, built on demand: shared by the
scripts that read or run it (benches/callgrind.py, benches/stack_frames.py,
tools/compare/pinocchio.py)."""
import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def dynamics_bench():
    """Builds the dynamics bench (with CasADi's C where casadi is installed) and returns the
    path of its executable."""
    out = subprocess.run(["cargo", "bench", "--bench", "dynamics", "--no-run", "--message-format=json"],
                         cwd=ROOT, check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg["target"]["name"] == "dynamics" \
                and msg.get("executable"):
            return msg["executable"]
    raise SystemExit("cargo did not report the dynamics bench's executable")
