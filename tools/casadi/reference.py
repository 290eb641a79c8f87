#!/usr/bin/env python3
"""Independent CasADi reference for robot-energy's dynamics and energies.

Reads each robot YAML (the same files the `robot!` macro reads) and each URDF of `URDF_FILES`,
derives the rigid-body model symbolically in CasADi SX from the DH table or the URDF's joint
origins and axes alone (no Rust code involved; the URDF is read here with ElementTree), evaluates
it at seeded random states, integrates the electric energy of a few point-to-point motions, and
writes `tests/fixtures/<robot>.casadi.json` (`<file stem>_urdf.casadi.json` for a URDF), which
the Rust tests compare against.

    python3 tools/casadi/reference.py --out DIR      # write fixtures into DIR
    python3 tools/casadi/reference.py --check        # regenerate, compare with tests/fixtures/
    python3 tools/casadi/reference.py --emit-c DIR   # CasADi C of B, C, g, tau for the KR 5 arc
"""

import argparse
import ast
import glob
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
import zlib

import casadi as ca
import numpy as np
import yaml

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
ROBOT_GLOBS = ["generated/robots/*.yaml", "tests/fixtures/robots/*.yaml", "tests/robots/*.yaml"]
# Bare URDF arms, each with the tip link of the chain the Rust reader picks by default (a
# different chain shows up as a T_0n mismatch in the Rust tests).
URDF_FILES = [
    ("generated/robots/urdf/ur5.urdf", "wrist_3_link"),
    ("tests/fixtures/urdf/prismatic_arm.urdf", "tool"),
]
FIXTURES = "tests/fixtures"
N_STATES = 200
CHECK_RTOL = 1e-12
ACCEL_FRACTION = 0.25
STUDY_DURATIONS = [1.3, 1.5, 2.0]  # s, the paper's sweep range; stretched if limits need it
REGEN_ETA = 0.7

DEFINITIONS = {
    "model": "B(q) qdd + C(q,qd) qd + g(q) = tau (arm only, no rotor inertia). Kinetic energy "
    "E_k = 1/2 sum_i (m_i |v_ci|^2 + w_i^T R_0i I_i R_0i^T w_i) with v_ci = jacobian(p_ci, q) qd "
    "and w_i = sum_{j<=i} z_j qd_j (z_j: axis of joint j in the base frame); B = hessian(E_k, qd); "
    "c_ijk = 1/2 (dB_ij/dq_k + dB_ik/dq_j - dB_jk/dq_i), C_ij = sum_k c_ijk qd_k; "
    "E_p = -sum_i m_i g0^T p_ci; g = gradient(E_p, q). The payload is a rigid body fixed to the "
    "last frame (the YAML `payload`, none if absent), i.e. merged into the last link.",
    "urdf": "a URDF chain is the path of joints from the root link to the tip link; each link's "
    "frame is T_child = T_parent origin(xyz, rpy) M(q), rpy = Rz(yaw) Ry(pitch) Rx(roll), M = I for "
    "a fixed joint, the Rodrigues rotation I + sin(q) K + (1 - cos(q)) K^2 (K = [axis]x, axis "
    "normalised, default 1 0 0) for revolute and continuous, the translation q axis for "
    "prismatic. Every link hanging on fixed joints from a chain link moves with it; each link's "
    "inertial (mass, inertia about the centre of mass in the inertial origin's axes) is a body of "
    "its own. Joint axis in the base frame: R_parent_origin axis; a prismatic joint adds q_i axis "
    "to the positions, nothing to the angular velocity, and its generalised force is a force "
    "along the axis. q_limits = limit lower/upper (revolute, prismatic), qd_max = limit velocity; "
    "gravity [0, 0, -9.81]; the payload and the TCP are in the tip link's frame (none: a bare URDF).",
    "states": "q uniform over q_limits ([-pi, pi] if none); qd uniform in +-min(qd_max, "
    "speed_max/|N|) (2 rad/s if none); qdd uniform in +-qdd_max (10 rad/s^2 if none); "
    "Python random.Random(crc32(name)). Matrices are arrays of rows. fk = T_0n (4x4), "
    "tcp_position = T_0n [tcp; 1], tcp_velocity = jacobian(tcp_position, q) qd.",
    "motion": "trapezoidal PTP from q_start to q_goal, duration T, t_a = accel_fraction * T, "
    "v_i = (q_goal_i - q_start_i) / (T - t_a), a_i = v_i / t_a; accelerate for t_a, cruise, "
    "decelerate for t_a. tau from the CasADi model with the fixture's payload.",
    "drive": "joint torque tau_j = tau + tau_f, tau_f = coulomb sign(qd) + viscous qd (joint "
    "friction, sign(0) = 0); w_m = N qd, N = gear_ratio (for a prismatic joint's drive N = 2 pi / "
    "lead, lead in m of travel per motor turn, tau_j a force: w_m = 2 pi qd / lead, tau_load = "
    "tau_j lead / (2 pi eta_f) when motoring); tau_load = tau_j / (N eta_f) when motoring (tau_j qd >= 0), "
    "tau_j eta_b / N when braking (eta_b = gear_efficiency_backward, default eta_f); tau_e = tau_load "
    "+ Bm w_m + Jm N qdd + tau_c sign(w_m); i_q = tau_e / (3/2 p psi_m); Rs(T) = rs (1 + alpha (T - "
    "20)) (rs when T = 20); P_motor = 3/2 Rs(T) i_q^2 + w_m tau_e; inverter loss P_inv = 3 ((2/pi) "
    "(v_threshold + switching_frequency switching_energy) |i_q| + r_on i_q^2 / 2) (0 without an "
    "inverter); drive DC-link power P_i = P_motor + P_inv. A joint without drive is an ideal "
    "torque source: P_i = tau_j qd. Bus power P = sum_i P_i (auxiliary power is not included; it "
    "is stored as auxiliary_energy = auxiliary_power * T).",
    "energy": "policy on a power x: net: x; no_regen: max(x, 0); regen_efficiency: x if x > 0 "
    "else eta_r x (eta_r = regen_eta). DC link shared: A = policy(P); per_drive: A = sum_i "
    "policy(P_i). Supply: grid power G = A / eta_s if A >= 0 else A eta_s (eta_s = "
    "supply_efficiency). energy = integral G dt, for the file's dc_link in `energy` and for both "
    "in `dc_links.<topology>.energy`. Parts (integrals over the motion): copper = sum 3/2 Rs(T) "
    "i_q^2; friction = sum (Bm w_m^2 + tau_c |w_m|); mechanical = sum tau qd (the arm's "
    "rigid-body work); joint_friction = sum tau_f qd; gear_loss = sum (w_m tau_load - tau_j qd); "
    "rotor = sum w_m Jm N qdd; inverter = sum P_inv; braking = -integral min(P, 0) dt (shared) or "
    "sum_i -integral min(P_i, 0) dt (per_drive); chopper = integral (A - P) dt (the dissipated "
    "regenerated energy); supply = integral (G - A) dt. integral P dt = copper + friction + "
    "mechanical + joint_friction + gear_loss + rotor + inverter; energy = integral P dt + chopper + "
    "supply.",
    "quadrature": "each phase split further at every sign change of P and of each tau_i, and "
    "where present of each tau_j (joint friction), tau_e (inverter), P_i and A (per_drive) "
    "(found by bisection to machine precision), so every piece is smooth; composite "
    "Gauss-Legendre, 16 nodes per panel, 8 panels per piece. rel_error_estimate = max over "
    "stored energies of |E(8 panels) - E(4 panels)| / |E|.",
    "check": "`--check` compares every number with the committed fixture to 1e-12 relative "
    "to the largest magnitude of the array it belongs to.",
}


# ---------------------------------------------------------------- YAML ----------------------


class SpecError(Exception):
    pass


BINOPS = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b,
          ast.Mult: lambda a, b: a * b, ast.Div: lambda a, b: a / b}


def _eval_angle(text, where):
    """`deg(90)`, `rad(pi/2)`, `-pi/4`: + - * / on numbers, pi and tau; deg() converts."""

    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and type(node.value) in (int, float):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id in ("pi", "tau"):
            return math.pi if node.id == "pi" else 2 * math.pi
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
            v = ev(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.BinOp) and type(node.op) in BINOPS:
            return BINOPS[type(node.op)](ev(node.left), ev(node.right))
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id in ("deg", "rad") and len(node.args) == 1 and not node.keywords):
            v = ev(node.args[0])
            return math.radians(v) if node.func.id == "deg" else v
        raise SpecError(f"{where}: cannot read angle {text!r} (expected a number, deg(...) or rad(...) "
                        "of + - * / on numbers, pi and tau)")

    try:
        return ev(ast.parse(text.strip(), mode="eval"))
    except (SyntaxError, ZeroDivisionError) as e:
        raise SpecError(f"{where}: cannot read angle {text!r}: {e}") from None


def num(v, where, angle=False):
    if isinstance(v, bool) or v is None:
        raise SpecError(f"{where}: expected a number, got {v!r}")
    if isinstance(v, str):
        try:
            x = float(v)  # PyYAML (YAML 1.1) reads `1e-4` as a string
        except ValueError:
            if not angle:
                raise SpecError(f"{where}: expected a number, got {v!r}") from None
            x = _eval_angle(v, where)
    elif isinstance(v, (int, float)):
        x = float(v)
    else:
        raise SpecError(f"{where}: expected a number, got {v!r}")
    if not math.isfinite(x):
        raise SpecError(f"{where}: {v!r} is not finite")
    return x


def vec(v, n, where, angle=False):
    if not isinstance(v, list) or (n is not None and len(v) != n):
        raise SpecError(f"{where}: expected a list of {n} numbers, got {v!r}")
    return [num(x, f"{where}[{i}]", angle) for i, x in enumerate(v)]


def keys(d, where, required, optional=()):
    if not isinstance(d, dict):
        raise SpecError(f"{where}: expected a mapping, got {d!r}")
    unknown = set(d) - set(required) - set(optional)
    missing = set(required) - set(d)
    if unknown or missing:
        raise SpecError(f"{where}: unknown keys {sorted(unknown)}, missing keys {sorted(missing)}")
    return d


def body(d, where):
    keys(d, where, ["mass", "com", "inertia"])
    inertia = keys(d["inertia"], where + ".inertia", ["xx", "yy", "zz"], ["xy", "xz", "yz"])
    return {"mass": num(d["mass"], where + ".mass"), "com": vec(d["com"], 3, where + ".com"),
            "inertia": {k: num(inertia.get(k, 0.0), f"{where}.inertia.{k}")
                        for k in ("xx", "yy", "zz", "xy", "xz", "yz")}}


def load_drive(d, dw, prismatic):
    """A drive. A prismatic joint's drive gives `lead` L (m per motor turn) instead of
    `gear_ratio`: its transmission ratio is N = 2 pi / L motor rad per m."""
    ratio = "lead" if prismatic else "gear_ratio"
    d = keys(d, dw, [ratio, "motor"], ["gear_efficiency", "gear_efficiency_backward", "inverter"])
    m = keys(d["motor"], dw + ".motor", ["pole_pairs", "rs", "ld", "lq", "psi_m", "j", "b"],
             ["tau_c", "i_max", "speed_max", "winding_temperature", "copper_coefficient"])
    motor = {k: num(m[k], f"{dw}.motor.{k}") for k in m}
    motor.setdefault("tau_c", 0.0)
    motor.setdefault("winding_temperature", 20.0)
    motor.setdefault("copper_coefficient", 0.00393)
    eta = num(d.get("gear_efficiency", 1.0), dw + ".gear_efficiency")
    inverter = None
    if "inverter" in d:
        iw = dw + ".inverter"
        inv = keys(d["inverter"], iw, [],
                   ["v_threshold", "r_on", "switching_energy", "switching_frequency"])
        inverter = {k: num(inv.get(k, 0.0), f"{iw}.{k}")
                    for k in ("v_threshold", "r_on", "switching_energy", "switching_frequency")}
    n = 2 * math.pi / num(d["lead"], dw + ".lead") if prismatic else num(d["gear_ratio"], dw + ".gear_ratio")
    return {"N": n, "eta": eta,
            "eta_b": num(d.get("gear_efficiency_backward", eta), dw + ".gear_efficiency_backward"),
            "inverter": inverter, "motor": motor}


def load_robot(path):
    """The YAML of issue 2's schema as plain floats in SI units (radians)."""
    with open(path) as f:
        raw = yaml.safe_load(f)
    w = os.path.relpath(path, ROOT)
    if "urdf" in raw:
        return load_urdf_yaml(path, raw, w)
    keys(raw, w, ["name", "dh_convention", "joints"], ["gravity", "cabinet", "payload", "tcp", "poses"])
    if raw["dh_convention"] not in ("standard", "modified"):
        raise SpecError(f"{w}: dh_convention must be standard or modified, got {raw['dh_convention']!r}")
    joints = []
    for i, j in enumerate(raw["joints"]):
        jw = f"{w}: joints[{i}]"
        keys(j, jw, ["name", "a", "alpha", "d", "link"],
             ["theta_offset", "q_limits", "qd_max", "qdd_max", "drive", "friction"])
        joint = {"name": j["name"], "a": num(j["a"], jw + ".a"),
                 "alpha": num(j["alpha"], jw + ".alpha", angle=True), "d": num(j["d"], jw + ".d"),
                 "theta_offset": num(j.get("theta_offset", 0.0), jw + ".theta_offset", angle=True),
                 "q_limits": vec(j["q_limits"], 2, jw + ".q_limits", angle=True) if "q_limits" in j else None,
                 "qd_max": num(j["qd_max"], jw + ".qd_max") if "qd_max" in j else None,
                 "qdd_max": num(j["qdd_max"], jw + ".qdd_max") if "qdd_max" in j else None,
                 "link": body(j["link"], jw + ".link"), "drive": None,
                 "friction": {"coulomb": 0.0, "viscous": 0.0}}
        if "friction" in j:
            fr = keys(j["friction"], jw + ".friction", [], ["coulomb", "viscous"])
            joint["friction"] = {k: num(fr.get(k, 0.0), f"{jw}.friction.{k}") for k in ("coulomb", "viscous")}
        if "drive" in j:
            joint["drive"] = load_drive(j["drive"], jw + ".drive", prismatic=False)
        joints.append(joint)
    if not joints:
        raise SpecError(f"{w}: joints: at least one joint is needed")
    robot = {"name": raw["name"], "file": w, "convention": raw["dh_convention"], "joints": joints}
    robot.update(robot_extras(raw, w, len(joints)))
    return robot


def robot_extras(raw, w, n):
    """gravity, cabinet, payload, tcp, poses: the same for a DH table and a URDF arm."""
    cab = keys(raw.get("cabinet", {}), w + ": cabinet", [],
               ["dc_bus", "auxiliary_power", "dc_link", "supply_efficiency"])
    dc_link = cab.get("dc_link", "shared")
    if dc_link not in ("shared", "per_drive"):
        raise SpecError(f"{w}: cabinet.dc_link must be shared or per_drive, got {dc_link!r}")
    poses = raw.get("poses") or {}
    keys(poses, w + ": poses", [], list(poses))
    return {"gravity": vec(raw.get("gravity", [0.0, 0.0, -9.81]), 3, w + ": gravity"),
            "payload": body(raw["payload"], w + ": payload") if "payload" in raw else None,
            "tcp": vec(raw.get("tcp", [0.0, 0.0, 0.0]), 3, w + ": tcp"),
            "dc_bus": num(cab["dc_bus"], w + ": cabinet.dc_bus") if "dc_bus" in cab else None,
            "aux": num(cab.get("auxiliary_power", 0.0), w + ": cabinet.auxiliary_power"),
            "dc_link": dc_link,
            "supply_eta": num(cab.get("supply_efficiency", 1.0), w + ": cabinet.supply_efficiency"),
            "poses": [(k, vec(v, n, f"{w}: poses.{k}", angle=True)) for k, v in poses.items()]}


def load_urdf_yaml(path, raw, w):
    """A robot YAML whose arm is a URDF (`urdf:` relative to the YAML, `tip:`), with drives and
    friction per joint name."""
    keys(raw, w, ["name", "urdf"],
         ["tip", "drives", "friction", "qdd_max", "gravity", "cabinet", "payload", "tcp", "poses"])
    urdf_path = os.path.normpath(os.path.join(os.path.dirname(path), raw["urdf"]))
    robot = load_urdf(urdf_path, raw.get("tip"))
    robot["name"], robot["file"] = raw["name"], w
    by_name = {j["name"]: j for j in robot["joints"]}
    for section in ("drives", "friction", "qdd_max"):
        for name in raw.get(section) or {}:
            if name not in by_name:
                raise SpecError(f"{w}: {section}.{name}: not a joint of the chain {sorted(by_name)}")
    for name, d in (raw.get("drives") or {}).items():
        by_name[name]["drive"] = load_drive(d, f"{w}: drives.{name}", by_name[name]["prismatic"])
    for name, fr in (raw.get("friction") or {}).items():
        fw = f"{w}: friction.{name}"
        keys(fr, fw, [], ["coulomb", "viscous"])
        by_name[name]["friction"] = {k: num(fr.get(k, 0.0), f"{fw}.{k}") for k in ("coulomb", "viscous")}
    for name, v in (raw.get("qdd_max") or {}).items():
        by_name[name]["qdd_max"] = num(v, f"{w}: qdd_max.{name}")
    robot.update(robot_extras(raw, w, len(robot["joints"])))
    return robot


# ---------------------------------------------------------------- URDF ----------------------


def _floats(text, n, where):
    try:
        v = [float(x) for x in text.split()]
    except ValueError:
        v = []
    if len(v) != n or not all(math.isfinite(x) for x in v):
        raise SpecError(f"{where}: expected {n} finite numbers, got {text!r}")
    return v


def _origin(el, where):
    """The 4x4 transform of an `<origin xyz rpy>` child of `el` (identity if absent)."""
    o = el.find("origin")
    xyz = _floats(o.get("xyz", "0 0 0"), 3, where + "/origin@xyz") if o is not None else [0.0] * 3
    rpy = _floats(o.get("rpy", "0 0 0"), 3, where + "/origin@rpy") if o is not None else [0.0] * 3
    (cr, sr), (cp, sp), (cy, sy) = ((math.cos(a), math.sin(a)) for a in rpy)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    t = np.eye(4)
    t[:3, :3] = rz @ ry @ rx
    t[:3, 3] = xyz
    return t


def snake_case(name):
    out, prev = [], "_"
    for ch in name:
        if ch.isupper() and prev.isalnum() and not prev.isupper():
            out.append("_")
        c = ch.lower() if ch.isalnum() else "_"
        if not (c == "_" and out and out[-1] == "_"):
            out.append(c)
        prev = ch
    return "".join(out).strip("_")


def load_urdf(path, tip):
    """The chain from the root link to `tip` and everything rigid with it, as plain floats."""
    w = os.path.relpath(path, ROOT)
    top = ET.parse(path).getroot()
    links = {}
    for el in top.findall("link"):
        name = el.get("name")
        inertial = el.find("inertial")
        body_ = None
        if inertial is not None:
            lw = f"{w}: link {name}/inertial"
            i = inertial.find("inertia")
            body_ = {"origin": _origin(inertial, lw), "mass": float(inertial.find("mass").get("value")),
                     "inertia": {k: float(i.get("i" + k, 0.0)) for k in ("xx", "yy", "zz", "xy", "xz", "yz")}}
        links[name] = body_
    joints = []
    for el in top.findall("joint"):
        jw = f"{w}: joint {el.get('name')}"
        kind = el.get("type")
        if kind not in ("revolute", "continuous", "prismatic", "fixed"):
            raise SpecError(f"{jw}: type {kind!r} is not revolute, continuous, prismatic or fixed")
        axis_el = el.find("axis")
        axis = np.array(_floats(axis_el.get("xyz"), 3, jw + "/axis") if axis_el is not None else [1.0, 0.0, 0.0])
        lim = el.find("limit")
        joints.append({"name": el.get("name"), "type": kind, "parent": el.find("parent").get("link"),
                       "child": el.find("child").get("link"), "origin": _origin(el, jw),
                       "axis": axis / np.linalg.norm(axis),
                       "q_limits": [float(lim.get("lower")), float(lim.get("upper"))]
                       if lim is not None and kind != "continuous" and lim.get("lower") is not None else None,
                       "qd_max": float(lim.get("velocity")) if lim is not None and lim.get("velocity") else None})
    by_child = {j["child"]: j for j in joints}
    if tip is None:
        leaves = [name for name in links if all(j["parent"] != name for j in joints)]
        if len(leaves) != 1:
            raise SpecError(f"{w}: {len(leaves)} leaf links {sorted(leaves)}: give the tip")
        tip = leaves[0]
    if tip not in links:
        raise SpecError(f"{w}: no link {tip!r}")
    chain, link = [], tip
    while link in by_child:
        chain.insert(0, by_child[link])
        link = by_child[link]["parent"]
    movable = [j for j in chain if j["type"] != "fixed"]
    if not movable:
        raise SpecError(f"{w}: no movable joint between the root and {tip!r}")
    robot_joints = [{"name": j["name"], "prismatic": j["type"] == "prismatic", "q_limits": j["q_limits"],
                     "qd_max": j["qd_max"], "qdd_max": None, "drive": None,
                     "friction": {"coulomb": 0.0, "viscous": 0.0}, "theta_offset": 0.0} for j in movable]
    return {"name": snake_case(top.get("name")), "file": w, "convention": "urdf",
            "urdf": {"root": link, "tip": tip, "chain": chain, "joints": joints, "links": links},
            "gravity": [0.0, 0.0, -9.81], "joints": robot_joints, "payload": None, "tcp": [0.0, 0.0, 0.0],
            "dc_bus": None, "aux": 0.0, "dc_link": "shared", "supply_eta": 1.0, "poses": []}


# ---------------------------------------------------------------- model ---------------------


def rot_z(t):
    c, s = ca.cos(t), ca.sin(t)
    return ca.vertcat(ca.horzcat(c, -s, 0, 0), ca.horzcat(s, c, 0, 0), ca.horzcat(0, 0, 1, 0), ca.horzcat(0, 0, 0, 1))


def snap(x):
    # alpha is a constant: exact 0 and +-1 for alpha = 0, +-pi/2 keep the expressions lean.
    return next((v for v in (-1.0, 0.0, 1.0) if abs(x - v) < 1e-15), x)


def rot_x(al):
    c, s = snap(math.cos(al)), snap(math.sin(al))
    return ca.DM([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def trans(x, z):
    return ca.DM([[1, 0, 0, x], [0, 1, 0, 0], [0, 0, 1, z], [0, 0, 0, 1]])


def inertia_matrix(i):
    return ca.DM([[i["xx"], i["xy"], i["xz"]], [i["xy"], i["yy"], i["yz"]], [i["xz"], i["yz"], i["zz"]]])


def dh_kinematics(robot, q):
    """Frames T_0i, joint axes (z, point, revolute) in the base frame, and the tip frame."""
    T = ca.SX.eye(4)
    frames, axes = [], []
    for i, j in enumerate(robot["joints"]):
        theta = q[i] + j["theta_offset"]
        if robot["convention"] == "standard":
            axes.append((T[:3, 2], T[:3, 3], True))  # joint i turns about z of frame i-1
            T = T @ rot_z(theta) @ trans(0, j["d"]) @ trans(j["a"], 0) @ rot_x(j["alpha"])
        else:
            T = T @ rot_x(j["alpha"]) @ trans(j["a"], 0) @ rot_z(theta) @ trans(0, j["d"])
            axes.append((T[:3, 2], T[:3, 3], True))  # joint i turns about z of frame i
        frames.append(T)
    bodies = [(j["link"]["mass"], frames[i], ca.DM(j["link"]["com"]), inertia_matrix(j["link"]["inertia"]), i)
              for i, j in enumerate(robot["joints"])]
    return frames, axes, bodies, frames[-1]


def urdf_kinematics(robot, q):
    """The URDF chain's frames by composing origins and joint motions (definitions["urdf"]):
    per movable joint its child link's frame and its axis (z, point, revolute), the bodies
    (mass, link frame, centre of mass and inertia in the link frame, moving joint) and the tip
    frame. For a prismatic joint the point is the child frame's origin (it moves with the child)."""
    u = robot["urdf"]
    T = {u["root"]: ca.SX.eye(4)}
    moved_by = {u["root"]: -1}
    frames, axes = [], []
    for j in u["chain"]:
        tp = T[j["parent"]] @ ca.DM(j["origin"])
        a = ca.DM(j["axis"])
        k = len(frames)
        if j["type"] == "fixed":
            T[j["child"]] = tp
            moved_by[j["child"]] = k - 1
            continue
        z = tp[:3, :3] @ a
        if j["type"] == "prismatic":
            m = ca.SX.eye(4)
            m[:3, 3] = a * q[k]
            tc = tp @ m
            axes.append((z, tc[:3, 3], False))
        else:
            K = ca.DM([[0, -j["axis"][2], j["axis"][1]], [j["axis"][2], 0, -j["axis"][0]],
                       [-j["axis"][1], j["axis"][0], 0]])
            m = ca.SX.eye(4)
            m[:3, :3] = ca.DM.eye(3) + ca.sin(q[k]) * K + (1 - ca.cos(q[k])) * (K @ K)
            tc = tp @ m
            axes.append((z, tp[:3, 3], True))
        T[j["child"]] = tc
        moved_by[j["child"]] = k
        frames.append(tc)
    # Links on fixed joints off the chain are rigid with the link they hang from.
    grew = True
    while grew:
        grew = False
        for j in u["joints"]:
            if j["parent"] in T and j["child"] not in T:
                if j["type"] != "fixed":
                    raise SpecError(f"{robot['file']}: joint {j['name']} moves a link off the chain")
                T[j["child"]] = T[j["parent"]] @ ca.DM(j["origin"])
                moved_by[j["child"]] = moved_by[j["parent"]]
                grew = True
    bodies = []
    for name in sorted(T):
        b = u["links"].get(name)
        if b is None or moved_by[name] < 0:
            continue  # no inertial, or rigid with the base
        ro = b["origin"]
        i = inertia_matrix(b["inertia"])
        bodies.append((b["mass"], T[name], ca.DM(ro[:3, 3]), ca.DM(ro[:3, :3]) @ i @ ca.DM(ro[:3, :3]).T,
                       moved_by[name]))
    return frames, axes, bodies, T[u["tip"]]


def build(robot, prefix=""):
    """CasADi Functions of the robot: B(q,p), C(q,qd,p), g(q,p), tau(q,qd,qdd,p), the RNEA tau,
    fk(q), tcp(q,qd), with p the payload [m, cx, cy, cz, xx, yy, zz, xy, xz, yz]."""
    n = len(robot["joints"])
    q, qd, qdd, p = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("qdd", n), ca.SX.sym("p", 10)
    kin = urdf_kinematics if robot["convention"] == "urdf" else dh_kinematics
    frames, axes, local, tip = kin(robot, q)
    p_inertia = ca.vertcat(ca.horzcat(p[4], p[7], p[8]), ca.horzcat(p[7], p[5], p[9]), ca.horzcat(p[8], p[9], p[6]))
    local.append((p[0], tip, p[1:4], p_inertia, n - 1))
    # Each body in the base frame: mass, centre of mass, inertia tensor, the joint that moves it.
    bodies = []
    for m, T, com, inertia, i in local:
        R, o = T[:3, :3], T[:3, 3]
        bodies.append((m, o + R @ com, R @ inertia @ R.T, i))
    g0 = ca.DM(robot["gravity"])
    ek, ep = 0, 0
    for m, pc, inertia_w, i in bodies:
        jv = ca.jacobian(pc, q)
        jw = ca.horzcat(*[axes[k][0] if k <= i and axes[k][2] else ca.SX.zeros(3) for k in range(n)])
        v, w = jv @ qd, jw @ qd
        ek += 0.5 * m * ca.dot(v, v) + 0.5 * ca.dot(w, inertia_w @ w)
        ep += -m * ca.dot(g0, pc)
    B = ca.hessian(ek, qd)[0]
    dB = ca.jacobian(ca.vec(B), q)  # row i + n*j (column-major vec) holds dB_ij/dq_k
    d = lambda i, j, k: dB[i + n * j, k]
    C = ca.SX(n, n)
    for i in range(n):
        for j in range(n):
            C[i, j] = sum(0.5 * (d(i, j, k) + d(i, k, j) - d(j, k, i)) * qd[k] for k in range(n))
    g = ca.gradient(ep, q)
    tau = B @ qdd + C @ qd + g
    tcp = tip @ ca.vertcat(ca.DM(robot["tcp"]), 1)
    tcp_pos = tcp[:3]
    fn = lambda name, args, names, outs: ca.Function(  # dense outputs: plain arrays in C
        prefix + name, args, [ca.densify(o) for o in outs], names, [name] if len(outs) == 1 else
        [f"{name}{i}" for i in range(len(outs))], {"cse": True})
    return {
        "B": fn("B", [q, p], ["q", "p"], [B]),
        "C": fn("C", [q, qd, p], ["q", "qd", "p"], [C]),
        "g": fn("g", [q, p], ["q", "p"], [g]),
        "tau": fn("tau", [q, qd, qdd, p], ["q", "qd", "qdd", "p"], [tau]),
        "tau_rnea": fn("tau_rnea", [q, qd, qdd, p], ["q", "qd", "qdd", "p"],
                       [rnea(robot, frames, axes, bodies, q, qd, qdd)]),
        "fk": fn("fk", [q], ["q"], [tip]),
        "tcp": fn("tcp", [q, qd], ["q", "qd"], [tcp_pos, ca.jacobian(tcp_pos, q) @ qd]),
        "omega_check": fn("omega_check", [q, qd], ["q", "qd"], [omega_error(frames, axes, q, qd)]),
    }


def omega_error(frames, axes, q, qd):
    """|w_i - vee(dR_0i/dt R_0i^T)| over the links: guards the joint-axis choice per convention."""
    err, w = [], 0
    for R, (z, _, turns) in zip([f[:3, :3] for f in frames], axes):
        if turns:
            w = w + z * qd[len(err)]
        rdot = ca.reshape(ca.jacobian(ca.vec(R), q) @ qd, 3, 3)
        s = rdot @ R.T
        err.append(ca.vertcat(s[2, 1], s[0, 2], s[1, 0]) - w)
    return ca.vertcat(*err)


def rnea(robot, frames, axes, bodies, q, qd, qdd):
    """Recursive Newton-Euler in base-frame coordinates: a second, independent route to tau."""
    n = len(frames)
    g0 = ca.DM(robot["gravity"])
    w, wd, ao = ca.SX.zeros(3), ca.SX.zeros(3), -g0  # base acceleration -g0 carries gravity
    o_prev = ca.SX.zeros(3)
    forces = []
    for i in range(n):
        z, oz, turns = axes[i]
        # Joint i sits at oz; propagate the origin acceleration from o_prev to oz, add the joint.
        ao = ao + ca.cross(wd, oz - o_prev) + ca.cross(w, ca.cross(w, oz - o_prev))
        if turns:
            w_new = w + z * qd[i]
            wd = wd + z * qdd[i] + ca.cross(w, z * qd[i])
            w = w_new
        else:
            # oz slides along z relative to the link before: Coriolis and relative acceleration.
            ao = ao + 2 * ca.cross(w, z * qd[i]) + z * qdd[i]
        o_prev = oz
        f, nm = ca.SX.zeros(3), ca.SX.zeros(3)
        for m, pc, Iw, k in bodies:
            if k != i:
                continue
            r = pc - oz
            ac = ao + ca.cross(wd, r) + ca.cross(w, ca.cross(w, r))
            fi = m * ac
            f += fi
            nm += Iw @ wd + ca.cross(w, Iw @ w) + ca.cross(pc - oz, fi)  # moment about oz
        forces.append((f, nm, oz))
    tau = [None] * n
    f_out, n_out, o_out = ca.SX.zeros(3), ca.SX.zeros(3), None
    for i in reversed(range(n)):
        f, nm, oz = forces[i]
        if o_out is not None:
            nm = nm + n_out + ca.cross(o_out - oz, f_out)
        f = f + f_out
        tau[i] = ca.dot(axes[i][0], nm if axes[i][2] else f)
        f_out, n_out, o_out = f, nm, oz
    return ca.vertcat(*tau)


def selftest():
    """The derivation against the textbook closed form of a planar two-link arm (standard DH,
    gravity in the plane), before it is trusted with any robot."""
    a1, a2, l1, l2, m1, m2, i1, i2, g = 0.5, 0.4, 0.2, 0.15, 3.0, 2.0, 0.05, 0.03, 9.81
    link = lambda m, x, izz: {"mass": m, "com": [x, 0.0, 0.0],
                              "inertia": {"xx": izz, "yy": izz, "zz": izz, "xy": 0.0, "xz": 0.0, "yz": 0.0}}
    joint = lambda a, body: {"a": a, "alpha": 0.0, "d": 0.0, "theta_offset": 0.0, "link": body}
    robot = {"convention": "standard", "gravity": [0.0, -g, 0.0], "tcp": [0.0, 0.0, 0.0],
             "joints": [joint(a1, link(m1, l1 - a1, i1)), joint(a2, link(m2, l2 - a2, i2))]}
    f = build(robot)
    q, qd, p = [0.7, -1.1], [1.3, -0.4], [0.0] * 10
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    b11 = m1 * l1**2 + m2 * (a1**2 + l2**2 + 2 * a1 * l2 * c2) + i1 + i2
    b12 = m2 * (l2**2 + a1 * l2 * c2) + i2
    h = -m2 * a1 * l2 * s2
    want = {"B": [[b11, b12], [b12, m2 * l2**2 + i2]],
            "C": [[h * qd[1], h * (qd[0] + qd[1])], [-h * qd[0], 0.0]],
            "g": [(m1 * l1 + m2 * a1) * g * math.cos(q[0]) + m2 * l2 * g * math.cos(q[0] + q[1]),
                  m2 * l2 * g * math.cos(q[0] + q[1])]}
    got = {"B": f["B"](q, p), "C": f["C"](q, qd, p), "g": f["g"](q, p)}
    for k in want:
        err = float(np.max(np.abs(np.asarray(got[k]).reshape(np.shape(want[k])) - want[k])))
        if err > 1e-12:
            raise SystemExit(f"self-test failed: planar two-link {k} differs from the closed form by {err:.3e}")


def counts(f):
    ops = sum(1 for k in range(f.n_instructions())
              if f.instruction_id(k) not in (ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, ca.OP_PARAMETER))
    return {"n_instructions": f.n_instructions(), "n_nodes": f.n_nodes(), "n_operations": ops}


# ---------------------------------------------------------------- fixtures ------------------


def payload_vector(robot):
    pl = robot["payload"]
    if pl is None:
        return [0.0] * 10
    i = pl["inertia"]
    return [pl["mass"], *pl["com"], i["xx"], i["yy"], i["zz"], i["xy"], i["xz"], i["yz"]]


def speed_limit(j):
    lim = j["qd_max"]
    d = j["drive"]
    if d and d["motor"].get("speed_max"):
        s = d["motor"]["speed_max"] / abs(d["N"])
        lim = s if lim is None else min(lim, s)
    return lim


def rows(m):
    return np.asarray(m).tolist()


def col(m):
    return np.asarray(m).ravel().tolist()


def sample_states(robot, fns, p):
    rng = random.Random(zlib.crc32(robot["name"].encode()))
    n = len(robot["joints"])
    qs, qds, qdds = [], [], []
    for _ in range(N_STATES):
        q, qd, qdd = [], [], []
        for j in robot["joints"]:
            lo, hi = j["q_limits"] or (-math.pi, math.pi)
            v = speed_limit(j) or 2.0
            a = j["qdd_max"] or 10.0
            q.append(rng.uniform(lo, hi))
            qd.append(rng.uniform(-v, v))
            qdd.append(rng.uniform(-a, a))
        qs.append(q), qds.append(qd), qdds.append(qdd)
    Q, QD, QDD = (ca.DM(np.array(x).T) for x in (qs, qds, qdds))
    N = N_STATES
    P = ca.repmat(ca.DM(p), 1, N)
    out = {k: fns[k].map(N) for k in ("B", "C", "g", "tau", "tau_rnea", "fk", "tcp", "omega_check")}
    Bs, Cs, gs = out["B"](Q, P), out["C"](Q, QD, P), out["g"](Q, P)
    taus, rneas = out["tau"](Q, QD, QDD, P), out["tau_rnea"](Q, QD, QDD, P)
    fks = out["fk"](Q)
    tcp_p, tcp_v = out["tcp"](Q, QD)
    # Two internal cross-checks of the derivation: Newton-Euler against Lagrange, and the joint
    # axes against the angular velocity read off dR/dt R^T.
    rnea_err = float(ca.mmax(ca.fabs(rneas - taus))) / float(ca.mmax(ca.fabs(taus)))
    omega_err = float(ca.mmax(ca.fabs(out["omega_check"](Q, QD))))
    if rnea_err > 1e-10 or omega_err > 1e-10:
        raise SystemExit(f"{robot['name']}: internal check failed: RNEA vs Lagrange {rnea_err:.3e}, "
                         f"angular velocity {omega_err:.3e}")
    states = []
    for s in range(N):
        states.append({
            "q": qs[s], "qd": qds[s], "qdd": qdds[s],
            "B": rows(Bs[:, s * n:(s + 1) * n]), "C": rows(Cs[:, s * n:(s + 1) * n]),
            "g": col(gs[:, s]), "tau": col(taus[:, s]),
            "fk": rows(fks[:, s * 4:(s + 1) * 4]),
            "tcp_position": col(tcp_p[:, s]), "tcp_velocity": col(tcp_v[:, s]),
        })
    return states


def trapezoid(t, q0, dq, T, ta):
    """q, qd, qdd of the synchronised trapezoidal profile at times t (array), per joint rows."""
    v = dq / (T - ta)
    a = v / ta
    t = t[None, :]
    acc, dec = t < ta, t > T - ta
    tq = T - t
    q = np.where(acc, 0.5 * a[:, None] * t ** 2,
                 np.where(dec, dq[:, None] - 0.5 * a[:, None] * tq ** 2, 0.5 * a[:, None] * ta ** 2 + v[:, None] * (t - ta)))
    qd = np.where(acc, a[:, None] * t, np.where(dec, a[:, None] * tq, v[:, None] + 0 * t))
    qdd = np.where(acc, a[:, None] + 0 * t, np.where(dec, -a[:, None] + 0 * t, 0 * t))
    return q0[:, None] + q, qd, qdd


def resistance(m):
    """Winding resistance at the winding temperature (`rs` is given at 20 C)."""
    t = m["winding_temperature"]
    return m["rs"] if t == 20.0 else m["rs"] * (1.0 + m["copper_coefficient"] * (t - 20.0))


def drive_power(robot, tau, qd, qdd):
    """Per-time-point power parts (arrays over time) from the arm's joint torques (n x K).

    Returns the parts (P is the sum of the drives' DC-link powers), the peak phase voltage and
    q current, and per joint its DC-link power, the joint torque before the gear (rigid body
    plus joint friction) and the motor torque (the joint torque for a joint without a drive)."""
    parts = {k: np.zeros(tau.shape[1]) for k in
             ("P", "copper", "friction", "mechanical", "gear_loss", "rotor", "joint_friction", "inverter")}
    vmax, imax = 0.0, 0.0
    p_dc, tau_joint, tau_motor = [], [], []
    for i, j in enumerate(robot["joints"]):
        mech = tau[i] * qd[i]
        parts["mechanical"] = parts["mechanical"] + mech
        tj = tau[i]
        fr = j["friction"]
        if fr["coulomb"] != 0.0 or fr["viscous"] != 0.0:
            # Joint-side friction: a loss on the joint, before the gear.
            tf = fr["coulomb"] * np.sign(qd[i]) + fr["viscous"] * qd[i]
            tj = tau[i] + tf
            parts["joint_friction"] = parts["joint_friction"] + tf * qd[i]
            mech = tj * qd[i]
        tau_joint.append(tj)
        d = j["drive"]
        if d is None:
            parts["P"] = parts["P"] + mech
            p_dc.append(mech)
            tau_motor.append(tj)
            continue
        N, eta, eta_b, m = d["N"], d["eta"], d["eta_b"], d["motor"]
        wm, dwm = N * qd[i], N * qdd[i]
        tl = np.where(mech >= 0, tj / (N * eta), tj * eta_b / N)
        fric = m["b"] * wm + m["tau_c"] * np.sign(wm)
        te = tl + fric + m["j"] * dwm
        iq = te / (1.5 * m["pole_pairs"] * m["psi_m"])
        rs = resistance(m)
        cu = 1.5 * rs * iq ** 2
        pi = cu + wm * te
        parts["P"] = parts["P"] + cu + wm * te
        inv = d["inverter"]
        if inv is not None:
            # Average loss of a 3-phase 2-level inverter, sinusoidal phase currents of amplitude
            # I = |i_q| (i_d = 0): per phase (2/pi) (V_th + f_sw E_sw) I + r_on I^2 / 2.
            cur = np.abs(iq)
            pinv = 3.0 * ((2.0 / math.pi) * (inv["v_threshold"] + inv["switching_frequency"]
                                             * inv["switching_energy"]) * cur + inv["r_on"] * cur ** 2 / 2.0)
            parts["P"] = parts["P"] + pinv
            parts["inverter"] = parts["inverter"] + pinv
            pi = pi + pinv
        p_dc.append(pi)
        tau_motor.append(te)
        parts["copper"] = parts["copper"] + cu
        parts["friction"] = parts["friction"] + wm * fric
        parts["gear_loss"] = parts["gear_loss"] + wm * tl - mech
        parts["rotor"] = parts["rotor"] + wm * m["j"] * dwm
        # Steady-state d-q voltages with i_d = 0, di_q/dt neglected (for the feasibility check).
        we = m["pole_pairs"] * wm
        ud, uq = -m["lq"] * we * iq, rs * iq + m["psi_m"] * we
        vmax = max(vmax, float(np.max(np.hypot(ud, uq))))
        imax = max(imax, float(np.max(np.abs(iq))))
    return parts, vmax, imax, p_dc, tau_joint, tau_motor


POLICIES = ("net", "no_regen", "regen_efficiency")


def policy(name, P):
    """The DC-link power a regeneration policy passes on to the supply."""
    if name == "net":
        return P
    if name == "no_regen":
        return np.maximum(P, 0)
    return np.where(P > 0, P, REGEN_ETA * P)


def supply(P, eta_s):
    """Grid power for the power P after the policy: the supply loses in both directions."""
    if eta_s == 1.0:
        return P
    return np.where(P >= 0, P / eta_s, P * eta_s)


def after_policy(name, topology, parts, p_dc):
    if topology == "shared":
        return policy(name, parts["P"])
    out = np.zeros_like(parts["P"])
    for p in p_dc:
        out = out + policy(name, p)
    return out


def has_inverter(j):
    return j["drive"] is not None and j["drive"]["inverter"] is not None


def has_joint_friction(j):
    return j["friction"]["coulomb"] != 0.0 or j["friction"]["viscous"] != 0.0


def motion_energy(robot, fns, p, q0, q1, T, frac):
    q0, dq = np.array(q0), np.array(q1) - np.array(q0)
    ta = frac * T
    tau_fn = fns["tau"]
    joints = robot["joints"]

    def tau_at(t):
        q, qd, qdd = trapezoid(t, q0, dq, T, ta)
        tau = np.asarray(tau_fn.map(len(t))(q, qd, qdd, ca.repmat(ca.DM(p), 1, len(t))))
        return tau, qd, qdd

    def signals(t, topology):
        """Everything whose sign change kinks the integrand: the arm's joint torques and the
        DC-link power (as always), and with the new losses the joint torques with friction
        (gear mode), the motor torques (inverter loss |i_q|), each drive's DC-link power
        (per-drive links) and the power after the policy (supply efficiency)."""
        tau, qd, qdd = tau_at(t)
        parts, _, _, p_dc, tj, te = drive_power(robot, tau, qd, qdd)
        rows = [tau, parts["P"][None, :]]
        rows += [tj[i][None, :] for i, j in enumerate(joints) if has_joint_friction(j)]
        rows += [te[i][None, :] for i, j in enumerate(joints) if has_inverter(j)]
        if topology == "per_drive":
            rows += [x[None, :] for x in p_dc]
            if robot["supply_eta"] != 1.0:
                rows += [after_policy(k, topology, parts, p_dc)[None, :] for k in POLICIES]
        return np.vstack(rows)

    def find_breaks(topology):
        # Split each phase where a signal changes sign: the policies, the lossy gear, the
        # inverter's |i_q| and the supply make the integrand kink there, which a fixed rule
        # would resolve only to O(h^2).
        phases = [(0.0, ta), (ta, T - ta), (T - ta, T)]
        breaks = []
        for a, b in phases:
            if b - a <= 0:
                continue
            grid = np.linspace(a, b, 257)
            # Sample strictly inside the phase: at its ends the profile switches branch.
            inner = np.concatenate([[a + 1e-12 * (b - a)], grid[1:-1], [b - 1e-12 * (b - a)]])
            s = signals(inner, topology)
            pts = [a]
            for k in range(len(inner) - 1):
                for r in range(s.shape[0]):
                    if s[r, k] * s[r, k + 1] < 0:
                        lo, hi, slo = inner[k], inner[k + 1], s[r, k]
                        for _ in range(200):
                            mid = 0.5 * (lo + hi)
                            if mid in (lo, hi):
                                break
                            sm = signals(np.array([mid]), topology)[r, 0]
                            lo, hi = (mid, hi) if sm * slo > 0 else (lo, mid)
                        pts.append(0.5 * (lo + hi))
            pts.append(b)
            pts = sorted(set(pts))
            breaks += [(u, v) for u, v in zip(pts[:-1], pts[1:]) if v > u]
        return breaks

    x16, w16 = np.polynomial.legendre.leggauss(16)

    def integrate(breaks, panels, topology):
        ts, ws = [], []
        for a, b in breaks:
            edges = np.linspace(a, b, panels + 1)
            for u, v in zip(edges[:-1], edges[1:]):
                ts.append(0.5 * (u + v) + 0.5 * (v - u) * x16)
                ws.append(0.5 * (v - u) * w16)
        t, w = np.concatenate(ts), np.concatenate(ws)
        tau, qd, qdd = tau_at(t)
        parts, vmax, imax, p_dc, _, _ = drive_power(robot, tau, qd, qdd)
        P = parts["P"]
        e, chopper, supply_loss = {}, {}, {}
        for k in POLICIES:
            after = after_policy(k, topology, parts, p_dc)
            grid = supply(after, robot["supply_eta"])
            e[k] = float(w @ grid)
            chopper[k] = float(w @ (after - P))
            supply_loss[k] = float(w @ (grid - after))
        pe = {k: float(w @ parts[k]) for k in
              ("copper", "friction", "mechanical", "gear_loss", "rotor", "joint_friction", "inverter")}
        if topology == "shared":
            pe["braking"] = float(-(w @ np.minimum(P, 0)))
        else:
            pe["braking"] = float(sum(-(w @ np.minimum(x, 0)) for x in p_dc))
        return e, pe, chopper, supply_loss, vmax, imax

    out = {}
    for topology in ("shared", "per_drive"):
        breaks = find_breaks(topology)
        e, pe, chopper, supply_loss, vmax, imax = integrate(breaks, 8, topology)
        e4 = integrate(breaks, 4, topology)[0]
        err = max(abs(e[k] - e4[k]) / max(abs(e[k]), 1e-300) for k in e)
        out[topology] = {"energy": e, "parts": pe, "chopper": chopper, "supply": supply_loss,
                         "vmax": vmax, "imax": imax, "pieces": len(breaks), "err": err}
    own = out[robot["dc_link"]]
    return {"duration": T, "accel_fraction": frac, "accel_time": ta,
            "energy": own["energy"], "parts": own["parts"], "auxiliary_energy": robot["aux"] * T,
            "peak_phase_voltage": own["vmax"], "peak_q_current": own["imax"],
            "quadrature": {"pieces": own["pieces"], "nodes": own["pieces"] * 8 * 16,
                           "rel_error_estimate": max(out[k]["err"] for k in out)},
            "dc_links": {k: {"energy": out[k]["energy"], "braking": out[k]["parts"]["braking"],
                             "chopper": out[k]["chopper"], "supply": out[k]["supply"]}
                         for k in out}}


def motions(robot, fns, p):
    poses = dict(robot["poses"])
    if "start" in poses and "goal" in poses:
        na, nb = "start", "goal"
        qa, qb = poses[na], poses[nb]
    elif len(robot["poses"]) >= 2:
        (na, qa), (nb, qb) = robot["poses"][0], robot["poses"][1]
    else:  # a documented pair inside the limits: a quarter and three quarters of each range
        lims = [j["q_limits"] or (-math.pi, math.pi) for j in robot["joints"]]
        na, nb = None, None
        qa = [lo + 0.25 * (hi - lo) for lo, hi in lims]
        qb = [lo + 0.75 * (hi - lo) for lo, hi in lims]
    # Stretch the study durations until the speed, acceleration and bus-voltage limits hold.
    tmin = 0.0
    for i, j in enumerate(robot["joints"]):
        dq = abs(qb[i] - qa[i])
        if speed_limit(j):
            tmin = max(tmin, dq / (speed_limit(j) * (1 - ACCEL_FRACTION)))
        if j["qdd_max"]:
            tmin = max(tmin, math.sqrt(dq / ((1 - ACCEL_FRACTION) * ACCEL_FRACTION * j["qdd_max"])))
    scale = max(1.0, tmin / STUDY_DURATIONS[0])
    while True:
        out = [motion_energy(robot, fns, p, qa, qb, T * scale, ACCEL_FRACTION) for T in STUDY_DURATIONS]
        ulim = robot["dc_bus"] / math.sqrt(3) if robot["dc_bus"] else math.inf
        if out[0]["peak_phase_voltage"] <= ulim:
            break
        scale *= 1.1
    return {"q_start": qa, "q_goal": qb, "from_pose": na, "to_pose": nb, "profile": "trapezoidal",
            "regen_eta": REGEN_ETA, "runs": out}


def fnv1a64(data):
    """64-bit FNV-1a of the YAML bytes: lets the Rust tests tell a stale fixture from a wrong model."""
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def fixture(path, tip=None):
    t0 = time.perf_counter()
    robot = load_urdf(path, tip) if path.endswith(".urdf") else load_robot(path)
    fns = build(robot)
    p = payload_vector(robot)
    fx = {
        "robot": robot["name"], "source": robot["file"],
        "source_fnv1a64": fnv1a64(open(path, "rb").read()), "dof": len(robot["joints"]),
        "generator": {"script": "tools/casadi/reference.py", "casadi": ca.__version__,
                      "numpy": np.__version__, "pyyaml": yaml.__version__},
        "definitions": DEFINITIONS,
        "payload": {"mass": p[0], "com": p[1:4],
                    "inertia": dict(zip(("xx", "yy", "zz", "xy", "xz", "yz"), p[4:]))},
        "counts": {k: counts(fns[k]) for k in ("B", "C", "g", "tau", "tau_rnea")},
        "motions": motions(robot, fns, p),
        "states": sample_states(robot, fns, p),
    }
    c = fx["counts"]
    print(f"{robot['name']:>10}: n={fx['dof']}  " + "  ".join(
        f"{k} {c[k]['n_instructions']} instr / {c[k]['n_nodes']} nodes" for k in c)
        + f"  ({time.perf_counter() - t0:.1f} s)")
    for r in fx["motions"]["runs"]:
        print(f"{'':>12}T={r['duration']:.3f} s: net {r['energy']['net']:.6f} J, no_regen "
              f"{r['energy']['no_regen']:.6f} J, eta {r['energy']['regen_efficiency']:.6f} J, "
              f"quadrature rel err {r['quadrature']['rel_error_estimate']:.1e}")
    return fx


def dump(fx, path):
    """Pretty header, one state per line: readable diffs, full double precision (repr)."""
    states = fx.pop("states")
    text = json.dumps(fx, indent=1)[:-2]
    text += ',\n "states": [\n' + ",\n".join("  " + json.dumps(s) for s in states) + "\n ]\n}\n"
    fx["states"] = states
    with open(path, "w") as f:
        f.write(text)


def robot_files():
    return sorted(f for g in ROBOT_GLOBS for f in glob.glob(os.path.join(ROOT, g)))


def urdf_files():
    return [(os.path.join(ROOT, f), tip) for f, tip in URDF_FILES]


def write_all(out):
    os.makedirs(out, exist_ok=True)
    files = robot_files()
    if not files:
        raise SystemExit("no robot YAML found under " + ", ".join(ROBOT_GLOBS))
    names = [load_robot(f)["name"] for f in files]
    for f, name in zip(files, names):
        fx = fixture(f)
        # A test robot may reuse a shipped robot's name (a frozen copy of it): its fixture is
        # then named after its file instead.
        stem = name if names.count(name) == 1 or f.startswith(os.path.join(ROOT, "generated")) \
            else os.path.splitext(os.path.basename(f))[0]
        dump(fx, os.path.join(out, stem + ".casadi.json"))
    for f, tip in urdf_files():
        stem = os.path.splitext(os.path.basename(f))[0]
        dump(fixture(f, tip), os.path.join(out, stem + "_urdf.casadi.json"))
    return files + [f for f, _ in urdf_files()]


def numeric(x):
    if isinstance(x, list):
        return bool(x) and all(numeric(y) for y in x)
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def compare(new, old, where, errors):
    if isinstance(old, dict):
        if not isinstance(new, dict) or set(new) != set(old):
            errors.append(f"{where}: keys differ from the committed fixture")
            return
        if all(isinstance(v, float) for v in old.values()):
            # Parts like gear_loss or rotor work are rounding noise (~1e-15 J) when they vanish
            # physically: scale them with the largest entry of their group, not with themselves.
            compare([new[k] for k in old], list(old.values()), f"{where}{{{', '.join(old)}}}", errors)
            return
        for k in old:
            compare(new[k], old[k], f"{where}.{k}", errors)
    elif where.endswith("rel_error_estimate"):  # rounding noise itself; only its size matters
        if not new < 1e-12:
            errors.append(f"{where}: the quadrature no longer converges ({new!r})")
    elif where.endswith(("generator.casadi", "generator.numpy", "generator.pyyaml")):
        if new != old:
            print(f"note: {where} is {new!r} here, the fixture was made with {old!r}")
    elif numeric(old) and not isinstance(old, int):
        if not numeric(new):
            errors.append(f"{where}: {new!r} is not numeric")
            return
        a, b = np.asarray(new, dtype=float), np.asarray(old, dtype=float)
        if a.shape != b.shape:
            errors.append(f"{where}: shape {a.shape} != committed {b.shape}")
            return
        tol = CHECK_RTOL * max(np.max(np.abs(b)), np.max(np.abs(a)))
        bad = np.abs(a - b) > tol
        if bad.any():
            idx = tuple(int(i) for i in np.argwhere(bad)[0])
            at = "".join(f"[{i}]" for i in idx)
            errors.append(f"{where}{at}: {float(a[idx])!r} != committed {float(b[idx])!r} "
                          f"(tolerance {tol:.3e}; {int(bad.sum())} value(s) differ)")
    elif isinstance(old, list) and isinstance(new, list) and len(new) == len(old):
        for i, (x, y) in enumerate(zip(new, old)):
            compare(x, y, f"{where}[{i}]", errors)
    elif new != old:
        errors.append(f"{where}: {new!r} != committed {old!r}")


def check():
    committed = os.path.join(ROOT, FIXTURES)
    with tempfile.TemporaryDirectory() as tmp:
        files = write_all(tmp)
        errors = []
        names = {os.path.basename(f) for f in glob.glob(os.path.join(tmp, "*.casadi.json"))}
        have = {os.path.basename(f) for f in glob.glob(os.path.join(committed, "*.casadi.json"))}
        for extra in sorted(have - names):
            errors.append(f"{FIXTURES}/{extra}: committed, but no robot YAML produces it")
        for name in sorted(names):
            if name not in have:
                errors.append(f"{FIXTURES}/{name}: missing (run tools/casadi/reference.py --out {FIXTURES})")
                continue
            with open(os.path.join(tmp, name)) as f:
                new = json.load(f)
            with open(os.path.join(committed, name)) as f:
                old = json.load(f)
            compare(new, old, name, errors)
    if errors:
        print(f"CasADi reference check FAILED: {len(errors)} difference(s) beyond {CHECK_RTOL:g} relative "
              f"between a fresh derivation and the committed {FIXTURES}/:", file=sys.stderr)
        for e in errors[:40]:
            print("  " + e, file=sys.stderr)
        print("Either a robot YAML changed (regenerate with `python3 tools/casadi/reference.py --out "
              f"{FIXTURES}` and commit), or the reference or its pinned packages drifted.", file=sys.stderr)
        return 1
    print(f"CasADi reference check passed: {len(files)} robot(s) match the committed fixtures.")
    return 0


def emit_c(out, name="kr5_arc"):
    files = [f for f in robot_files() if load_robot(f)["name"] == name]
    if not files:
        raise SystemExit(f"--emit-c: no robot YAML named {name!r} under " + ", ".join(ROBOT_GLOBS))
    robot = load_robot(files[0])
    fns = build(robot, prefix=f"casadi_{name}_")
    os.makedirs(out, exist_ok=True)
    cg = ca.CodeGenerator(f"{name}_casadi.c", {"with_header": True})
    for k in ("B", "C", "g", "tau", "tau_rnea"):
        cg.add(fns[k])
    cg.generate(out.rstrip("/") + "/")
    with open(os.path.join(out, f"{name}_casadi_counts.json"), "w") as f:
        json.dump({k: counts(fns[k]) for k in ("B", "C", "g", "tau", "tau_rnea")}, f, indent=1)
    print(f"wrote {out}/{name}_casadi.c and .h: casadi_{name}_{{B,C,g,tau,tau_rnea}}, inputs q, qd, "
          "qdd, p = payload [m, cx, cy, cz, xx, yy, zz, xy, xz, yz]; dense outputs, column-major")
    check_c(out, name, fns, robot)


def check_c(out, name, fns, robot):
    """Compiles the emitted C into a shared library, loads it back into CasADi and compares it
    with the SX functions at random states: the C the benchmarks time computes the same thing."""
    cc = shutil.which(os.environ.get("CC", "cc"))
    if cc is None:
        print("note: no C compiler found, the emitted C was not checked")
        return
    so = os.path.join(out, f"{name}_casadi.so")
    subprocess.run([cc, "-O1", "-shared", "-fPIC", "-o", so, os.path.join(out, f"{name}_casadi.c")], check=True)
    rng = random.Random(1)
    n = len(robot["joints"])
    worst = 0.0
    for _ in range(20):
        args = [[rng.uniform(-2, 2) for _ in range(n)] for _ in range(3)] + [payload_vector(robot)]
        for k in ("B", "C", "g", "tau", "tau_rnea"):
            f = fns[k]
            a = args[:f.n_in() - 1] + [args[3]]
            want = np.asarray(f(*a))
            got = np.asarray(ca.external(f.name(), so)(*a))
            worst = max(worst, float(np.max(np.abs(got - want)) / max(np.max(np.abs(want)), 1e-300)))
    if worst > 1e-12:
        raise SystemExit(f"--emit-c: the compiled C differs from the CasADi functions by {worst:.3e}")
    print(f"checked the compiled C against the CasADi functions: worst relative difference {worst:.1e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--out", metavar="DIR", help="write <robot>.casadi.json fixtures into DIR")
    g.add_argument("--check", action="store_true", help=f"regenerate and compare with {FIXTURES}/")
    g.add_argument("--emit-c", metavar="DIR", help="write CasADi-generated C of one robot into DIR")
    ap.add_argument("--robot", default="kr5_arc", help="robot for --emit-c (default: kr5_arc)")
    args = ap.parse_args()
    t0 = time.perf_counter()
    selftest()
    try:
        if args.check:
            rc = check()
        elif args.emit_c:
            emit_c(args.emit_c, args.robot)
            rc = 0
        else:
            write_all(args.out)
            rc = 0
    except SpecError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"({time.perf_counter() - t0:.1f} s)")
    return rc


if __name__ == "__main__":
    sys.exit(main())
