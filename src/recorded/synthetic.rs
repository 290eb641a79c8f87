//! Synthetic logs: what a controller and a power meter would record along a motion of a
//! model, with sensor noise and encoder quantisation, written in the log format
//! (docs/recorded-format.md). Tests, the shipped fixture and `excite` use them; a log made
//! here from a "true" robot file is what identification must recover.

use super::energy::evaluate;
use super::{Derivative, Recorded, RecordedMotion};
use crate::energy::{EnergyError, EnergyOptions};
use robot_core::RobotDynamics;

/// What the synthetic sensors record, and how badly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SyntheticOptions {
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Encoder resolution at the joint, rad (positions are rounded to it; 0: exact).
    pub q_resolution: f64,
    /// Standard deviation of the torque noise, N m.
    pub tau_noise: f64,
    /// Standard deviation of the current noise, A.
    pub iq_noise: f64,
    /// Standard deviation of the power noise, W.
    pub power_noise: f64,
    /// Write `qd_`/`qdd_` columns (exact values).
    pub derivatives: bool,
    /// Write `tau_` columns.
    pub torque: bool,
    /// Write `iq_` columns (driven joints).
    pub current: bool,
    /// Write a `power_w` column (drives' grid power plus auxiliary power).
    pub power: bool,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for SyntheticOptions {
    fn default() -> Self {
        SyntheticOptions {
            rate_hz: 1000.0,
            q_resolution: 0.0,
            tau_noise: 0.0,
            iq_noise: 0.0,
            power_noise: 0.0,
            derivatives: false,
            torque: false,
            current: false,
            power: false,
            seed: 1,
        }
    }
}

/// A small, seeded normal generator (xorshift64* and Box-Muller): reproducible noise without
/// a dependency.
pub struct Normal {
    state: u64,
    spare: Option<f64>,
}

impl Normal {
    /// Seeded (a zero seed is replaced, xorshift needs a non-zero state).
    pub fn new(seed: u64) -> Normal {
        Normal {
            state: seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
            spare: None,
        }
    }

    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.state ^= self.state >> 12;
        self.state ^= self.state << 25;
        self.state ^= self.state >> 27;
        let x = self.state.wrapping_mul(0x2545_F491_4F6C_DD1D);
        ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal.
    pub fn sample(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let (s, c) = (2.0 * core::f64::consts::PI * v).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// The log of `motion(t, q, qd, qdd)` over `[0, duration]` on `model` as CSV text (header
/// with the model's joint names), with the sensors of `opts`; the energy options give the
/// payload and the policy behind `power_w`.
pub fn synthesize<M: RobotDynamics + ?Sized>(
    model: &M,
    motion: &dyn Fn(f64, &mut [f64], &mut [f64], &mut [f64]),
    duration: f64,
    energy: &EnergyOptions,
    opts: &SyntheticOptions,
) -> Result<String, EnergyError> {
    let n = model.dof();
    if !(opts.rate_hz.is_finite() && opts.rate_hz > 0.0 && duration.is_finite() && duration > 0.0) {
        return Err(EnergyError::BadOption(format!(
            "a synthetic log needs a positive rate and duration, got {} Hz, {} s",
            opts.rate_hz, duration
        )));
    }
    let count = (duration * opts.rate_hz).round() as usize + 1;
    if count > super::MAX_RECORDED_SAMPLES {
        return Err(EnergyError::BadOption(format!(
            "a synthetic log of {count} samples exceeds the cap of {}",
            super::MAX_RECORDED_SAMPLES
        )));
    }
    let t: Vec<f64> = (0..count).map(|k| k as f64 / opts.rate_hz).collect();
    let mut q = vec![Vec::with_capacity(count); n];
    let mut qd = vec![Vec::with_capacity(count); n];
    let mut qdd = vec![Vec::with_capacity(count); n];
    let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for &tk in &t {
        motion(tk, &mut a, &mut b, &mut c);
        for j in 0..n {
            q[j].push(a[j]);
            qd[j].push(b[j]);
            qdd[j].push(c[j]);
        }
    }
    let exact = RecordedMotion {
        log: Recorded {
            source: "synthetic".into(),
            t: t.clone(),
            q: q.clone(),
            qd_given: vec![None; n],
            qdd_given: vec![None; n],
            tau: vec![None; n],
            iq: vec![None; n],
            power_w: None,
            ignored: Vec::new(),
        },
        qd: qd.clone(),
        qdd: qdd.clone(),
        qd_source: vec![Derivative::Given; n],
        qdd_source: vec![Derivative::Given; n],
        window: 0,
    };
    let r = evaluate(model, &exact, energy)?;
    let names = super::joint_names(model);
    let mut header = vec!["t".to_string()];
    for nm in &names {
        header.push(format!("q_{nm}"));
        if opts.derivatives {
            header.push(format!("qd_{nm}"));
            header.push(format!("qdd_{nm}"));
        }
        if opts.torque {
            header.push(format!("tau_{nm}"));
        }
    }
    let driven: Vec<bool> = (0..n).map(|j| model.drive(j).is_some()).collect();
    if opts.current {
        for (j, nm) in names.iter().enumerate() {
            if driven[j] {
                header.push(format!("iq_{nm}"));
            }
        }
    }
    if opts.power {
        header.push("power_w".into());
    }
    let mut noise = Normal::new(opts.seed);
    let mut out = header.join(",");
    out.push('\n');
    for k in 0..count {
        let mut row = vec![format!("{}", t[k])];
        for j in 0..n {
            let qq = if opts.q_resolution > 0.0 {
                (q[j][k] / opts.q_resolution).round() * opts.q_resolution
            } else {
                q[j][k]
            };
            row.push(format!("{qq}"));
            if opts.derivatives {
                row.push(format!("{}", qd[j][k]));
                row.push(format!("{}", qdd[j][k]));
            }
            if opts.torque {
                let d = &r.trace[k].drives[j];
                row.push(format!(
                    "{}",
                    d.tau + d.tau_f + opts.tau_noise * noise.sample()
                ));
            }
        }
        if opts.current {
            for j in 0..n {
                if driven[j] {
                    let d = &r.trace[k].drives[j];
                    row.push(format!("{}", d.i_q + opts.iq_noise * noise.sample()));
                }
            }
        }
        if opts.power {
            row.push(format!(
                "{}",
                r.trace[k].total_w + opts.power_noise * noise.sample()
            ));
        }
        out.push_str(&row.join(","));
        out.push('\n');
    }
    Ok(out)
}
