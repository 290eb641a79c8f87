"""numpy in and out: dtypes, shapes, batches equal to single calls, bad values."""

import threading
import time

import numpy as np
import pytest

import robot_energy as re
from conftest import REPO

SHIPPED = re.Robot.shipped()


@pytest.fixture(scope="module")
def kr5():
    return re.Robot.load("kr5_arc")


def states(robot, count, seed=3):
    rng = np.random.default_rng(seed)
    return rng.uniform(-2.0, 2.0, (3, count, robot.dof))


@pytest.mark.parametrize("name", SHIPPED)
def test_batched_equals_single(name):
    robot = re.Robot.load(name)
    n = robot.dof
    q, qd, qdd = states(robot, 50)
    for payload in (None, 3.0):
        B = robot.mass_matrix(q, payload=payload)
        C = robot.coriolis_matrix(q, qd, payload=payload)
        g = robot.gravity(q, payload=payload)
        tau = robot.inverse_dynamics(q, qd, qdd, payload=payload)
        assert B.shape == (50, n, n) and C.shape == (50, n, n)
        assert g.shape == (50, n) and tau.shape == (50, n)
        for k in range(50):
            np.testing.assert_array_equal(B[k], robot.mass_matrix(q[k], payload=payload))
            np.testing.assert_array_equal(
                C[k], robot.coriolis_matrix(q[k], qd[k], payload=payload)
            )
            np.testing.assert_array_equal(g[k], robot.gravity(q[k], payload=payload))
            np.testing.assert_array_equal(
                tau[k], robot.inverse_dynamics(q[k], qd[k], qdd[k], payload=payload)
            )
    T = robot.forward_kinematics(q)
    v = robot.tcp_velocity(q, qd)
    assert T.shape == (50, 4, 4) and v.shape == (50, 3)
    for k in range(50):
        np.testing.assert_array_equal(T[k], robot.forward_kinematics(q[k]))
        np.testing.assert_array_equal(v[k], robot.tcp_velocity(q[k], qd[k]))


def test_dynamics_are_consistent(kr5):
    """tau = B qdd + C qd + g, B symmetric, a homogeneous transform."""
    q, qd, qdd = states(kr5, 1)
    q, qd, qdd = q[0], qd[0], qdd[0]
    B = kr5.mass_matrix(q)
    np.testing.assert_allclose(B, B.T, atol=1e-12)
    tau = kr5.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(
        tau, B @ qdd + kr5.coriolis_matrix(q, qd) @ qd + kr5.gravity(q), rtol=1e-9, atol=1e-9
    )
    T = kr5.forward_kinematics(q)
    np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
    np.testing.assert_array_equal(T[3], [0, 0, 0, 1])
    assert all(a.dtype == np.float64 for a in (B, tau, T))


@pytest.mark.parametrize("source", ["kr5_arc", "generated/robots/kr5_arc.yaml"])
def test_derivatives_are_the_derivatives_of_tau(source):
    """d tau/d qd exactly (tau is quadratic in qd: a unit central difference is exact), d tau/d q
    to central-difference accuracy; shipped (generated) and file (interpreted) robots agree."""
    robot = re.Robot.load(source if source == "kr5_arc" else str(REPO / source))
    q, qd, qdd = (x[0] for x in states(robot, 1))
    dq, dqd = robot.inverse_dynamics_derivatives(q, qd, qdd)
    n = robot.dof
    assert dq.shape == (n, n) and dqd.shape == (n, n)
    eye = np.eye(n)
    for j in range(n):
        fd = (robot.inverse_dynamics(q, qd + eye[j], qdd) - robot.inverse_dynamics(q, qd - eye[j], qdd)) / 2
        np.testing.assert_allclose(dqd[:, j], fd, rtol=1e-10, atol=1e-10)
        h = 1e-6
        fd = (robot.inverse_dynamics(q + h * eye[j], qd, qdd) - robot.inverse_dynamics(q - h * eye[j], qd, qdd)) / (2 * h)
        np.testing.assert_allclose(dq[:, j], fd, rtol=1e-6, atol=1e-6)
    batch = robot.inverse_dynamics_derivatives(*states(robot, 4))
    assert batch.shape == (4, 2, n, n)


def test_input_kinds_are_converted(kr5):
    q = kr5.poses["start"]
    ref = kr5.gravity(q)
    np.testing.assert_array_equal(kr5.gravity(list(q)), ref)
    np.testing.assert_array_equal(kr5.gravity(tuple(q)), ref)
    # Non-contiguous views and other byte orders are read as values.
    wide = np.repeat(q, 2)[::2]
    assert not wide.flags.c_contiguous
    np.testing.assert_array_equal(kr5.gravity(wide), ref)
    np.testing.assert_array_equal(kr5.gravity(q.astype(">f8")), ref)
    # Integers and float32 are converted to float64.
    np.testing.assert_array_equal(kr5.gravity(np.zeros(6, dtype=np.int32)), kr5.gravity(np.zeros(6)))
    q32 = q.astype(np.float32)
    np.testing.assert_array_equal(kr5.gravity(q32), kr5.gravity(q32.astype(np.float64)))
    # A Fortran-ordered batch is read row by row.
    batch = np.asfortranarray(states(kr5, 4)[0])
    np.testing.assert_array_equal(kr5.gravity(batch), kr5.gravity(np.ascontiguousarray(batch)))


@pytest.mark.parametrize(
    "bad",
    [
        np.zeros(6, dtype=np.complex128),
        np.array(["a"] * 6),
        np.array([object()] * 6, dtype=object),
        "0,0,0,0,0,0",
        None,
    ],
)
def test_wrong_dtype_is_a_type_error(kr5, bad):
    with pytest.raises(TypeError, match="q"):
        kr5.gravity(bad)


@pytest.mark.parametrize("shape", [(5,), (7,), (), (2, 5), (2, 3, 6), (6, 1)])
def test_wrong_shape_is_a_value_error(kr5, shape):
    with pytest.raises(ValueError, match=r"q: expected shape \(6,\) or \(N, 6\)"):
        kr5.mass_matrix(np.zeros(shape))


def test_mismatched_arguments(kr5):
    with pytest.raises(ValueError, match="qd"):
        kr5.inverse_dynamics(np.zeros(6), np.zeros(5), np.zeros(6))
    with pytest.raises(ValueError, match="batch of 3 states"):
        kr5.inverse_dynamics(np.zeros((3, 6)), np.zeros((4, 6)), np.zeros((3, 6)))
    with pytest.raises(ValueError, match="single state"):
        kr5.coriolis_matrix(np.zeros((3, 6)), np.zeros(6))


def test_empty_batch(kr5):
    assert kr5.inverse_dynamics(*np.zeros((3, 0, 6))).shape == (0, 6)
    assert kr5.mass_matrix(np.zeros((0, 6))).shape == (0, 6, 6)


def test_non_finite_values_are_refused(kr5):
    q = np.zeros(6)
    q[2] = np.nan
    with pytest.raises(ValueError, match=r"q\[2\] is not a finite number"):
        kr5.gravity(q)
    batch = np.zeros((4, 6))
    batch[3, 1] = np.inf
    with pytest.raises(ValueError, match=r"qd\[3, 1\] is not a finite number"):
        kr5.coriolis_matrix(np.zeros((4, 6)), batch)
    # Finite inputs whose result overflows: an error, not inf in the output.
    with pytest.raises(re.InputError, match="not a finite number"):
        kr5.inverse_dynamics(np.zeros(6), np.zeros(6), np.full(6, 1e306), payload=1e6)


@pytest.mark.parametrize("payload", [-1.0, float("nan"), 1e7])
def test_bad_payload(kr5, payload):
    with pytest.raises(re.InputError, match="payload"):
        kr5.gravity(np.zeros(6), payload=payload)


def test_payload_changes_the_dynamics(kr5):
    q = kr5.poses["start"]
    assert not np.array_equal(kr5.gravity(q, payload=5.0), kr5.gravity(q))


def test_batch_runs_without_the_gil(kr5):
    """Another Python thread runs in the middle of a batched call (the GIL is released);
    with the GIL held it could only run at the call's edges."""
    q, qd, qdd = states(kr5, 300_000)
    stamps = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0)

    t = threading.Thread(target=tick)
    t.start()
    try:
        time.sleep(0.01)
        start = time.perf_counter()
        kr5.inverse_dynamics(q, qd, qdd)
        end = time.perf_counter()
    finally:
        done.set()
        t.join()
    lo, hi = start + 0.25 * (end - start), end - 0.25 * (end - start)
    assert any(lo < s < hi for s in stamps), (end - start, len(stamps))


def test_robot_properties(kr5):
    assert kr5.name == "kr5_arc" and kr5.dof == 6
    assert len(kr5.joint_names) == 6
    assert len(kr5.limits) == 6
    lim = kr5.limits[0]
    assert lim.name == kr5.joint_names[0]
    assert lim.q is None or lim.q[0] < lim.q[1]
    assert set(kr5.poses) >= {"start", "goal"}
    assert all(p.shape == (6,) and p.dtype == np.float64 for p in kr5.poses.values())
