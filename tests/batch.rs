//! `robot_energy::batch`: every result equals the single call's bit for bit, for any thread
//! count, on the generated and the numeric model; wrong lengths are errors naming the slice.

#[path = "common/lcg.rs"]
mod lcg;
use lcg::Lcg;
use robot_energy::{Payload, RobotDynamics, batch};

fn check(model: &(dyn RobotDynamics + Sync), count: usize) {
    let n = model.dof();
    let mut rng = Lcg(11);
    let mut draw =
        |scale: f64| -> Vec<f64> { (0..count * n).map(|_| scale * rng.next()).collect() };
    let (q, qd, qdd) = (draw(3.0), draw(2.0), draw(5.0));
    let p = Payload {
        mass: 2.0,
        ..Payload::NONE
    };
    let (mut tau1, mut b1, mut g1) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for threads in [1, 2, 3, 64] {
        let (mut tau, mut b, mut g) = (
            vec![0.0; count * n],
            vec![0.0; count * n * n],
            vec![0.0; count * n],
        );
        batch::inverse_dynamics(model, &q, &qd, &qdd, &p, &mut tau, threads).unwrap();
        batch::mass_matrix(model, &q, &p, &mut b, threads).unwrap();
        batch::gravity(model, &q, &p, &mut g, threads).unwrap();
        for k in 0..count {
            let s = k * n..(k + 1) * n;
            model
                .inverse_dynamics(
                    &q[s.clone()],
                    &qd[s.clone()],
                    &qdd[s.clone()],
                    &p,
                    &mut tau1,
                )
                .unwrap();
            model.mass_matrix(&q[s.clone()], &p, &mut b1).unwrap();
            model.gravity(&q[s.clone()], &p, &mut g1).unwrap();
            assert_eq!(
                bits(&tau[s.clone()]),
                bits(&tau1),
                "{} tau {k}",
                model.name()
            );
            assert_eq!(bits(&b[k * n * n..(k + 1) * n * n]), bits(&b1), "B {k}");
            assert_eq!(bits(&g[s]), bits(&g1), "g {k}");
        }
    }
}

#[test]
fn batches_equal_single_calls_for_any_thread_count() {
    let shipped = robot_generated::find("kr5_arc").unwrap();
    check(shipped.model, 37);
    let numeric = robot_spec::numeric::NumericModel::new(
        robot_spec::load_str(shipped.yaml, shipped.file).unwrap(),
    );
    check(&numeric, 5);
    // No states: nothing to do, no error.
    let mut none: Vec<f64> = vec![];
    batch::gravity(shipped.model, &[], &Payload::NONE, &mut none, 2).unwrap();
}

#[test]
fn wrong_lengths_name_the_slice() {
    let m = robot_generated::find("kr5_arc").unwrap().model;
    let p = Payload::NONE;
    let z = vec![0.0; 4 * 6];
    let mut tau = vec![0.0; 4 * 6];
    let e = batch::inverse_dynamics(m, &z[1..], &z, &z, &p, &mut tau, 2).unwrap_err();
    assert_eq!((e.argument, e.expected, e.got), ("q", 24, 23));
    let e = batch::inverse_dynamics(m, &z, &z, &z[..18], &p, &mut tau, 2).unwrap_err();
    assert_eq!(e.argument, "qdd");
    let e = batch::inverse_dynamics(m, &z, &z, &z, &p, &mut tau[1..], 1).unwrap_err();
    assert_eq!(e.argument, "tau");
    let mut b = vec![0.0; 4 * 36 + 5];
    let e = batch::mass_matrix(m, &z, &p, &mut b, 2).unwrap_err();
    assert_eq!((e.argument, e.expected, e.got), ("b", 144, 149));
}
