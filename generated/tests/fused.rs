//! The fused functions (several outputs from one set of temporaries) give, bit for bit, what
//! the separate functions give, on every shipped robot, and check their slice lengths.

mod support;

use robot_core::Payload;
use robot_generated::ROBOTS;
use support::{Rng, payload};

#[test]
fn fused_calls_equal_the_separate_calls_bit_for_bit() {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    for shipped in ROBOTS {
        let m = shipped.model;
        let n = m.dof();
        let mut rng = Rng::new(0xf05e ^ n as u64);
        for k in 0..200 {
            let q = rng.vec(n, -3.1, 3.1);
            let qd = rng.vec(n, -3.0, 3.0);
            let qdd = if k % 3 == 0 {
                vec![0.0; n]
            } else {
                rng.vec(n, -10.0, 10.0)
            };
            let pl = if k % 4 == 0 {
                Payload::NONE
            } else {
                payload(&mut rng)
            };
            let (mut b, mut c, mut g) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]);
            let (mut tau, mut v) = (vec![0.0; n], [0.0; 3]);
            m.mass_matrix(&q, &pl, &mut b).unwrap();
            m.coriolis_matrix(&q, &qd, &pl, &mut c).unwrap();
            m.gravity(&q, &pl, &mut g).unwrap();
            m.inverse_dynamics(&q, &qd, &qdd, &pl, &mut tau).unwrap();
            m.tcp_velocity(&q, &qd, &mut v).unwrap();

            let (mut tau2, mut v2) = (vec![0.0; n], [0.0; 3]);
            m.inverse_dynamics_and_tcp_velocity(&q, &qd, &qdd, &pl, &mut tau2, &mut v2)
                .unwrap();
            assert_eq!(bits(&tau2), bits(&tau), "{}: tau", shipped.name);
            assert_eq!(bits(&v2), bits(&v), "{}: tcp velocity", shipped.name);

            let (mut b2, mut tau3) = (vec![0.0; n * n], vec![0.0; n]);
            m.mass_matrix_and_inverse_dynamics(&q, &qd, &qdd, &pl, &mut b2, &mut tau3)
                .unwrap();
            assert_eq!(bits(&b2), bits(&b), "{}: B", shipped.name);
            assert_eq!(bits(&tau3), bits(&tau), "{}: tau", shipped.name);

            let (mut b3, mut c3, mut g3) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]);
            m.mass_coriolis_gravity(&q, &qd, &pl, &mut b3, &mut c3, &mut g3)
                .unwrap();
            assert_eq!(bits(&b3), bits(&b), "{}: B", shipped.name);
            assert_eq!(bits(&c3), bits(&c), "{}: C", shipped.name);
            assert_eq!(bits(&g3), bits(&g), "{}: g", shipped.name);

            let (mut tau4, mut dq, mut dqd) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * n]);
            m.inverse_dynamics_derivatives(&q, &qd, &qdd, &pl, &mut tau4, &mut dq, &mut dqd)
                .unwrap();
            assert_eq!(bits(&tau4), bits(&tau), "{}: tau", shipped.name);
        }
    }
}

#[test]
fn fused_calls_check_every_slice() {
    for shipped in ROBOTS {
        let m = shipped.model;
        let n = m.dof();
        let (z, zz) = (vec![0.0; n], vec![0.0; n * n]);
        let pl = Payload::NONE;
        let (mut t, mut v, mut b, mut c, mut g) = (
            vec![0.0; n],
            [0.0; 3],
            vec![0.0; n * n],
            vec![0.0; n * n],
            vec![0.0; n],
        );
        let e = m
            .inverse_dynamics_and_tcp_velocity(&z[1..], &z, &z, &pl, &mut t, &mut v)
            .unwrap_err();
        assert_eq!((e.argument, e.expected, e.got), ("q", n, n - 1));
        let e = m
            .inverse_dynamics_and_tcp_velocity(&z, &z, &z, &pl, &mut t[1..], &mut v)
            .unwrap_err();
        assert_eq!(e.argument, "tau");
        let e = m
            .mass_matrix_and_inverse_dynamics(&z, &z, &z[1..], &pl, &mut b, &mut t)
            .unwrap_err();
        assert_eq!(e.argument, "qdd");
        let e = m
            .mass_matrix_and_inverse_dynamics(&z, &z, &z, &pl, &mut b[1..], &mut t)
            .unwrap_err();
        assert_eq!(e.argument, "b");
        let e = m
            .mass_coriolis_gravity(&z, &zz[..n - 1], &pl, &mut b, &mut c, &mut g)
            .unwrap_err();
        assert_eq!(e.argument, "qd");
        let e = m
            .mass_coriolis_gravity(&z, &z, &pl, &mut b, &mut c[1..], &mut g)
            .unwrap_err();
        assert_eq!(e.argument, "c");
        let e = m
            .mass_coriolis_gravity(&z, &z, &pl, &mut b, &mut c, &mut g[1..])
            .unwrap_err();
        assert_eq!(e.argument, "g");
        let d = |q: &[f64], tau: &mut [f64], dq: &mut [f64], dqd: &mut [f64]| match m
            .inverse_dynamics_derivatives(q, &z, &z, &pl, tau, dq, dqd)
            .unwrap_err()
        {
            robot_core::DerivativesError::Dimension(e) => (e.argument, e.expected, e.got),
            robot_core::DerivativesError::Unavailable => panic!("{}: no derivatives", shipped.name),
        };
        let (mut dq, mut dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
        assert_eq!(d(&z[1..], &mut t, &mut dq, &mut dqd), ("q", n, n - 1));
        assert_eq!(d(&z, &mut t[1..], &mut dq, &mut dqd).0, "tau");
        assert_eq!(
            d(&z, &mut t, &mut dq[1..], &mut dqd),
            ("dtau_dq", n * n, n * n - 1)
        );
        assert_eq!(d(&z, &mut t, &mut zz.clone(), &mut dqd[1..]).0, "dtau_dqd");
    }
}
