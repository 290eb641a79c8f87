//! One link against gravity, trapezoidal move: the energy of Eq. 18 in closed form.
//!
//! With `tau_e = A qdd + Bv qd + G cos q + Tc` (`A = I/N + Jm N`, `Bv = Bm N`, `G = m g l / N`,
//! `Tc = tau_c sign(dq)`) and `P = k tau_e^2 + N qd tau_e` (`k = 3/2 Rs / k_t^2`), every term of
//! `int P dt` is elementary except `int cos q` and `int cos 2q` over the two phases where `q`
//! is quadratic in `t`. Those are Fresnel-type integrals `int_0^h cos(c + b s + a s^2) ds`,
//! evaluated here from the Taylor series of `exp(i (b s + a s^2))` (entire; summed until the
//! terms are below 1e-18 of the sum). Nothing here uses the runtime's quadrature.

mod common;

use common::{G, OneLink, motor};
use robot_energy::energy::{EnergyOptions, Regen, energy};
use robot_energy::trajectory::{Profile, Trajectory};
use robot_energy::{Cabinet, Drive, JointLimits};

/// `int_0^h cos(c + b s + a s^2) ds` by the power series of `y = exp(i (b s + a s^2))`,
/// `y' = i (b + 2 a s) y`: `(n + 1) y_{n+1} = i (b y_n + 2 a y_{n-1})`.
fn fresnel_cos(c: f64, b: f64, a: f64, h: f64) -> f64 {
    // Coefficients times h^n, to keep the numbers in range.
    let (mut prev_re, mut prev_im) = (0.0f64, 0.0f64);
    let (mut cur_re, mut cur_im) = (1.0f64, 0.0f64);
    let (mut s_re, mut s_im) = (h, 0.0);
    for n in 0..400 {
        let nf = n as f64;
        // i * (b h y_n + 2 a h^2 y_{n-1}) / (n + 1)
        let t_re = b * h * cur_re + 2.0 * a * h * h * prev_re;
        let t_im = b * h * cur_im + 2.0 * a * h * h * prev_im;
        let (next_re, next_im) = (-t_im / (nf + 1.0), t_re / (nf + 1.0));
        prev_re = cur_re;
        prev_im = cur_im;
        cur_re = next_re;
        cur_im = next_im;
        let term = h / (nf + 2.0);
        s_re += cur_re * term;
        s_im += cur_im * term;
        if n > 10 && cur_re.hypot(cur_im) < 1e-18 && prev_re.hypot(prev_im) < 1e-18 {
            break;
        }
    }
    let (sc, cc) = c.sin_cos();
    cc * s_re - sc * s_im
}

struct Case {
    q0: f64,
    q1: f64,
    t: f64,
    f: f64,
}

fn closed_form(link: &OneLink, cs: &Case) -> (f64, f64, f64) {
    let d = link.drive.unwrap();
    let m = d.motor;
    let n = d.gear_ratio;
    let kt = m.torque_constant();
    let k = 1.5 * m.rs / (kt * kt);
    let inertia = link.izz + link.mass * link.l * link.l;
    let a_ = inertia / n + m.j * n;
    let bv = m.b * n;
    let gg = link.mass * G * link.l / n;
    let dq = cs.q1 - cs.q0;
    let tc = m.tau_c * dq.signum() * n.signum();
    let ta = cs.f * cs.t;
    let v = dq / (cs.t - ta);
    let al = v / ta;
    let tcr = cs.t - 2.0 * ta;
    let qa = cs.q0 + 0.5 * al * ta * ta;
    let qc = qa + v * tcr;
    // int cos q and int cos 2q per phase.
    let cos1 = |w: f64| fresnel_cos(w * cs.q0, 0.0, w * 0.5 * al, ta);
    let cos2 = |w: f64| {
        if tcr > 0.0 {
            ((w * qc).sin() - (w * qa).sin()) / (w * v)
        } else {
            0.0
        }
    };
    let cos3 = |w: f64| fresnel_cos(w * qc, w * v, -w * 0.5 * al, ta);
    let int_cos = cos1(1.0) + cos2(1.0) + cos3(1.0);
    let int_cos2q = cos1(2.0) + cos2(2.0) + cos3(2.0);
    let int_cos_sq = 0.5 * cs.t + 0.5 * int_cos2q;
    let int_qdd_cos = al * (cos1(1.0) - cos3(1.0));
    let int_qdd2 = 2.0 * ta * al * al;
    let int_qd2 = 2.0 * al * al * ta.powi(3) / 3.0 + v * v * tcr;
    let int_qd_cos = cs.q1.sin() - cs.q0.sin();
    let copper = k
        * (a_ * a_ * int_qdd2
            + bv * bv * int_qd2
            + gg * gg * int_cos_sq
            + tc * tc * cs.t
            + 2.0 * a_ * gg * int_qdd_cos
            + 2.0 * bv * gg * int_qd_cos
            + 2.0 * bv * tc * dq
            + 2.0 * gg * tc * int_cos);
    let mech = link.potential(cs.q1) - link.potential(cs.q0);
    let friction = m.b * n * n * int_qd2 + m.tau_c * (n * dq).abs();
    (copper + mech + friction, copper, friction)
}

fn link(rs: f64, b: f64, tau_c: f64) -> OneLink {
    OneLink {
        mass: 8.0,
        l: 0.35,
        izz: 0.12,
        drive: Some(Drive {
            gear_ratio: 120.0,
            gear_efficiency: 1.0,
            gear_efficiency_backward: 1.0,
            inverter: None,
            motor: motor(rs, b, tau_c),
        }),
        limits: JointLimits::default(),
        cabinet: Cabinet::default(),
    }
}

#[test]
fn fresnel_series_against_elementary_limits() {
    // a = 0: int cos(c + b s) = (sin(c + b h) - sin c) / b.
    let v = fresnel_cos(0.3, 1.7, 0.0, 0.9);
    assert!((v - ((0.3f64 + 1.7 * 0.9).sin() - 0.3f64.sin()) / 1.7).abs() < 1e-15);
    // d/dh of the integral is the integrand.
    let h = 1e-5;
    let fd =
        (fresnel_cos(0.2, 0.5, 1.3, 0.8 + h) - fresnel_cos(0.2, 0.5, 1.3, 0.8 - h)) / (2.0 * h);
    assert!((fd - (0.2f64 + 0.5 * 0.8 + 1.3 * 0.64).cos()).abs() < 1e-9);
}

#[test]
fn single_joint_trapezoid_matches_closed_form() {
    let cases = [
        Case {
            q0: -0.4,
            q1: 1.1,
            t: 1.5,
            f: 0.25,
        },
        Case {
            q0: 0.9,
            q1: -0.7,
            t: 0.8,
            f: 0.5,
        },
        Case {
            q0: 0.0,
            q1: 2.5,
            t: 2.0,
            f: 0.1,
        },
        Case {
            q0: -1.2,
            q1: -1.0,
            t: 3.0,
            f: 0.35,
        },
    ];
    for l in [
        link(0.8, 3e-4, 0.05),
        link(0.8, 0.0, 0.0),
        link(2.5, 1e-3, 0.2),
    ] {
        for cs in &cases {
            let tr =
                Trajectory::ptp(&[cs.q0], &[cs.q1], cs.t, Profile::trapezoid(cs.f), &[]).unwrap();
            let r = energy(&l, &tr, &EnergyOptions::default()).unwrap();
            let (e, copper, friction) = closed_form(&l, cs);
            let rel = (r.energy_j - e).abs() / e.abs();
            assert!(
                rel < 1e-9,
                "energy {} vs closed form {e}: rel {rel:e}",
                r.energy_j
            );
            assert!((r.copper_j - copper).abs() <= 1e-9 * copper.abs());
            // Without friction only rounding of the gear-loss difference remains.
            assert!(
                (r.friction_j - friction).abs() <= 1e-9 * friction.abs().max(e.abs() * 1e-3),
                "friction {} vs {friction}",
                r.friction_j
            );
            assert!(
                r.error_estimate_j <= 1e-9 * e.abs(),
                "estimate {}",
                r.error_estimate_j
            );
            // Net policy with a motion that brakes: regenerated energy is credited in full.
            assert_eq!(r.regen, Regen::Net);
            assert!(
                (r.energy_j - (r.copper_j + r.friction_j + r.mechanical_j + r.rotor_j)).abs()
                    < 1e-9 * e.abs()
            );
            assert!(r.rotor_j.abs() < 1e-9 * e.abs());
        }
    }
}
