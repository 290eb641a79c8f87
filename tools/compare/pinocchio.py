#!/usr/bin/env python3
"""Compare robot-energy's dynamics with Pinocchio: agreement, then C++ timings.

    python3 tools/compare/pinocchio.py                  # kr5_arc and panda: check + time
    python3 tools/compare/pinocchio.py --robot kr5_arc --no-time
    python3 tools/compare/pinocchio.py --with-rust      # also run our Criterion bench, print ratios
    python3 tools/compare/pinocchio.py --large 20000    # large set: ours, Pinocchio, CasADi C interleaved

On first use it makes a virtual environment in tools/compare/.venv and pip-installs `pin`
(Pinocchio's Python package, which ships its shared libraries and C++ headers), `cmeel-eigen`,
`cmeel-urdfdom-headers` and the CasADi script's pinned requirements, then re-runs itself there.

For each robot it
1. builds the robot in Pinocchio from the same YAML (parsed by tools/casadi/reference.py's
   loader): one revolute joint per DH row, standard or modified DH turned into joint placements,
   each link's mass properties on its joint, the payload merged into the last body;
2. checks Pinocchio's B (crba), C (computeCoriolisMatrix), g (computeGeneralizedGravity) and tau
   (rnea) against the CasADi fixture's states and values (tests/fixtures/<robot>.casadi.json,
   which the Rust tests pin our generated and numeric models to), relative to each quantity's
   largest entry;
3. compiles tools/compare/pinocchio_bench.cpp at -O3 against Pinocchio's headers (and its shared
   libraries) and times the four algorithms, and the three calls of B + C + g together, on the
   same 64 seeded states and 2 kg payload as `cargo bench --bench dynamics` (the same SplitMix64
   stream and joint limits).
With --large N, step 3 times the first N states of that stream instead (each sample one pass
over all of them), and runs `cargo bench --bench dynamics`'s --large mode (our generated code and
CasADi's C on the same states) after the harness in each of --rounds rounds, so the three are
timed interleaved on a set too large for the caches and branch predictors to learn.
Not part of CI: the C++ build takes minutes.
"""
import argparse
import hashlib
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
VENV = os.path.join(HERE, ".venv")
BUILD = os.path.join(HERE, "build")
PACKAGES = ["pin", "cmeel-eigen", "cmeel-urdfdom-headers"]
# This file is called pinocchio.py: keep `import pinocchio` from importing it.
sys.path = [p for p in sys.path if os.path.abspath(p or os.curdir) != HERE]


def ensure_env():
    """Re-executes under the venv when Pinocchio is not importable here."""
    try:
        import pinocchio  # noqa: F401
        import casadi  # noqa: F401  (reference.py imports it)
        return
    except ImportError:
        pass
    py = os.path.join(VENV, "bin", "python")
    if os.path.abspath(sys.executable) == os.path.abspath(py):
        raise SystemExit("pinocchio is still not importable inside tools/compare/.venv")
    if not os.path.exists(py):
        print(f"creating {VENV} and installing {' '.join(PACKAGES)} ...", flush=True)
        subprocess.check_call([sys.executable, "-m", "venv", VENV])
        subprocess.check_call([py, "-m", "pip", "install", "-q", *PACKAGES, "-r",
                               os.path.join(ROOT, "tools/casadi/requirements.txt")])
    os.execv(py, [py, *sys.argv])


ensure_env()

import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402

sys.path.insert(0, os.path.join(ROOT, "tools", "casadi"))
import reference  # noqa: E402  (its YAML loader: same parsing, units and angle syntax)

sys.path.insert(0, os.path.join(ROOT, "benches"))
from bench_exe import dynamics_bench  # noqa: E402

# The bench payload of benches/common/mod.rs: a 2 kg tool off the flange axis.
BENCH_PAYLOAD = {"mass": 2.0, "com": [0.01, -0.02, 0.08],
                 "inertia": {"xx": 0.010, "yy": 0.012, "zz": 0.008, "xy": 1e-4, "xz": -2e-4, "yz": 3e-4}}
BENCH_SEED = 0x5EED_0008
BENCH_STATES = 64


# ------------------------------------------------------------------ model --------------------

def snap(x):
    # The same exact 0 / +-1 for alpha = 0, +-pi/2 as the other derivations.
    return next((v for v in (-1.0, 0.0, 1.0) if abs(x - v) < 1e-15), x)


def rz(t):
    c, s = snap(math.cos(t)), snap(math.sin(t))
    return pin.SE3(np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]), np.zeros(3))


def rx(t):
    c, s = snap(math.cos(t)), snap(math.sin(t))
    return pin.SE3(np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]]), np.zeros(3))


def tr(x, y, z):
    return pin.SE3(np.eye(3), np.array([x, y, z], dtype=float))


def inertia(body):
    i = body["inertia"]
    m = np.array([[i["xx"], i["xy"], i["xz"]], [i["xy"], i["yy"], i["yz"]], [i["xz"], i["yz"], i["zz"]]])
    return pin.Inertia(float(body["mass"]), np.array(body["com"], dtype=float), m)


def build_model(robot, payload):
    """Pinocchio model of a DH robot.

    Standard DH: T_i = Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i), joint i turns about z_{i-1};
    modified: T_i = Rx(alpha_i) Tx(a_i) Rz(q_i + offset_i) Tz(d_i), joint i turns about z_i. Both
    read T_i = pre_i Rz(q_i) post_i, so joint i sits at post_{i-1} pre_i in its parent joint's
    frame, and link i (its mass properties given in DH frame i) at post_i in joint i's frame.
    """
    model = pin.Model()
    model.gravity.linear = np.array(robot["gravity"], dtype=float)
    parent, post_prev = 0, pin.SE3.Identity()
    for k, j in enumerate(robot["joints"]):
        if robot["convention"] == "standard":
            pre = rz(j["theta_offset"])
            post = tr(0, 0, j["d"]) * tr(j["a"], 0, 0) * rx(j["alpha"])
        else:
            pre = rx(j["alpha"]) * tr(j["a"], 0, 0) * rz(j["theta_offset"])
            post = tr(0, 0, j["d"])
        parent = model.addJoint(parent, pin.JointModelRZ(), post_prev * pre, j["name"])
        model.appendBodyToJoint(parent, inertia(j["link"]), post)
        post_prev = post
    if payload is not None and payload["mass"] > 0:
        model.appendBodyToJoint(parent, inertia(payload), post_prev)
    return model


def dynamics(model, data, q, qd, qdd):
    B = pin.crba(model, data, q).copy()
    B = np.triu(B) + np.triu(B, 1).T  # crba fills the upper triangle
    C = pin.computeCoriolisMatrix(model, data, q, qd).copy()
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    tau = pin.rnea(model, data, q, qd, qdd).copy()
    dtau_dq, dtau_dqd, _ = (x.copy() for x in pin.computeRNEADerivatives(model, data, q, qd, qdd))
    return {"B": B, "C": C, "g": g, "tau": tau, "dtau_dq": dtau_dq, "dtau_dqd": dtau_dqd}


def rel(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-300))


def check(robot, fixture):
    model = build_model(robot, fixture["payload"])
    data = model.createData()
    worst = {"B": 0.0, "C": 0.0, "g": 0.0, "tau": 0.0}
    for s in fixture["states"]:
        got = dynamics(model, data, np.array(s["q"]), np.array(s["qd"]), np.array(s["qdd"]))
        for k in worst:
            worst[k] = max(worst[k], rel(s[k], got[k]))
    return worst, len(fixture["states"])


# ------------------------------------------------------------------ states -------------------

class SplitMix64:
    """The generator of benches/common/mod.rs, so both see the same states."""

    def __init__(self, seed):
        self.s = seed

    def unit(self):
        m = (1 << 64) - 1
        self.s = (self.s + 0x9E3779B97F4A7C15) & m
        z = self.s
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & m
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & m
        z ^= z >> 31
        return (z >> 11) / float(1 << 53)

    def range(self, lo, hi):
        return lo + (hi - lo) * self.unit()


def bench_states(robot, count=BENCH_STATES):
    rng, out = SplitMix64(BENCH_SEED), []
    for _ in range(count):
        q, qd, qdd = [], [], []
        for j in robot["joints"]:
            lo, hi = j["q_limits"] or (-math.pi, math.pi)
            q.append(rng.range(lo, hi))
            v = j["qd_max"] if j["qd_max"] is not None else 2.0
            qd.append(rng.range(-v, v))
            a = j["qdd_max"] if j["qdd_max"] is not None else 5.0
            qdd.append(rng.range(-a, a))
        out.append((q, qd, qdd))
    return out


# ------------------------------------------------------------------ C++ timing ---------------


def cmeel_prefix():
    """The install prefix of pin's C++ side: the first parent of the Python package holding
    include/pinocchio (pip puts it in site-packages/cmeel.prefix)."""
    d = os.path.dirname(os.path.abspath(pin.__file__))
    while d != os.path.dirname(d):
        if os.path.isdir(os.path.join(d, "include", "pinocchio")):
            return d
        d = os.path.dirname(d)
    raise SystemExit(f"no Pinocchio C++ headers above {pin.__file__}: pip install {' '.join(PACKAGES)}")


def compile_harness(variant):
    """variant 'header': Pinocchio's templates instantiated in the harness at -O3;
    'shared': the explicit double instantiations of libpinocchio_default.so (pin's own build)."""
    p = cmeel_prefix()
    os.makedirs(BUILD, exist_ok=True)
    exe = os.path.join(BUILD, f"pinocchio_bench_{variant}")
    src = os.path.join(HERE, "pinocchio_bench.cpp")
    with open(src, "rb") as f:
        stamp = hashlib.sha256(f.read()).hexdigest()
    cmd = ["g++", "-O3", "-DNDEBUG", "-std=c++17", src, "-o", exe,
           "-I" + os.path.join(p, "include"), "-I" + os.path.join(p, "include", "eigen3"),
           "-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
           "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
           "-L" + os.path.join(p, "lib"), "-Wl,-rpath," + os.path.join(p, "lib"), "-lpinocchio_default"]
    if variant == "shared":
        cmd.insert(1, "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION")
    stamp = hashlib.sha256((stamp + " ".join(cmd)).encode()).hexdigest()
    if os.path.exists(exe) and os.path.exists(exe + ".stamp") and open(exe + ".stamp").read() == stamp:
        return exe  # same source and flags: the C++ build takes minutes, reuse it
    print("  compiling:", " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd),
          flush=True)
    t0 = time.perf_counter()
    subprocess.check_call(cmd)
    print(f"  ({time.perf_counter() - t0:.0f} s)", flush=True)
    with open(exe + ".stamp", "w") as f:
        f.write(stamp)
    return exe


def write_input(robot, path, count=BENCH_STATES):
    model = build_model(robot, BENCH_PAYLOAD)
    states = bench_states(robot, count)
    with open(path, "w") as f:
        g = model.gravity.linear
        f.write(f"{float(g[0])!r} {float(g[1])!r} {float(g[2])!r} {model.nq}\n")
        for k in range(1, model.njoints):
            X, Y = model.jointPlacements[k], model.inertias[k]
            vals = list(X.rotation.flatten()) + list(X.translation) + [Y.mass] + list(Y.lever) + \
                list(Y.inertia.flatten())
            f.write(" ".join(repr(float(v)) for v in vals) + "\n")
        f.write(f"{len(states)}\n")
        for q, qd, qdd in states:
            f.write(" ".join(repr(float(v)) for v in q + qd + qdd) + "\n")
    return model, states


def run_harness(exe, input_path, model, states, passes=None):
    cmd = [exe, input_path] + (["passes", str(passes)] if passes else [])
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    checks, times = {}, {}
    for line in out.splitlines():
        w = line.split()
        if w[0] == "check":
            checks[w[1]] = np.array([float(x) for x in w[2:]])
        elif w[0] == "time":
            times[w[1]] = (float(w[2]), float(w[3]))
    q, qd, qdd = (np.array(x) for x in states[0])
    want = dynamics(model, model.createData(), q, qd, qdd)
    worst = max(rel(want[k].flatten(), checks[k]) for k in want)
    if worst > 1e-12:
        raise SystemExit(f"the C++ harness's model differs from the Python one ({worst:.1e})")
    return times


# ------------------------------------------------------------------ our medians --------------

OURS = {  # Pinocchio timing -> our Criterion group
    "crba": "mass_matrix", "computeCoriolisMatrix": "coriolis_matrix",
    "computeGeneralizedGravity": "gravity", "rnea": "inverse_dynamics",
    "crba+coriolis+gravity": "b_c_g",
}


def criterion_median(group, function):
    home = os.environ.get("CRITERION_HOME") or os.path.join(
        os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "criterion")
    safe = lambda s: "".join("_" if c in '?"/\\*<>:|^' else c for c in s)
    path = os.path.join(home, safe(group), safe(function), "new", "estimates.json")
    try:
        with open(path) as f:
            return json.load(f)["median"]["point_estimate"], os.path.getmtime(path)
    except (OSError, KeyError, ValueError):
        return None, None


def run_rust(robots):
    pattern = "^(" + "|".join(robots) + ")/(" + "|".join(OURS.values()) + ")/generated$"
    cmd = ["cargo", "bench", "--bench", "dynamics", "--", pattern]
    print("running:", " ".join(cmd), flush=True)
    t0 = time.time()
    subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return t0


# ------------------------------------------------------------------ large set ----------------

LARGE_OPS = {  # our bench's op name -> Pinocchio timing
    "mass_matrix": "crba", "coriolis_matrix": "computeCoriolisMatrix",
    "gravity": "computeGeneralizedGravity", "inverse_dynamics": "rnea",
    "b_c_g": "crba+coriolis+gravity",
    # Ours: inverse_dynamics_derivatives and mass_matrix (Pinocchio's call fills M too).
    "rnea_derivatives": "computeRNEADerivatives",
    # Ours: robot_energy::simulate::forward_dynamics_derivatives.
    "aba_derivatives": "computeABADerivatives",
}


def run_large(exe, name, count, passes):
    """Our generated code's and CasADi C's medians: {(op, impl): median ns}."""
    out = subprocess.run([exe, "--large", str(count), str(passes), name], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    times = {}
    for line in out.splitlines():
        w = line.split()
        if w and w[0] == "time":
            times[(w[2], w[3])] = float(w[4])
        elif w and w[0] == "skipped":
            print("  " + line, flush=True)
    return times


def large(robots, count, passes, rounds):
    """Pinocchio, our generated code and CasADi C on the same `count` states, interleaved:
    each round runs the harness, then our bench; the table gives the median over the rounds of
    each round's median (and the range of the round medians)."""
    print("building: cargo bench --bench dynamics --no-run", flush=True)
    exe_rust = dynamics_bench()
    exe_cpp = compile_harness("header")
    for name in robots:
        files = [f for f in reference.robot_files() if reference.load_robot(f)["name"] == name]
        robot = reference.load_robot(files[0])
        inp = os.path.join(BUILD, f"{name}_input_{count}.txt")
        model, states = write_input(robot, inp, count)
        samples = {}
        for r in range(rounds):
            for op, (med, _) in run_harness(exe_cpp, inp, model, states, passes).items():
                samples.setdefault(("pinocchio", op), []).append(med)
            for (op, impl), med in run_large(exe_rust, name, count, passes).items():
                samples.setdefault((impl, LARGE_OPS[op]), []).append(med)
            print(f"  {name}: round {r + 1} of {rounds} done", flush=True)
        med = {k: float(np.median(v)) for k, v in samples.items()}
        spread = {k: (min(v), max(v)) for k, v in samples.items()}

        def ratio(op, other):
            """Median over the rounds of each round's ratio: a round's timings are seconds apart,
            so a slow spell of the shared machine moves both sides of a ratio together."""
            ours = samples.get(("generated", op))
            theirs = samples.get(other)
            if not ours or not theirs:
                return f"{'-':>19}"
            r = [a / b for a, b in zip(ours, theirs)]
            return f"{np.median(r):.3f} ({min(r):.2f}-{max(r):.2f})".rjust(19)

        print(f"\n{name}: {count} states, {passes} passes per function per round, {rounds} rounds "
              "(median of the round medians, ns, and their range; ratios: median of the rounds' ratios)")
        print(f"  {'Pinocchio call':<26}{'Pinocchio':>20}{'generated':>20}{'CasADi C':>20}"
              f"{'gen/Pinocchio':>19}{'gen/CasADi':>19}")
        for op in LARGE_OPS.values():
            cells = []
            casadi = next((k for k in (("casadi_c", op), ("casadi_c_rnea", op)) if k in med), None)
            for key in (("pinocchio", op), ("generated", op), casadi):
                if key is None or key not in med:
                    cells.append(f"{'-':>20}")
                    continue
                lo, hi = spread[key]
                cells.append(f"{med[key]:>9.1f} ({lo:.0f}-{hi:.0f})".rjust(20))
            print(f"  {op:<26}" + "".join(cells) + ratio(op, ("pinocchio", op))
                  + (ratio(op, casadi) if casadi else f"{'-':>19}"))
        if any(k[0] == "casadi_c_rnea" for k in med):
            print("  (CasADi C's inverse dynamics is its symbolic RNEA, tau_rnea)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", action="append", help="robot name (default: kr5_arc and panda)")
    ap.add_argument("--no-time", action="store_true", help="only check agreement")
    ap.add_argument("--variant", choices=["header", "shared", "both"], default="both")
    ap.add_argument("--with-rust", action="store_true",
                    help="also run `cargo bench --bench dynamics` for our generated functions and print ratios")
    ap.add_argument("--large", type=int, metavar="N",
                    help="time ours, Pinocchio and CasADi C interleaved on N states (e.g. 20000)")
    ap.add_argument("--passes", type=int, default=11, help="with --large: samples per function per round")
    ap.add_argument("--rounds", type=int, default=3, help="with --large: interleaved rounds")
    args = ap.parse_args()
    robots = args.robot or ["kr5_arc", "panda"]
    print(f"Pinocchio {pin.__version__}, numpy {np.__version__}")
    if args.large is not None and (args.large < 1 or args.passes < 1 or args.rounds < 1):
        raise SystemExit("--large, --passes and --rounds take positive counts")
    results = {}
    for name in robots:
        files = [f for f in reference.robot_files() if reference.load_robot(f)["name"] == name]
        if not files:
            raise SystemExit(f"no robot YAML named {name!r}")
        robot = reference.load_robot(files[0])
        with open(os.path.join(ROOT, "tests", "fixtures", f"{name}.casadi.json")) as f:
            fixture = json.load(f)
        worst, count = check(robot, fixture)
        print(f"{name}: Pinocchio vs the CasADi fixture at {count} states, worst relative difference: "
              + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
        if max(worst.values()) > 1e-10:
            raise SystemExit(f"{name}: Pinocchio disagrees with the fixture; not timing a different model")
        if args.no_time or args.large:
            continue
        inp = os.path.join(BUILD, f"{name}_input.txt")
        os.makedirs(BUILD, exist_ok=True)
        model, states = write_input(robot, inp)
        for variant in (["header", "shared"] if args.variant == "both" else [args.variant]):
            exe = compile_harness(variant)
            times = run_harness(exe, inp, model, states)
            results[(name, variant)] = times
            for k, (med, mn) in times.items():
                print(f"  {name} {variant:>6} {k:<28} median {med:9.1f} ns   min {mn:9.1f} ns")
    if args.large and not args.no_time:
        large(robots, args.large, args.passes, args.rounds)
    if args.with_rust and results:
        t0 = run_rust(robots)
        print("\nratios (generated Rust median / Pinocchio median, same session):")
        for (name, variant), times in results.items():
            for k, (med, _) in times.items():
                ours, mtime = criterion_median(f"{name}/{OURS[k]}", "generated")
                if ours is None or mtime < t0:
                    print(f"  {name} {variant:>6} {k:<28} (no generated median)")
                    continue
                print(f"  {name} {variant:>6} {k:<28} {ours:9.1f} / {med:9.1f} = {ours / med:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
