//! Test robots and a seeded generator shared by the unit tests.
use crate::model::{DhConvention, Joint, Link, Robot};
use robot_core::{Cabinet, Drive, Inertia, JointFriction, JointLimits, Motor, Payload};
use std::f64::consts::FRAC_PI_2;

/// A deterministic generator (SplitMix64) so the tests need no extra dependency.
pub(crate) struct Rng(u64);
impl Rng {
    pub(crate) fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub(crate) fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    pub(crate) fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(lo, hi)).collect()
    }
}

fn motor(k: f64) -> Motor {
    Motor {
        pole_pairs: 4,
        rs: 0.4 * k,
        ld: 1.1e-3 * k,
        lq: 1.3e-3 * k,
        psi_m: 0.08 * k,
        j: 1.2e-4 * k,
        b: 1e-4,
        tau_c: 0.0,
        i_max: None,
        speed_max: None,
        winding_temperature: 20.0,
        copper_coefficient: 0.00393,
    }
}

/// A joint with a link whose mass properties come from `rng` (physical: principal moments
/// satisfy the triangle inequality, small products of inertia).
fn joint(rng: &mut Rng, a: f64, alpha: f64, d: f64, off: f64) -> Joint {
    let p = [
        rng.range(0.1, 0.3),
        rng.range(0.1, 0.3),
        rng.range(0.1, 0.3),
    ];
    Joint {
        name: "j".into(),
        a,
        alpha,
        d,
        theta_offset: off,
        limits: JointLimits::default(),
        link: Link {
            mass: rng.range(1.0, 10.0),
            com: [
                rng.range(-0.2, 0.2),
                rng.range(-0.2, 0.2),
                rng.range(-0.2, 0.2),
            ],
            inertia: Inertia {
                xx: p[1] + p[2],
                yy: p[0] + p[2],
                zz: p[0] + p[1],
                xy: rng.range(-0.02, 0.02),
                xz: rng.range(-0.02, 0.02),
                yz: rng.range(-0.02, 0.02),
            },
        },
        drive: Some(Drive {
            gear_ratio: 100.0,
            gear_efficiency: 1.0,
            gear_efficiency_backward: 1.0,
            inverter: None,
            motor: motor(rng.range(0.5, 2.0)),
        }),
        friction: JointFriction::ZERO,
        frame: None,
    }
}

fn robot(convention: DhConvention, dh: &[(f64, f64, f64, f64)], seed: u64) -> Robot {
    let mut rng = Rng::new(seed);
    Robot {
        name: "test_arm".into(),
        convention,
        gravity: [0.3, -0.2, -9.81],
        joints: dh
            .iter()
            .map(|&(a, al, d, off)| joint(&mut rng, a, al, d, off))
            .collect(),
        cabinet: Cabinet::default(),
        payload: Payload::NONE,
        tcp: [0.01, -0.02, 0.1],
        poses: vec![],
    }
}

/// A KR 5 arc-like arm, standard DH, with an odd angle and offsets to exercise every path.
pub(crate) fn six_axis() -> Robot {
    robot(
        DhConvention::Standard,
        &[
            (0.18, -FRAC_PI_2, 0.4, 0.0),
            (0.6, 0.0, 0.0, -FRAC_PI_2),
            (0.12, FRAC_PI_2, 0.0, 0.0),
            (0.0, -FRAC_PI_2, 0.62, 0.0),
            (0.0, 0.7, 0.0, 0.3),
            (0.0, 0.0, 0.115, 0.0),
        ],
        7,
    )
}

/// A Panda-like arm, modified DH.
pub(crate) fn seven_axis() -> Robot {
    robot(
        DhConvention::Modified,
        &[
            (0.0, 0.0, 0.333, 0.0),
            (0.0, -FRAC_PI_2, 0.0, 0.0),
            (0.0, FRAC_PI_2, 0.316, 0.0),
            (0.0825, FRAC_PI_2, 0.0, 0.0),
            (-0.0825, -FRAC_PI_2, 0.384, 0.0),
            (0.0, FRAC_PI_2, 0.0, 0.0),
            (0.088, 0.4, 0.107, 0.2),
        ],
        11,
    )
}

pub(crate) fn payload() -> Payload {
    Payload {
        mass: 2.5,
        com: [0.02, -0.03, 0.05],
        inertia: Inertia {
            xx: 0.02,
            yy: 0.03,
            zz: 0.025,
            xy: 0.001,
            xz: -0.002,
            yz: 0.0015,
        },
    }
}
