//! Shared helpers of the numeric-model tests: a seeded RNG and random physical robots.
#![allow(dead_code)]

use robot_spec::{Cabinet, DhConvention, Inertia, Joint, JointLimits, Link, Payload, Robot};

/// splitmix64 (Steele, Lea, Flood 2014): tiny, deterministic, good enough for test inputs.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(lo, hi)).collect()
    }

    /// A random rotation matrix (from a normalised random quaternion).
    pub fn rotation(&mut self) -> [[f64; 3]; 3] {
        let (mut w, mut x, mut y, mut z);
        loop {
            w = self.range(-1.0, 1.0);
            x = self.range(-1.0, 1.0);
            y = self.range(-1.0, 1.0);
            z = self.range(-1.0, 1.0);
            let n2: f64 = w * w + x * x + y * y + z * z;
            if n2 > 1e-3 && n2 <= 1.0 {
                let n = n2.sqrt();
                w /= n;
                x /= n;
                y /= n;
                z /= n;
                break;
            }
        }
        [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ]
    }

    /// A random physical inertia tensor about the centre of mass: the second moments
    /// `a, b, c >= 0` of some mass distribution along its principal axes give principal
    /// moments `(b + c, a + c, a + b)`, which are positive and satisfy the triangle
    /// inequality; a random rotation then fills the products of inertia.
    pub fn inertia(&mut self, scale: f64) -> Inertia {
        let a = self.range(0.05, 1.0) * scale;
        let b = self.range(0.05, 1.0) * scale;
        let c = self.range(0.05, 1.0) * scale;
        rotate_inertia(&self.rotation(), [b + c, a + c, a + b])
    }
}

/// `R diag(d) R^T` as an [`Inertia`].
pub fn rotate_inertia(r: &[[f64; 3]; 3], d: [f64; 3]) -> Inertia {
    let m = |i: usize, j: usize| (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum::<f64>();
    Inertia {
        xx: m(0, 0),
        yy: m(1, 1),
        zz: m(2, 2),
        xy: m(0, 1),
        xz: m(0, 2),
        yz: m(1, 2),
    }
}

pub fn joint(name: &str, a: f64, alpha: f64, d: f64, theta_offset: f64, link: Link) -> Joint {
    Joint {
        name: name.to_string(),
        a,
        alpha,
        d,
        theta_offset,
        limits: JointLimits::default(),
        link,
        drive: None,
        friction: robot_spec::JointFriction::ZERO,
        frame: None,
    }
}

pub fn robot(name: &str, convention: DhConvention, gravity: [f64; 3], joints: Vec<Joint>) -> Robot {
    Robot {
        name: name.to_string(),
        convention,
        gravity,
        joints,
        cabinet: Cabinet::default(),
        payload: Payload::NONE,
        tcp: [0.0; 3],
        poses: vec![],
    }
}

/// A random `n`-joint arm of industrial size (links up to ~0.6 m, 0.5..12 kg), with a
/// random gravity direction of magnitude 9.81, a random TCP and a random payload.
pub fn random_robot(rng: &mut Rng, n: usize, convention: DhConvention) -> Robot {
    let joints = (0..n)
        .map(|i| {
            let mass = rng.range(0.5, 12.0);
            let link = Link {
                mass,
                com: [
                    rng.range(-0.3, 0.3),
                    rng.range(-0.3, 0.3),
                    rng.range(-0.3, 0.3),
                ],
                inertia: rng.inertia(0.02 * mass),
            };
            joint(
                &format!("j{}", i + 1),
                rng.range(-0.6, 0.6),
                rng.range(-3.1, 3.1),
                rng.range(-0.5, 0.5),
                rng.range(-1.0, 1.0),
                link,
            )
        })
        .collect();
    let mut g = [
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
    ];
    let norm = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    for v in &mut g {
        *v *= 9.81 / norm;
    }
    let mut r = robot(&format!("random{n}"), convention, g, joints);
    r.tcp = [
        rng.range(-0.1, 0.1),
        rng.range(-0.1, 0.1),
        rng.range(0.0, 0.2),
    ];
    r.payload = random_payload(rng);
    r
}

pub fn random_payload(rng: &mut Rng) -> Payload {
    let mass = rng.range(0.5, 5.0);
    Payload {
        mass,
        com: [
            rng.range(-0.05, 0.05),
            rng.range(-0.05, 0.05),
            rng.range(0.0, 0.15),
        ],
        inertia: rng.inertia(0.005 * mass),
    }
}

/// The robots most tests run on: a 6-joint standard-DH arm and a 7-joint modified-DH arm.
pub fn test_robots() -> Vec<Robot> {
    let mut rng = Rng::new(0x5EED_0001);
    vec![
        random_robot(&mut rng, 6, DhConvention::Standard),
        random_robot(&mut rng, 7, DhConvention::Modified),
    ]
}

/// A random joint state: positions over a full turn, speeds up to 2 rad/s, accelerations up
/// to 5 rad/s^2 (the size of fast industrial motions).
pub fn random_state(rng: &mut Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let pi = std::f64::consts::PI;
    (
        rng.vec(n, -pi, pi),
        rng.vec(n, -2.0, 2.0),
        rng.vec(n, -5.0, 5.0),
    )
}

pub fn mat_vec(n: usize, m: &[f64], x: &[f64]) -> Vec<f64> {
    (0..n)
        .map(|i| (0..n).map(|j| m[i * n + j] * x[j]).sum())
        .collect()
}

/// Same as [`mat_vec`] but with absolute values: the size of the terms in each row sum,
/// which bounds the rounding error of that sum.
pub fn abs_mat_vec(n: usize, m: &[f64], x: &[f64]) -> Vec<f64> {
    (0..n)
        .map(|i| (0..n).map(|j| (m[i * n + j] * x[j]).abs()).sum())
        .collect()
}

pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The robots shipped in `generated/robots/`, loaded with the YAML parser. A robot that
/// declares no payload gets a random one, so the payload path is exercised on every robot.
pub fn shipped_robots() -> Vec<Robot> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/robots");
    let mut rng = Rng::new(0x5EED_0002);
    ["kr5_arc", "panda", "planar2"]
        .iter()
        .map(|name| {
            let path = dir.join(format!("{name}.yaml"));
            let mut r = robot_spec::load(&path).unwrap_or_else(|e| panic!("{e}"));
            if r.payload.is_none() {
                r.payload = random_payload(&mut rng);
            }
            r
        })
        .collect()
}
