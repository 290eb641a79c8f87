use super::tests_support::*;
use super::*;
use crate::model::{DhConvention, Joint, Link, Robot};
use robot_core::{Cabinet, Inertia, JointLimits, Payload};
use std::f64::consts::FRAC_PI_2;

fn matvec(m: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| (0..n).map(|j| m[i * n + j] * x[j]).sum())
        .collect()
}

fn cholesky_ok(b: &[f64], n: usize) -> bool {
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i * n + k] * l[j * n + k]).sum();
            if i == j {
                let d = b[i * n + i] - s;
                if d <= 0.0 {
                    return false;
                }
                l[i * n + i] = d.sqrt();
            } else {
                l[i * n + j] = (b[i * n + j] - s) / l[j * n + j];
            }
        }
    }
    true
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Independent numeric kinematics: DH matrices multiplied out, per link `(R_0i, p_0i)` of the
/// DH frame `i`.
fn link_poses(robot: &Robot, q: &[f64]) -> Vec<([[f64; 3]; 3], [f64; 3])> {
    let mut t = [[0.0; 4]; 4];
    for (k, row) in t.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    let mul = |x: &[[f64; 4]; 4], y: &[[f64; 4]; 4]| {
        let mut r = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                r[i][j] = (0..4).map(|k| x[i][k] * y[k][j]).sum();
            }
        }
        r
    };
    let mut out = vec![];
    for (i, j) in robot.joints.iter().enumerate() {
        let th = q[i] + j.theta_offset;
        let (st, ct) = th.sin_cos();
        let (sa, ca) = j.alpha.sin_cos();
        let m = match robot.convention {
            DhConvention::Standard => [
                [ct, -st * ca, st * sa, j.a * ct],
                [st, ct * ca, -ct * sa, j.a * st],
                [0.0, sa, ca, j.d],
                [0.0, 0.0, 0.0, 1.0],
            ],
            DhConvention::Modified => [
                [ct, -st, 0.0, j.a],
                [st * ca, ct * ca, -sa, -sa * j.d],
                [st * sa, ct * sa, ca, ca * j.d],
                [0.0, 0.0, 0.0, 1.0],
            ],
        };
        t = mul(&t, &m);
        let r = [0, 1, 2].map(|a| [0, 1, 2].map(|b| t[a][b]));
        out.push((r, [t[0][3], t[1][3], t[2][3]]));
    }
    out
}

/// Kinetic and potential energy from the independent kinematics, by central differences
/// along `qd` (velocities accurate to O(h^2)).
fn energies(robot: &Robot, q: &[f64], qd: &[f64], pl: &Payload) -> (f64, f64) {
    let h = 1e-6;
    let qp: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + h * b).collect();
    let qm: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a - h * b).collect();
    let (p0, pp, pm) = (
        link_poses(robot, q),
        link_poses(robot, &qp),
        link_poses(robot, &qm),
    );
    let n = robot.joints.len();
    let mut bodies: Vec<(usize, f64, [f64; 3], Inertia)> = robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (i, j.link.mass, j.link.com, j.link.inertia))
        .collect();
    bodies.push((n - 1, pl.mass, pl.com, pl.inertia));
    let (mut ek, mut ep) = (0.0, 0.0);
    let apply = |r: &[[f64; 3]; 3], p: &[f64; 3], c: &[f64; 3]| {
        [0, 1, 2].map(|k| p[k] + (0..3).map(|l| r[k][l] * c[l]).sum::<f64>())
    };
    for (i, m, c, inertia) in bodies {
        let x0 = apply(&p0[i].0, &p0[i].1, &c);
        let xp = apply(&pp[i].0, &pp[i].1, &c);
        let xm = apply(&pm[i].0, &pm[i].1, &c);
        let v: Vec<f64> = (0..3).map(|k| (xp[k] - xm[k]) / (2.0 * h)).collect();
        // omega^ = Rdot R^T
        let r = &p0[i].0;
        let mut rd = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                rd[a][b] = (pp[i].0[a][b] - pm[i].0[a][b]) / (2.0 * h);
            }
        }
        let wh = |a: usize, b: usize| (0..3).map(|k| rd[a][k] * r[b][k]).sum::<f64>();
        let w = [wh(2, 1), wh(0, 2), wh(1, 0)];
        // body-frame omega = R^T w
        let wb: Vec<f64> = (0..3)
            .map(|k| (0..3).map(|l| r[l][k] * w[l]).sum())
            .collect();
        let im = inertia.matrix();
        let iw: Vec<f64> = (0..3)
            .map(|k| (0..3).map(|l| im[k][l] * wb[l]).sum())
            .collect();
        ek += 0.5 * m * norm(&v).powi(2) + 0.5 * (0..3).map(|k| wb[k] * iw[k]).sum::<f64>();
        ep -= m * (0..3).map(|k| robot.gravity[k] * x0[k]).sum::<f64>();
    }
    (ek, ep)
}

fn check_robot(robot: &Robot) {
    let dy = derive(robot);
    let n = dy.dof;
    let mut rng = Rng::new(42);
    let mut arena = dy.arena.clone();
    let dbdq: Vec<Vec<Id>> = (0..n as u32)
        .map(|k| arena.diff(&dy.mass_matrix, k))
        .collect();
    let qd_ids: Vec<Option<Id>> = (0..n)
        .map(|i| Some(arena.var(Input::Qd(i).var(n))))
        .collect();
    let bdot_ids = arena.diff_dir(&dy.mass_matrix, &qd_ids);
    let dy2 = Dynamics {
        arena,
        ..dy.clone()
    };
    for trial in 0..40 {
        let q = rng.vec(n, -3.0, 3.0);
        let qd = rng.vec(n, -2.0, 2.0);
        let qdd = rng.vec(n, -5.0, 5.0);
        let pl = if trial % 2 == 0 {
            payload()
        } else {
            Payload::NONE
        };
        let ev = |ids: &[Id]| dy2.eval(ids, &q, &qd, &qdd, &pl, &[0.0; 7]);
        let b = ev(&dy.mass_matrix);
        let c = ev(&dy.coriolis_matrix);
        let g = ev(&dy.gravity);
        let tau = ev(&dy.inverse_dynamics);
        assert!(cholesky_ok(&b, n), "B not positive definite at {q:?}");
        for i in 0..n {
            for j in 0..n {
                assert_eq!(b[i * n + j], b[j * n + i]);
            }
        }
        // tau = B qdd + C qd + g
        let bq = matvec(&b, &qdd);
        let cq = matvec(&c, &qd);
        let rhs: Vec<f64> = (0..n).map(|i| bq[i] + cq[i] + g[i]).collect();
        let err: Vec<f64> = (0..n).map(|i| tau[i] - rhs[i]).collect();
        assert!(norm(&err) <= 1e-11 * norm(&tau).max(1.0), "{err:?}");
        // C is exactly the Christoffel form built from the exact dB/dq.
        let dbs: Vec<Vec<f64>> = dbdq.iter().map(|d| ev(d)).collect();
        let mut cmax = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let want: f64 = (0..n)
                    .map(|k| {
                        0.5 * (dbs[k][i * n + j] + dbs[j][i * n + k] - dbs[i][j * n + k]) * qd[k]
                    })
                    .sum();
                cmax = cmax.max((want - c[i * n + j]).abs());
            }
        }
        assert!(
            cmax <= 1e-11 * norm(&c).max(1.0),
            "Christoffel mismatch {cmax}"
        );
        // x^T (Bdot - 2C) x = 0
        let bdot = ev(&bdot_ids);
        let x = rng.vec(n, -1.0, 1.0);
        let s: Vec<f64> = (0..n * n).map(|k| bdot[k] - 2.0 * c[k]).collect();
        let xsx: f64 = (0..n).map(|i| x[i] * matvec(&s, &x)[i]).sum();
        assert!(xsx.abs() <= 1e-11 * norm(&s).max(1.0), "skew {xsx}");
        // Independent physics: kinetic energy and gravity as the gradient of E_p.
        let (ek, _) = energies(robot, &q, &qd, &pl);
        let ek_b = 0.5 * (0..n).map(|i| qd[i] * bq_of(&b, &qd)[i]).sum::<f64>();
        assert!(
            (ek - ek_b).abs() <= 1e-7 * ek.abs().max(1.0),
            "{ek} vs {ek_b}"
        );
        for k in 0..n {
            let h = 1e-6;
            let mut qp = q.clone();
            qp[k] += h;
            let mut qm = q.clone();
            qm[k] -= h;
            let zero = vec![0.0; n];
            let dep = (energies(robot, &qp, &zero, &pl).1 - energies(robot, &qm, &zero, &pl).1)
                / (2.0 * h);
            assert!(
                (dep - g[k]).abs() <= 1e-6 * norm(&g).max(1.0),
                "g[{k}] {dep} vs {}",
                g[k]
            );
        }
        // TCP velocity is the time derivative of the TCP position.
        let h = 1e-6;
        let qp: Vec<f64> = (0..n).map(|i| q[i] + h * qd[i]).collect();
        let qm: Vec<f64> = (0..n).map(|i| q[i] - h * qd[i]).collect();
        let pp = dy2.eval(&dy.tcp_position, &qp, &[], &[], &pl, &[0.0; 7]);
        let pm = dy2.eval(&dy.tcp_position, &qm, &[], &[], &pl, &[0.0; 7]);
        let v = ev(&dy.tcp_velocity);
        for k in 0..3 {
            assert!(((pp[k] - pm[k]) / (2.0 * h) - v[k]).abs() < 1e-7);
        }
        // T_0n matches the multiplied-out DH matrices.
        let t = ev(&dy.forward_kinematics);
        let (r, p) = *link_poses(robot, &q).last().unwrap();
        for a in 0..3 {
            for bb in 0..3 {
                assert!((t[a * 4 + bb] - r[a][bb]).abs() < 1e-12);
            }
            assert!((t[a * 4 + 3] - p[a]).abs() < 1e-12);
        }
    }
}

fn bq_of(b: &[f64], x: &[f64]) -> Vec<f64> {
    matvec(b, x)
}

#[test]
fn six_axis_standard_dh_invariants_and_physics() {
    check_robot(&six_axis());
}

#[test]
fn seven_axis_modified_dh_invariants_and_physics() {
    check_robot(&seven_axis());
}

#[test]
fn planar_two_link_matches_textbook() {
    // Spong, Hutchinson, Vidyasagar, "Robot Modeling and Control", section 7.4.1 (two-link
    // planar elbow arm), gravity along -y of the base frame.
    let (l1, l2, lc1, lc2, m1, m2, i1, i2, g0) = (1.1, 0.8, 0.45, 0.35, 3.0, 2.0, 0.12, 0.07, 9.81);
    let link = |m: f64, l: f64, lc: f64, izz: f64| Link {
        mass: m,
        com: [lc - l, 0.0, 0.0],
        inertia: Inertia {
            xx: 0.01,
            yy: izz,
            zz: izz,
            ..Inertia::ZERO
        },
    };
    let j = |a: f64, l: Link| Joint {
        name: "j".into(),
        a,
        alpha: 0.0,
        d: 0.0,
        theta_offset: 0.0,
        limits: JointLimits::default(),
        link: l,
        drive: None,
        friction: robot_core::JointFriction::ZERO,
        frame: None,
    };
    let r = Robot {
        name: "planar2".into(),
        convention: DhConvention::Standard,
        gravity: [0.0, -g0, 0.0],
        joints: vec![j(l1, link(m1, l1, lc1, i1)), j(l2, link(m2, l2, lc2, i2))],
        cabinet: Cabinet::default(),
        payload: Payload::NONE,
        tcp: [0.0; 3],
        poses: vec![],
    };
    let dy = derive(&r);
    let mut rng = Rng::new(3);
    for _ in 0..100 {
        let q = rng.vec(2, -3.0, 3.0);
        let qd = rng.vec(2, -2.0, 2.0);
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let d11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let d12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let d22 = m2 * lc2 * lc2 + i2;
        let h = -m2 * l1 * lc2 * s2;
        let cm = [h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0];
        let g1 = (m1 * lc1 + m2 * l1) * g0 * q[0].cos() + m2 * lc2 * g0 * (q[0] + q[1]).cos();
        let g2 = m2 * lc2 * g0 * (q[0] + q[1]).cos();
        let ev = |ids: &[Id]| dy.eval(ids, &q, &qd, &[], &Payload::NONE, &[0.0; 7]);
        let close = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + y.abs()))
        };
        assert!(close(&ev(&dy.mass_matrix), &[d11, d12, d12, d22]));
        assert!(close(&ev(&dy.coriolis_matrix), &cm));
        assert!(close(&ev(&dy.gravity), &[g1, g2]));
    }
}

#[test]
fn alpha_multiples_of_half_pi_fold_exactly() {
    assert_eq!(frames::exact_cos_sin(FRAC_PI_2), (0.0, 1.0));
    assert_eq!(frames::exact_cos_sin(-FRAC_PI_2), (0.0, -1.0));
    assert_eq!(frames::exact_cos_sin(std::f64::consts::PI), (-1.0, 0.0));
    assert_eq!(frames::exact_cos_sin(0.0), (1.0, 0.0));
    let (c, s) = frames::exact_cos_sin(0.7);
    assert_eq!((c, s), (0.7f64.cos(), 0.7f64.sin()));
}

#[test]
fn pmsm_matches_robot_core() {
    let r = six_axis();
    let dy = derive(&r);
    let mut rng = Rng::new(5);
    for (i, j) in r.joints.iter().enumerate() {
        let m = j.drive.unwrap().motor;
        let e = dy.pmsm[i].as_ref().unwrap();
        for _ in 0..20 {
            let s = robot_core::PmsmState {
                i_d: rng.range(-5.0, 5.0),
                i_q: rng.range(-10.0, 10.0),
            };
            let (ud, uq, wm) = (
                rng.range(-50.0, 50.0),
                rng.range(-50.0, 50.0),
                rng.range(-300.0, 300.0),
            );
            let want = robot_core::pmsm::derivatives(&m, s, ud, uq, wm);
            let got = dy.eval(
                &e.derivatives,
                &[0.0; 6],
                &[],
                &[],
                &Payload::NONE,
                &[s.i_d, s.i_q, ud, uq, wm, 0.0, 0.0],
            );
            let tol = |x: f64| 1e-12 * (1.0 + x.abs());
            assert!((got[0] - want.di_d).abs() <= tol(want.di_d) * 1e3);
            assert!((got[1] - want.di_q).abs() <= tol(want.di_q) * 1e3);
            assert!((got[2] - want.tau_e).abs() <= tol(want.tau_e));
            let (dd, dq) = (rng.range(-1e3, 1e3), rng.range(-1e3, 1e3));
            let (wd, wq) = robot_core::pmsm::voltages(&m, s, dd, dq, wm);
            let got = dy.eval(
                &e.voltages,
                &[0.0; 6],
                &[],
                &[],
                &Payload::NONE,
                &[s.i_d, s.i_q, 0.0, 0.0, wm, dd, dq],
            );
            assert!((got[0] - wd).abs() <= tol(wd) * 10.0 && (got[1] - wq).abs() <= tol(wq) * 10.0);
        }
    }
}

/// The URDF test arm with prismatic joints (one on a skewed axis).
fn prismatic_arm() -> Robot {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fixtures/urdf/prismatic_arm.urdf");
    crate::load(&path).unwrap()
}

/// The regrouped parameters give the torques, B, C and g of the links' own parameters, with
/// fewer operations in every dynamics function.
#[test]
fn regrouped_parameters_give_the_same_dynamics_with_fewer_operations() {
    let mut rng = Rng::new(11);
    for robot in [six_axis(), seven_axis(), prismatic_arm()] {
        let (dy, own) = (derive(&robot), super::derive_from(&robot, false));
        let n = dy.dof;
        let pl = payload();
        for _ in 0..5 {
            let q = rng.vec(n, -2.5, 2.5);
            let qd = rng.vec(n, -2.0, 2.0);
            let qdd = rng.vec(n, -3.0, 3.0);
            for ((name, a), (_, b)) in dy.functions().into_iter().zip(own.functions()) {
                let va = dy.eval(a, &q, &qd, &qdd, &pl, &[0.0; 7]);
                let vb = own.eval(b, &q, &qd, &qdd, &pl, &[0.0; 7]);
                let scale = vb.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for (x, y) in va.iter().zip(&vb) {
                    assert!((x - y).abs() <= 1e-12 * scale, "{name}: {x} against {y}");
                }
            }
        }
        for ((name, a), (_, b)) in dy.functions().into_iter().zip(own.functions()) {
            let (ca, cb) = (
                dy.arena.op_count(a).arithmetic(),
                own.arena.op_count(b).arithmetic(),
            );
            eprintln!("{name}: {cb} -> {ca} operations");
            if [
                "mass_matrix",
                "coriolis_matrix",
                "gravity",
                "inverse_dynamics",
            ]
            .contains(&name)
            {
                assert!(ca < cb, "{name}: {ca} operations regrouped, {cb} without");
            } else {
                assert_eq!(ca, cb, "{name} does not use the inertial parameters");
            }
        }
    }
}

#[test]
fn agrees_with_the_numeric_reference_model() {
    use robot_core::RobotDynamics;
    // Joint frames from URDF: a skewed revolute axis, and prismatic joints (one on a skewed
    // axis) whose travel enters the expressions as it is.
    let urdf = |rel: &str| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
        let mut r = crate::load(&path).unwrap();
        r.tcp = [0.05, -0.02, 0.1];
        r
    };
    let prismatic = urdf("../tests/fixtures/urdf/prismatic_arm.urdf");
    assert!(prismatic.has_prismatic_joints());
    for r in [
        six_axis(),
        seven_axis(),
        prismatic,
        urdf("../generated/robots/urdf/ur5.urdf"),
    ] {
        let dy = derive(&r);
        let n = dy.dof;
        let model = crate::numeric::NumericModel::new(r.clone());
        let mut rng = Rng::new(99);
        let rel = |a: &[f64], b: &[f64]| {
            let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
            norm(&d) / norm(b).max(1e-300)
        };
        for trial in 0..50 {
            let q = rng.vec(n, -3.0, 3.0);
            let qd = rng.vec(n, -2.0, 2.0);
            let qdd = rng.vec(n, -5.0, 5.0);
            let pl = if trial % 2 == 0 {
                payload()
            } else {
                Payload::NONE
            };
            let ev = |ids: &[Id]| dy.eval(ids, &q, &qd, &qdd, &pl, &[0.0; 7]);
            let mut b = vec![0.0; n * n];
            let mut c = vec![0.0; n * n];
            let mut g = vec![0.0; n];
            let mut tau = vec![0.0; n];
            model.mass_matrix(&q, &pl, &mut b).unwrap();
            model.coriolis_matrix(&q, &qd, &pl, &mut c).unwrap();
            model.gravity(&q, &pl, &mut g).unwrap();
            model
                .inverse_dynamics(&q, &qd, &qdd, &pl, &mut tau)
                .unwrap();
            assert!(rel(&ev(&dy.mass_matrix), &b) < 1e-12);
            assert!(rel(&ev(&dy.coriolis_matrix), &c) < 1e-12);
            assert!(rel(&ev(&dy.gravity), &g) < 1e-12);
            assert!(rel(&ev(&dy.inverse_dynamics), &tau) < 1e-12);
            let mut t = [[0.0; 4]; 4];
            model.forward_kinematics(&q, &mut t).unwrap();
            let tf: Vec<f64> = t.iter().flatten().copied().collect();
            assert!(rel(&ev(&dy.forward_kinematics), &tf) < 1e-12);
            let mut v = [0.0; 3];
            model.tcp_velocity(&q, &qd, &mut v).unwrap();
            assert!(rel(&ev(&dy.tcp_velocity), &v) < 1e-12);
        }
    }
}

#[test]
fn inverse_dynamics_derivatives_are_the_derivatives_of_tau() {
    // d tau / d qd: the rigid-body torque is a quadratic polynomial in qd, so a central
    // difference with a unit step is exact up to rounding. d tau / d q: Richardson-extrapolated
    // central differences (error O(h^4)).
    for r in [six_axis(), seven_axis(), prismatic_arm()] {
        let dy = derive(&r);
        let n = dy.dof;
        let mut rng = Rng::new(7);
        for trial in 0..10 {
            let q = rng.vec(n, -3.0, 3.0);
            let qd = rng.vec(n, -2.0, 2.0);
            let qdd = rng.vec(n, -5.0, 5.0);
            let pl = if trial % 2 == 0 {
                payload()
            } else {
                Payload::NONE
            };
            let tau =
                |q: &[f64], qd: &[f64]| dy.eval(&dy.inverse_dynamics, q, qd, &qdd, &pl, &[0.0; 7]);
            let all = dy.eval(
                &dy.inverse_dynamics_derivatives(),
                &q,
                &qd,
                &qdd,
                &pl,
                &[0.0; 7],
            );
            assert_eq!(&all[..n], &tau(&q, &qd)[..], "tau itself");
            let (dq, dqd) = all[n..].split_at(n * n);
            let scale = 1.0 + tau(&q, &qd).iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for j in 0..n {
                let at = |x: &[f64], j: usize, h: f64| {
                    let mut y = x.to_vec();
                    y[j] += h;
                    y
                };
                let (p, m) = (tau(&q, &at(&qd, j, 1.0)), tau(&q, &at(&qd, j, -1.0)));
                let central = |h: f64| -> Vec<f64> {
                    let (p, m) = (tau(&at(&q, j, h), &qd), tau(&at(&q, j, -h), &qd));
                    p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
                };
                let (d1, d2) = (central(2e-3), central(1e-3));
                for i in 0..n {
                    let exact = (p[i] - m[i]) / 2.0;
                    assert!(
                        (dqd[i * n + j] - exact).abs() <= 1e-13 * scale,
                        "{}: d tau_{i} / d qd_{j} = {} vs {exact}",
                        r.name,
                        dqd[i * n + j]
                    );
                    let fd = (4.0 * d2[i] - d1[i]) / 3.0;
                    assert!(
                        (dq[i * n + j] - fd).abs() <= 1e-8 * scale,
                        "{}: d tau_{i} / d q_{j} = {} vs {fd}",
                        r.name,
                        dq[i * n + j]
                    );
                }
            }
        }
    }
}

/// The two forms of C (momentum and composite-body) agree, whichever is emitted.
#[test]
fn both_forms_of_the_coriolis_matrix_agree() {
    let mut rng = Rng::new(5);
    for robot in [six_axis(), seven_axis(), prismatic_arm()] {
        let dy = derive(&robot);
        let n = dy.dof;
        for _ in 0..5 {
            let q = rng.vec(n, -2.5, 2.5);
            let qd = rng.vec(n, -2.0, 2.0);
            let a = dy.eval(&dy.coriolis_matrix, &q, &qd, &[], &payload(), &[0.0; 7]);
            let b = dy.eval(&dy.coriolis_other, &q, &qd, &[], &payload(), &[0.0; 7]);
            let scale = a.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            for (k, (x, y)) in a.iter().zip(&b).enumerate() {
                assert!((x - y).abs() <= 1e-12 * scale, "entry {k}: {x} against {y}");
            }
        }
        let (c, other) = (
            dy.arena.op_count(&dy.coriolis_matrix).arithmetic(),
            dy.arena.op_count(&dy.coriolis_other).arithmetic(),
        );
        assert!(
            c <= other,
            "the emitted C has {c} operations, the other form {other}"
        );
    }
}
