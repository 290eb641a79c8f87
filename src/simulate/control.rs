//! Controller gains of the drive cascade and how their defaults follow from the motor data.
//!
//! Per drive, from the inside out (MODEL.md section 6):
//! - d and q current PI loops, tuned by pole-zero cancellation (the "technical optimum" of
//!   drive engineering): `Kp = L w_c`, `Ki = Rs(T) w_c` (`Rs(T)` the winding resistance at its
//!   temperature). With the cross terms and the back-EMF fed forward, each current loop is then
//!   exactly first order, `i(s)/i_ref(s) = w_c/(s+w_c)`.
//! - a speed PI loop on the rotor speed, `Kp = J w_s`, `Ki = Kp w_s / 4`, where `J` is the rotor
//!   inertia plus the arm's inertia on that joint reflected through the gear, `B_ii(q0) / N^2`;
//!   it adds to the torque feed-forward from the reference's inverse dynamics;
//! - a proportional position loop, `w_ref = N (qd_ref + w_p (q_ref - q))`.
//!
//! Default bandwidths: `w_c = 2 pi f_pwm / 10` (a tenth of the PWM frequency, the usual margin
//! for a sampled current loop; `f_pwm` = 10 kHz by default, so `w_c` = 6283 rad/s), the speed
//! loop a decade slower (`w_s = w_c / 10`) and the position loop another decade slower
//! (`w_p = w_s / 10`).

use robot_core::{Payload, RobotDynamics};

use super::SimError;
use super::forward::MAX_DOF;

/// Default PWM frequency of the inverters, Hz.
pub const DEFAULT_PWM_HZ: f64 = 10_000.0;

/// Gains of one drive's cascade (motor-side quantities; for a joint without a drive the speed
/// and position gains act on the joint directly and the current gains are unused).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DriveGains {
    /// d-axis current proportional gain, V/A.
    pub kp_d: f64,
    /// d-axis current integral gain, V/(A s).
    pub ki_d: f64,
    /// q-axis current proportional gain, V/A.
    pub kp_q: f64,
    /// q-axis current integral gain, V/(A s).
    pub ki_q: f64,
    /// Current-loop bandwidth `w_c`, rad/s (also the anti-windup tracking rate of the current
    /// integrators).
    pub current_bandwidth: f64,
    /// Speed proportional gain, N m s/rad (motor side).
    pub kp_speed: f64,
    /// Speed integral gain, N m/rad.
    pub ki_speed: f64,
    /// Speed-loop bandwidth `w_s`, rad/s (also the anti-windup tracking rate of the speed
    /// integrator).
    pub speed_bandwidth: f64,
    /// Position gain `w_p`, 1/s.
    pub kp_position: f64,
}

/// Bandwidths the default gains are derived from; `None` entries take the defaults of the
/// module doc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bandwidths {
    /// PWM frequency, Hz.
    pub pwm_hz: f64,
    /// Current-loop bandwidth, rad/s (default `2 pi pwm_hz / 10`).
    pub current: Option<f64>,
    /// Speed-loop bandwidth, rad/s (default a tenth of the current loop's).
    pub speed: Option<f64>,
    /// Position-loop bandwidth, rad/s (default a tenth of the speed loop's).
    pub position: Option<f64>,
}

impl Default for Bandwidths {
    fn default() -> Self {
        Bandwidths {
            pwm_hz: DEFAULT_PWM_HZ,
            current: None,
            speed: None,
            position: None,
        }
    }
}

impl Bandwidths {
    /// `(w_c, w_s, w_p)`, rad/s, after defaults; an error names a value that is not positive
    /// and finite.
    pub fn resolve(&self) -> Result<(f64, f64, f64), SimError> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(SimError::BadConfig(format!(
                    "{name} must be positive and finite, got {v}"
                )))
            }
        };
        let pwm = positive("the PWM frequency", self.pwm_hz)?;
        let wc = positive(
            "the current-loop bandwidth",
            self.current
                .unwrap_or(2.0 * core::f64::consts::PI * pwm / 10.0),
        )?;
        let ws = positive("the speed-loop bandwidth", self.speed.unwrap_or(wc / 10.0))?;
        let wp = positive(
            "the position-loop bandwidth",
            self.position.unwrap_or(ws / 10.0),
        )?;
        Ok((wc, ws, wp))
    }
}

/// Default gains of every joint of `model` for the bandwidths `bw`, with the arm's inertia
/// taken at configuration `q0` (see the module doc for the rules).
pub fn default_gains<M: RobotDynamics + ?Sized>(
    model: &M,
    q0: &[f64],
    payload: &Payload,
    bw: &Bandwidths,
) -> Result<Vec<DriveGains>, SimError> {
    let n = model.dof();
    if n > MAX_DOF {
        return Err(SimError::TooManyJoints {
            dof: n,
            max: MAX_DOF,
        });
    }
    let (wc, ws, wp) = bw.resolve()?;
    let mut b = [0.0; MAX_DOF * MAX_DOF];
    model.mass_matrix(q0, payload, &mut b[..n * n])?;
    Ok((0..n)
        .map(|i| {
            let b_ii = b[i * n + i];
            match model.drive(i) {
                Some(d) => {
                    let nr = d.gear_ratio;
                    let j = d.motor.j + b_ii / (nr * nr);
                    let kp_speed = j * ws;
                    DriveGains {
                        kp_d: d.motor.ld * wc,
                        ki_d: d.motor.resistance() * wc,
                        kp_q: d.motor.lq * wc,
                        ki_q: d.motor.resistance() * wc,
                        current_bandwidth: wc,
                        kp_speed,
                        ki_speed: kp_speed * ws / 4.0,
                        speed_bandwidth: ws,
                        kp_position: wp,
                    }
                }
                None => {
                    let kp_speed = b_ii * ws;
                    DriveGains {
                        kp_d: 0.0,
                        ki_d: 0.0,
                        kp_q: 0.0,
                        ki_q: 0.0,
                        current_bandwidth: wc,
                        kp_speed,
                        ki_speed: kp_speed * ws / 4.0,
                        speed_bandwidth: ws,
                        kp_position: wp,
                    }
                }
            }
        })
        .collect())
}
