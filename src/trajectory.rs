//! Synchronised joint-space point-to-point motion (MODEL.md section 5).
//!
//! Every segment moves all joints from `q0` to `q0 + dq` in the same duration `T` along one
//! shared normalised profile `s(t)`, rising from 0 to 1 with zero speed at both ends:
//!
//! ```text
//! q_i(t) = q0_i + dq_i s(t),   qd_i(t) = dq_i s'(t),   qdd_i(t) = dq_i s''(t)
//! ```
//!
//! This is the paper's synchronisation: with the trapezoidal profile and acceleration time
//! `t_a`, joint `i` cruises at `v_i = dq_i / (T - t_a)` and accelerates at `a_i = v_i / t_a`.
//! The profiles are piecewise polynomials, evaluated analytically, and their breakpoints (where
//! `s''` or `s'''` jumps) are exposed as [`Piece`]s so a quadrature can integrate each smooth
//! piece on its own. Because `s` is monotone, every joint moves monotonically inside a segment:
//! its speed has one sign (or is zero) there, and position limits hold along the whole segment
//! when they hold at its ends.
//!
//! ```
//! # use robot_energy::trajectory::{Profile, AccelTime, Trajectory};
//! let p = Profile::Trapezoid(AccelTime::Fraction(0.25));
//! let tr = Trajectory::ptp(&[0.0], &[1.0], 2.0, p, &[]).unwrap();
//! let (mut q, mut qd, mut qdd) = ([0.0], [0.0], [0.0]);
//! tr.eval(1.0, &mut q, &mut qd, &mut qdd);
//! // Cruise speed dq / (T - t_a) = 1 / 1.5, and by symmetry q(T/2) = 1/2.
//! assert!((qd[0] - 1.0 / 1.5).abs() < 1e-14 && (q[0] - 0.5).abs() < 1e-14 && qdd[0] == 0.0);
//! ```

use robot_core::JointLimits;

/// How the acceleration time of a trapezoidal or S-curve profile is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AccelTime {
    /// `t_a = f T` with `f` in `(0, 0.5]` (0.5: no cruise phase, a triangular speed profile).
    Fraction(f64),
    /// The shortest `t_a` (largest acceleration) that keeps every joint within its
    /// [`JointLimits::qdd_max`]; joints without a limit impose none.
    FromLimits,
}

/// The shape of the normalised profile `s(t)` shared by all joints of a segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    /// Trapezoidal speed: constant acceleration for `t_a`, cruise, constant deceleration for
    /// `t_a` (the paper's zero-order acceleration polynomial).
    Trapezoid(AccelTime),
    /// Jerk-limited S-curve: like the trapezoid, but the acceleration ramps linearly up and
    /// down over `t_j = jerk_fraction * t_a` at both ends of each acceleration phase.
    SCurve {
        /// Acceleration time `t_a`.
        accel: AccelTime,
        /// `t_j / t_a` in `(0, 0.5]` (0.5: triangular acceleration, no constant part).
        jerk_fraction: f64,
    },
    /// Quintic polynomial `s = 10 x^3 - 15 x^4 + 6 x^5`, `x = t / T`: zero speed and
    /// acceleration at both ends.
    Quintic,
}

impl Profile {
    /// The paper's profile: trapezoid with `t_a = f T`.
    pub fn trapezoid(f: f64) -> Profile {
        Profile::Trapezoid(AccelTime::Fraction(f))
    }

    /// The same profile with its acceleration time replaced by `accel` (quintic unchanged).
    pub fn with_accel(self, accel: AccelTime) -> Profile {
        match self {
            Profile::Trapezoid(_) => Profile::Trapezoid(accel),
            Profile::SCurve { jerk_fraction, .. } => Profile::SCurve {
                accel,
                jerk_fraction,
            },
            Profile::Quintic => Profile::Quintic,
        }
    }

    /// Short name, as the command line spells it (`trapezoid`, `scurve`, `quintic`).
    pub fn name(&self) -> &'static str {
        match self {
            Profile::Trapezoid(_) => "trapezoid",
            Profile::SCurve { .. } => "scurve",
            Profile::Quintic => "quintic",
        }
    }
}

/// Why a trajectory could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum TrajectoryError {
    /// A duration that is zero, negative or not finite.
    BadDuration(f64),
    /// An acceleration or jerk fraction outside `(0, 0.5]`.
    BadFraction {
        /// Which fraction (`"acceleration"` or `"jerk"`).
        which: &'static str,
        /// The value given.
        value: f64,
    },
    /// A pose with the wrong number of joint values.
    WrongLength {
        /// Which pose (`"start"`, `"goal"`, `"via 2"`, ...).
        which: String,
        /// Joints of the robot.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A joint value that is NaN or infinite.
    NonFinite {
        /// Which pose.
        which: String,
        /// 0-based joint index.
        joint: usize,
    },
    /// A joint value outside the joint's position limits.
    OutOfLimits {
        /// Which pose.
        which: String,
        /// 0-based joint index.
        joint: usize,
        /// The value, rad.
        value: f64,
        /// The `[min, max]` limits, rad.
        limits: [f64; 2],
    },
    /// `AccelTime::FromLimits` with no moving joint that has an acceleration limit.
    NoAccelLimits,
    /// The acceleration limits cannot be met in this duration, even without a cruise phase.
    AccelLimitsTooLow {
        /// The duration asked for, s.
        duration: f64,
        /// The shortest duration the limits allow, s.
        min_duration: f64,
    },
    /// Fewer than two waypoints, or a number of segment durations that does not match.
    BadWaypoints(String),
    /// An acceleration or jerk phase shorter than [`MIN_PHASE_FRACTION`] of its segment:
    /// too short to be represented next to the segment's other phases in floating point, so
    /// the motion would not reach its goal.
    PhaseTooShort {
        /// Which phase (`"acceleration"` or `"jerk"`).
        which: &'static str,
        /// Where its length comes from (`"acceleration fraction"`, `"jerk fraction"`,
        /// `"acceleration limits (qdd_max)"`).
        cause: &'static str,
        /// The phase's length, s.
        length: f64,
        /// The segment's duration, s.
        duration: f64,
    },
    /// The profile does not end at rest at its goal (a guard behind the checks above; it
    /// would mean a defect in the profile construction, reported rather than computed on).
    MissesGoal {
        /// 0-based segment index.
        segment: usize,
        /// `s(T)`, which must be 1.
        s_end: f64,
    },
    /// A duration longer than [`MAX_DURATION_S`].
    DurationTooLong(f64),
    /// A duration so short that the profile's speed or acceleration is not a finite number.
    ProfileOverflow {
        /// 0-based segment index.
        segment: usize,
        /// The segment's duration, s.
        duration: f64,
    },
}

/// Shortest acceleration or jerk phase, as a fraction of its segment's duration. Shorter
/// phases are refused: breakpoints are rounded to the resolution of the duration, and the
/// profile's end misses its goal by about `ulp(T) / phase`, which at 1e-6 is 2e-10 of the
/// displacement; far shorter, a phase is lost to rounding altogether (1e-12 T at T = 1.5 s is
/// a few thousand ulps) and the arm would stop short of its goal. An acceleration phase of a
/// millionth of the motion is no drive's motion anyway.
pub const MIN_PHASE_FRACTION: f64 = 1e-6;

/// Longest duration of a motion or segment, s (about 11.6 days). A point-to-point motion that
/// long is a typing error; the bound keeps every later product (auxiliary energy, sample
/// counts) finite.
pub const MAX_DURATION_S: f64 = 1e6;

impl core::fmt::Display for TrajectoryError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TrajectoryError::BadDuration(t) => {
                write!(
                    f,
                    "duration must be a positive, finite number of seconds, got {t}"
                )
            }
            TrajectoryError::BadFraction { which, value } => {
                write!(f, "{which} fraction must lie in (0, 0.5], got {value}")
            }
            TrajectoryError::WrongLength {
                which,
                expected,
                got,
            } => write!(
                f,
                "{which} pose has {got} joint values, but the robot has {expected} joints"
            ),
            TrajectoryError::NonFinite { which, joint } => {
                write!(
                    f,
                    "{which} pose: joint {} is not a finite number",
                    joint + 1
                )
            }
            TrajectoryError::OutOfLimits {
                which,
                joint,
                value,
                limits,
            } => write!(
                f,
                "{which} pose: joint {} = {value:.6} rad ({:.3} deg) is outside its limits \
                 [{:.6}, {:.6}] rad",
                joint + 1,
                value.to_degrees(),
                limits[0],
                limits[1]
            ),
            TrajectoryError::NoAccelLimits => write!(
                f,
                "the acceleration time is to come from the joints' acceleration limits, but no \
                 moving joint has one (give an acceleration fraction instead)"
            ),
            TrajectoryError::AccelLimitsTooLow {
                duration,
                min_duration,
            } => write!(
                f,
                "the joints' acceleration limits need at least {min_duration:.4} s for this \
                 motion, {duration} s asked"
            ),
            TrajectoryError::BadWaypoints(m) => f.write_str(m),
            TrajectoryError::PhaseTooShort {
                which,
                cause,
                length,
                duration,
            } => write!(
                f,
                "the {cause} gives {} {which} phase of {length:e} s in a {duration} s segment, \
                 shorter than {MIN_PHASE_FRACTION:e} of the segment (too short to compute: the \
                 motion would not reach its goal); give a larger {cause}",
                if which.starts_with(['a', 'e', 'i', 'o', 'u']) {
                    "an"
                } else {
                    "a"
                }
            ),
            TrajectoryError::MissesGoal { segment, s_end } => write!(
                f,
                "internal error: segment {} of the profile ends at s = {s_end} instead of 1; \
                 please report this with the command that gave it",
                segment + 1
            ),
            TrajectoryError::ProfileOverflow { segment, duration } => write!(
                f,
                "segment {} of {duration:e} s: the profile's speed or acceleration is not \
                 finite (the duration is too short for floating point)",
                segment + 1
            ),
            TrajectoryError::DurationTooLong(t) => write!(
                f,
                "duration must be at most {MAX_DURATION_S:e} s, got {t} s"
            ),
        }
    }
}

impl std::error::Error for TrajectoryError {}

/// One polynomial piece of a normalised profile: `s(t) = sum_j c[j] (t - t0)^j` on
/// `[t0, t1]`, `t` local to the segment.
#[derive(Clone, Copy, Debug, PartialEq)]
struct NormPiece {
    t0: f64,
    t1: f64,
    c: [f64; 6],
}

impl NormPiece {
    #[inline]
    fn eval(&self, t: f64) -> (f64, f64, f64) {
        let x = t - self.t0;
        let c = &self.c;
        let s = c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * (c[4] + x * c[5]))));
        let sd = c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * (4.0 * c[4] + x * 5.0 * c[5])));
        let sdd = 2.0 * c[2] + x * (6.0 * c[3] + x * (12.0 * c[4] + x * 20.0 * c[5]));
        (s, sd, sdd)
    }
}

/// A normalised profile on `[0, T]`, with its peak `|s'|` and `|s''|`.
#[derive(Clone, Debug, PartialEq)]
struct NormProfile {
    pieces: Vec<NormPiece>,
    peak_sd: f64,
    peak_sdd: f64,
}

/// Builds pieces from a piecewise-constant highest derivative (`order` 2: acceleration,
/// `order` 3: jerk), integrating the state `(s, s', s'')` exactly from rest at 0.
///
/// Spans with a non-zero highest derivative are at least [`MIN_PHASE_FRACTION`] of `total`
/// long (checked by the caller); a constant span (cruise, constant acceleration) below
/// `ROUNDING` of `total` is the rounding remainder of a fraction of 0.5 (no cruise) and
/// carries no motion, so it is left out.
///
/// For `order` 3 each span also gives the acceleration its end must have (0 or the peak):
/// the breakpoints are rounded to the resolution of `total`, so a ramp's integrated
/// acceleration misses its nominal value by about `jerk * ulp(total)`, and that residual
/// held over the cruise would move the end of a short-phase profile off its goal. The
/// acceleration is set to the nominal value at the end of each ramp shorter than 1e-3 of
/// `total` (a jump within rounding); longer ramps keep the integrated value, whose residual
/// there is below 1e-10 of the displacement.
fn integrate_pieces(spans: &[(f64, f64, f64)], order: usize, total: f64) -> Vec<NormPiece> {
    const ROUNDING: f64 = 64.0 * f64::EPSILON;
    const SNAP_BELOW: f64 = 1e-3;
    let (mut s, mut v, mut a) = (0.0f64, 0.0f64, 0.0f64);
    let mut t = 0.0;
    let mut out = Vec::with_capacity(spans.len());
    let n = spans.len();
    for (k, &(len, u, a_end)) in spans.iter().enumerate() {
        if len <= ROUNDING * total && (u == 0.0 || len <= 0.0) {
            continue;
        }
        let t1 = if k + 1 == n { total } else { t + len };
        let c = if order == 2 {
            [s, v, 0.5 * u, 0.0, 0.0, 0.0]
        } else {
            [s, v, 0.5 * a, u / 6.0, 0.0, 0.0]
        };
        out.push(NormPiece { t0: t, t1, c });
        let h = t1 - t;
        if order == 2 {
            s += v * h + 0.5 * u * h * h;
            v += u * h;
        } else {
            s += v * h + 0.5 * a * h * h + u * h * h * h / 6.0;
            v += a * h + 0.5 * u * h * h;
            // Ramps of ordinary length keep the integrated value (results of existing
            // motions stay bit-identical); short ones take the nominal value, whose
            // residual would otherwise grow as ulp(T) / (t_a t_j).
            a = if len < SNAP_BELOW * total {
                a_end
            } else {
                a + u * h
            };
        }
        t = t1;
    }
    if let Some(last) = out.last_mut() {
        last.t1 = total;
    }
    out
}

fn check_fraction(which: &'static str, value: f64) -> Result<(), TrajectoryError> {
    if value.is_finite() && value > 0.0 && value <= 0.5 {
        Ok(())
    } else {
        Err(TrajectoryError::BadFraction { which, value })
    }
}

/// The acceleration time for a segment of duration `t` whose peak normalised acceleration is
/// `1 / (k t_a (t - t_a))` (`k = 1` trapezoid, `k = 1 - r` S-curve).
fn accel_time(
    accel: AccelTime,
    t: f64,
    k: f64,
    dq: &[f64],
    limits: &[JointLimits],
) -> Result<f64, TrajectoryError> {
    match accel {
        AccelTime::Fraction(f) => {
            check_fraction("acceleration", f)?;
            Ok(f * t)
        }
        AccelTime::FromLimits => {
            // Largest s'' allowed: every joint's qdd_max / |dq_i|.
            let mut a_max = f64::INFINITY;
            for (i, d) in dq.iter().enumerate() {
                if let Some(m) = limits.get(i).and_then(|l| l.qdd_max)
                    && d.abs() > 0.0
                {
                    a_max = a_max.min(m / d.abs());
                }
            }
            if !a_max.is_finite() {
                return Err(TrajectoryError::NoAccelLimits);
            }
            // t_a (t - t_a) >= 1 / (k a_max); the smallest root is the shortest t_a.
            let need = 1.0 / (k * a_max);
            let disc = t * t - 4.0 * need;
            if disc < 0.0 {
                return Err(TrajectoryError::AccelLimitsTooLow {
                    duration: t,
                    min_duration: 2.0 * need.sqrt(),
                });
            }
            let ta = 2.0 * need / (t + disc.sqrt());
            Ok(ta.min(0.5 * t))
        }
    }
}

fn accel_cause(accel: AccelTime) -> &'static str {
    match accel {
        AccelTime::Fraction(_) => "acceleration fraction",
        AccelTime::FromLimits => "joints' acceleration limits (qdd_max)",
    }
}

fn check_phase(
    which: &'static str,
    cause: &'static str,
    length: f64,
    duration: f64,
) -> Result<(), TrajectoryError> {
    if length >= MIN_PHASE_FRACTION * duration {
        Ok(())
    } else {
        Err(TrajectoryError::PhaseTooShort {
            which,
            cause,
            length,
            duration,
        })
    }
}

impl NormProfile {
    /// Whether the profile ends at its goal: `s(T) = 1` and `s'(T) = 0` to within rounding.
    fn reaches_goal(&self, t: f64) -> Result<(), f64> {
        let Some(last) = self.pieces.last() else {
            return Err(0.0);
        };
        let (s, sd, _) = last.eval(t);
        if (s - 1.0).abs() <= 1e-9 && (sd * t).abs() <= 1e-6 {
            Ok(())
        } else {
            Err(s)
        }
    }

    fn build(
        profile: Profile,
        t: f64,
        dq: &[f64],
        limits: &[JointLimits],
    ) -> Result<NormProfile, TrajectoryError> {
        match profile {
            Profile::Trapezoid(accel) => {
                let ta = accel_time(accel, t, 1.0, dq, limits)?;
                check_phase("acceleration", accel_cause(accel), ta, t)?;
                let v = 1.0 / (t - ta);
                let a = v / ta;
                let spans = [(ta, a, 0.0), (t - 2.0 * ta, 0.0, 0.0), (ta, -a, 0.0)];
                let pieces = integrate_pieces(&spans, 2, t);
                Ok(NormProfile {
                    pieces,
                    peak_sd: v,
                    peak_sdd: a,
                })
            }
            Profile::SCurve {
                accel,
                jerk_fraction: r,
            } => {
                check_fraction("jerk", r)?;
                let ta = accel_time(accel, t, 1.0 - r, dq, limits)?;
                check_phase("acceleration", accel_cause(accel), ta, t)?;
                let tj = r * ta;
                check_phase("jerk", "jerk fraction", tj, t)?;
                let v = 1.0 / (t - ta);
                let amax = v / (ta - tj);
                let j = amax / tj;
                let tc = ta - 2.0 * tj;
                let spans = [
                    (tj, j, amax),
                    (tc, 0.0, amax),
                    (tj, -j, 0.0),
                    (t - 2.0 * ta, 0.0, 0.0),
                    (tj, -j, -amax),
                    (tc, 0.0, -amax),
                    (tj, j, 0.0),
                ];
                Ok(NormProfile {
                    pieces: integrate_pieces(&spans, 3, t),
                    peak_sd: v,
                    peak_sdd: amax,
                })
            }
            Profile::Quintic => {
                let c = [
                    0.0,
                    0.0,
                    0.0,
                    10.0 / t.powi(3),
                    -15.0 / t.powi(4),
                    6.0 / t.powi(5),
                ];
                Ok(NormProfile {
                    pieces: vec![NormPiece { t0: 0.0, t1: t, c }],
                    peak_sd: 15.0 / (8.0 * t),
                    peak_sdd: 10.0 / (3.0f64.sqrt() * t * t),
                })
            }
        }
    }
}

/// One point-to-point segment of a [`Trajectory`].
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Start time within the trajectory, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
    /// Joint values at the start, rad.
    pub q0: Vec<f64>,
    /// Joint displacement `q_end - q0`, rad.
    pub dq: Vec<f64>,
    profile: NormProfile,
}

/// A smooth piece of a trajectory: on `[t0, t1]` the joint values are polynomials in `t`
/// (breakpoints are where the profile's acceleration or jerk jumps, and segment ends).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// Start time, s.
    pub t0: f64,
    /// End time, s.
    pub t1: f64,
    /// Index of the segment it belongs to.
    pub segment: usize,
    index: usize,
}

/// A synchronised joint-space motion: one or more point-to-point segments through waypoints,
/// each at rest at both ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    n: usize,
    profile: Profile,
    segments: Vec<Segment>,
    pieces: Vec<Piece>,
}

fn check_pose(
    which: &str,
    q: &[f64],
    n: usize,
    limits: &[JointLimits],
) -> Result<(), TrajectoryError> {
    if q.len() != n {
        return Err(TrajectoryError::WrongLength {
            which: which.to_string(),
            expected: n,
            got: q.len(),
        });
    }
    for (i, &v) in q.iter().enumerate() {
        if !v.is_finite() {
            return Err(TrajectoryError::NonFinite {
                which: which.to_string(),
                joint: i,
            });
        }
        if let Some([lo, hi]) = limits.get(i).and_then(|l| l.q)
            && (v < lo || v > hi)
        {
            return Err(TrajectoryError::OutOfLimits {
                which: which.to_string(),
                joint: i,
                value: v,
                limits: [lo, hi],
            });
        }
    }
    Ok(())
}

fn check_duration(t: f64) -> Result<(), TrajectoryError> {
    if !(t.is_finite() && t > 0.0) {
        Err(TrajectoryError::BadDuration(t))
    } else if t > MAX_DURATION_S {
        Err(TrajectoryError::DurationTooLong(t))
    } else {
        Ok(())
    }
}

impl Trajectory {
    /// A point-to-point motion from `q_start` to `q_goal` in `duration` seconds.
    ///
    /// `limits` are the joints' limits (`&[]` for none): the poses must lie within the
    /// position limits, and [`AccelTime::FromLimits`] uses the acceleration limits. Speed and
    /// acceleration limits are not errors here: they depend on the duration, so the energy
    /// evaluator reports them as infeasibility.
    pub fn ptp(
        q_start: &[f64],
        q_goal: &[f64],
        duration: f64,
        profile: Profile,
        limits: &[JointLimits],
    ) -> Result<Trajectory, TrajectoryError> {
        Self::through(
            &[q_start.to_vec(), q_goal.to_vec()],
            &[duration],
            profile,
            limits,
        )
    }

    /// A motion through `waypoints` (at least two), stopping at each: segment `k` goes from
    /// waypoint `k` to `k + 1` in `durations[k]` seconds with its own copy of `profile`.
    pub fn through(
        waypoints: &[Vec<f64>],
        durations: &[f64],
        profile: Profile,
        limits: &[JointLimits],
    ) -> Result<Trajectory, TrajectoryError> {
        if waypoints.len() < 2 {
            return Err(TrajectoryError::BadWaypoints(format!(
                "a motion needs at least two poses, got {}",
                waypoints.len()
            )));
        }
        if durations.len() + 1 != waypoints.len() {
            return Err(TrajectoryError::BadWaypoints(format!(
                "{} poses need {} segment durations, got {}",
                waypoints.len(),
                waypoints.len() - 1,
                durations.len()
            )));
        }
        let n = waypoints[0].len();
        let last = waypoints.len() - 1;
        for (k, w) in waypoints.iter().enumerate() {
            let which = match k {
                0 => "start".to_string(),
                k if k == last => "goal".to_string(),
                k => format!("via {k}"),
            };
            check_pose(&which, w, n, limits)?;
        }
        if n == 0 {
            return Err(TrajectoryError::BadWaypoints(
                "the poses have no joint values".into(),
            ));
        }
        for &d in durations {
            check_duration(d)?;
        }
        let total: f64 = durations.iter().sum();
        if total > MAX_DURATION_S * (1.0 + 1e-12) {
            return Err(TrajectoryError::DurationTooLong(total));
        }
        let mut segments = Vec::with_capacity(durations.len());
        let mut pieces = Vec::new();
        let mut start = 0.0;
        for (k, &d) in durations.iter().enumerate() {
            check_duration(d)?;
            let q0 = waypoints[k].clone();
            let dq: Vec<f64> = waypoints[k + 1]
                .iter()
                .zip(&q0)
                .map(|(b, a)| b - a)
                .collect();
            let prof = NormProfile::build(profile, d, &dq, limits)?;
            if !(prof.peak_sd.is_finite() && prof.peak_sdd.is_finite()) {
                return Err(TrajectoryError::ProfileOverflow {
                    segment: k,
                    duration: d,
                });
            }
            prof.reaches_goal(d)
                .map_err(|s_end| TrajectoryError::MissesGoal { segment: k, s_end })?;
            for (i, p) in prof.pieces.iter().enumerate() {
                pieces.push(Piece {
                    t0: start + p.t0,
                    t1: start + p.t1,
                    segment: k,
                    index: i,
                });
            }
            segments.push(Segment {
                start,
                duration: d,
                q0,
                dq,
                profile: prof,
            });
            start += d;
        }
        Ok(Trajectory {
            n,
            profile,
            segments,
            pieces,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// The profile every segment uses.
    pub fn profile(&self) -> Profile {
        self.profile
    }

    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        let s = self.segments.last().expect("at least one segment");
        s.start + s.duration
    }

    /// The segments, in time order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The smooth pieces, in time order; they tile `[0, duration]`.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Times where a piece ends or starts, from 0 to the duration.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut b: Vec<f64> = self.pieces.iter().map(|p| p.t0).collect();
        b.push(self.duration());
        b
    }

    /// Joint values, speeds and accelerations at time `t` of piece `p` (`t` is not clamped
    /// to the piece, so one-sided values at its ends are available). Slices have length
    /// [`dof`](Self::dof); a precondition, checked in debug builds.
    #[inline]
    pub fn eval_piece(&self, p: &Piece, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        debug_assert!(q.len() == self.n && qd.len() == self.n && qdd.len() == self.n);
        let seg = &self.segments[p.segment];
        let (s, sd, sdd) = seg.profile.pieces[p.index].eval(t - seg.start);
        for i in 0..self.n {
            let d = seg.dq[i];
            q[i] = seg.q0[i] + d * s;
            qd[i] = d * sd;
            qdd[i] = d * sdd;
        }
    }

    /// The normalised profile `(s, s', s'')` of piece `p` at time `t`.
    #[inline]
    pub fn norm_piece(&self, p: &Piece, t: f64) -> (f64, f64, f64) {
        let seg = &self.segments[p.segment];
        seg.profile.pieces[p.index].eval(t - seg.start)
    }

    /// The piece that holds time `t` (clamped to `[0, duration]`; at a breakpoint, the later
    /// piece).
    pub fn piece_at(&self, t: f64) -> &Piece {
        let k = self.pieces.partition_point(|p| p.t0 <= t);
        &self.pieces[k.saturating_sub(1)]
    }

    /// Joint values, speeds and accelerations at time `t`, clamped to `[0, duration]`.
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let t = t.clamp(0.0, self.duration());
        let p = *self.piece_at(t);
        self.eval_piece(&p, t, q, qd, qdd);
    }

    /// Largest `|qd_i|` along the motion, rad/s. `i` is a joint index below
    /// [`dof`](Self::dof); a larger one panics (a programming error, not user data).
    pub fn peak_speed(&self, i: usize) -> f64 {
        self.segments
            .iter()
            .map(|s| s.dq[i].abs() * s.profile.peak_sd)
            .fold(0.0, f64::max)
    }

    /// Largest `|qdd_i|` along the motion, rad/s^2. `i` below [`dof`](Self::dof), as for
    /// [`peak_speed`](Self::peak_speed).
    pub fn peak_accel(&self, i: usize) -> f64 {
        self.segments
            .iter()
            .map(|s| s.dq[i].abs() * s.profile.peak_sdd)
            .fold(0.0, f64::max)
    }

    /// The same waypoints and profile with every segment duration multiplied by `factor`.
    pub fn rescaled(
        &self,
        factor: f64,
        limits: &[JointLimits],
    ) -> Result<Trajectory, TrajectoryError> {
        let mut w: Vec<Vec<f64>> = self.segments.iter().map(|s| s.q0.clone()).collect();
        let last = self.segments.last().expect("at least one segment");
        w.push(last.q0.iter().zip(&last.dq).map(|(a, d)| a + d).collect());
        let d: Vec<f64> = self.segments.iter().map(|s| s.duration * factor).collect();
        Trajectory::through(&w, &d, self.profile, limits)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd_check(tr: &Trajectory) {
        let n = tr.dof();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut q2, mut qd2, mut qdd2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for p in tr.pieces() {
            for k in 1..10 {
                let t = p.t0 + (p.t1 - p.t0) * k as f64 / 10.0;
                let h = 1e-6 * (p.t1 - p.t0);
                tr.eval_piece(p, t - h, &mut q, &mut qd, &mut qdd);
                tr.eval_piece(p, t + h, &mut q2, &mut qd2, &mut qdd2);
                let (mut qm, mut qdm, mut qddm) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                tr.eval_piece(p, t, &mut qm, &mut qdm, &mut qddm);
                for i in 0..n {
                    let v = (q2[i] - q[i]) / (2.0 * h);
                    let a = (qd2[i] - qd[i]) / (2.0 * h);
                    assert!((v - qdm[i]).abs() < 1e-6 * (1.0 + qdm[i].abs()), "qd");
                    assert!((a - qddm[i]).abs() < 1e-5 * (1.0 + qddm[i].abs()), "qdd");
                }
            }
        }
        // Continuity of q and qd across breakpoints, rest at both ends.
        for w in tr.pieces().windows(2) {
            tr.eval_piece(&w[0], w[0].t1, &mut q, &mut qd, &mut qdd);
            tr.eval_piece(&w[1], w[1].t0, &mut q2, &mut qd2, &mut qdd2);
            for i in 0..n {
                assert!((q[i] - q2[i]).abs() < 1e-12);
                assert!((qd[i] - qd2[i]).abs() < 1e-10 * (1.0 + qd[i].abs()));
            }
        }
        tr.eval(0.0, &mut q, &mut qd, &mut qdd);
        assert!(qd.iter().all(|v| v.abs() < 1e-12));
        tr.eval(tr.duration(), &mut q, &mut qd, &mut qdd);
        assert!(qd.iter().all(|v| v.abs() < 1e-10));
    }

    #[test]
    fn profiles_reach_goal_and_are_consistent() {
        let a = [0.1, -0.5, 1.0];
        let b = [1.2, 0.3, -0.4];
        for p in [
            Profile::trapezoid(0.2),
            Profile::trapezoid(0.5),
            Profile::SCurve {
                accel: AccelTime::Fraction(0.3),
                jerk_fraction: 0.25,
            },
            Profile::SCurve {
                accel: AccelTime::Fraction(0.5),
                jerk_fraction: 0.5,
            },
            Profile::Quintic,
        ] {
            let tr = Trajectory::ptp(&a, &b, 1.7, p, &[]).unwrap();
            let (mut q, mut qd, mut qdd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            tr.eval(1.7, &mut q, &mut qd, &mut qdd);
            for i in 0..3 {
                assert!((q[i] - b[i]).abs() < 1e-12, "{p:?}");
            }
            fd_check(&tr);
            // Peak speed and acceleration agree with a dense scan.
            let mut vmax: f64 = 0.0;
            let mut amax: f64 = 0.0;
            for k in 0..=20000 {
                tr.eval(1.7 * k as f64 / 20000.0, &mut q, &mut qd, &mut qdd);
                vmax = vmax.max(qd[0].abs());
                amax = amax.max(qdd[0].abs());
            }
            assert!((vmax - tr.peak_speed(0)).abs() < 1e-6 * vmax, "{p:?}");
            assert!((amax - tr.peak_accel(0)).abs() < 1e-3 * amax, "{p:?}");
        }
    }

    #[test]
    fn trapezoid_matches_paper_formulas() {
        let tr = Trajectory::ptp(
            &[0.0, 0.0],
            &[2.0, -1.0],
            2.0,
            Profile::trapezoid(0.25),
            &[],
        )
        .unwrap();
        // t_a = 0.5, v_i = dq_i / (T - t_a), a_i = v_i / t_a.
        assert!((tr.peak_speed(0) - 2.0 / 1.5).abs() < 1e-14);
        assert!((tr.peak_accel(1) - 1.0 / 1.5 / 0.5).abs() < 1e-14);
        assert_eq!(tr.breakpoints(), vec![0.0, 0.5, 1.5, 2.0]);
    }

    #[test]
    fn accel_from_limits() {
        let lim = [
            JointLimits {
                qdd_max: Some(4.0),
                ..Default::default()
            },
            JointLimits {
                qdd_max: Some(100.0),
                ..Default::default()
            },
        ];
        let p = Profile::Trapezoid(AccelTime::FromLimits);
        let tr = Trajectory::ptp(&[0.0, 0.0], &[1.0, 1.0], 2.0, p, &lim).unwrap();
        assert!((tr.peak_accel(0) - 4.0).abs() < 1e-12);
        // Triangular minimum: T = 2 sqrt(dq / a) = 1 s.
        match Trajectory::ptp(&[0.0, 0.0], &[1.0, 1.0], 0.9, p, &lim) {
            Err(TrajectoryError::AccelLimitsTooLow { min_duration, .. }) => {
                assert!((min_duration - 1.0).abs() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(
            Trajectory::ptp(&[0.0], &[1.0], 2.0, p, &[]),
            Err(TrajectoryError::NoAccelLimits)
        );
        let s = Profile::SCurve {
            accel: AccelTime::FromLimits,
            jerk_fraction: 0.3,
        };
        let tr = Trajectory::ptp(&[0.0, 0.0], &[1.0, 1.0], 2.0, s, &lim).unwrap();
        assert!((tr.peak_accel(0) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let p = Profile::trapezoid(0.2);
        for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Trajectory::ptp(&[0.0], &[1.0], t, p, &[]),
                Err(TrajectoryError::BadDuration(_))
            ));
        }
        for f in [0.0, 0.51, -0.1, f64::NAN] {
            assert!(matches!(
                Trajectory::ptp(&[0.0], &[1.0], 1.0, Profile::trapezoid(f), &[]),
                Err(TrajectoryError::BadFraction { .. })
            ));
        }
        assert!(matches!(
            Trajectory::ptp(&[0.0], &[1.0, 2.0], 1.0, p, &[]),
            Err(TrajectoryError::WrongLength { .. })
        ));
        assert!(matches!(
            Trajectory::ptp(&[0.0], &[f64::NAN], 1.0, p, &[]),
            Err(TrajectoryError::NonFinite { .. })
        ));
        let lim = [JointLimits {
            q: Some([-1.0, 1.0]),
            ..Default::default()
        }];
        let e = Trajectory::ptp(&[0.0], &[1.5], 1.0, p, &lim).unwrap_err();
        assert!(e.to_string().contains("outside its limits"), "{e}");
    }

    fn end_state(tr: &Trajectory) -> (Vec<f64>, Vec<f64>) {
        let n = tr.dof();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        tr.eval(tr.duration(), &mut q, &mut qd, &mut qdd);
        (q, qd)
    }

    #[test]
    fn extreme_fractions_reach_the_goal_or_are_refused() {
        let (a, b) = ([0.0, 0.0], [1.0, -2.0]);
        let fracs = [MIN_PHASE_FRACTION, 2e-6, 1e-5, 1e-3, 0.4999999999999, 0.5];
        for &f in &fracs {
            for t in [1e-3, 1.0, 1.5, 1e6] {
                let tr = Trajectory::ptp(&a, &b, t, Profile::trapezoid(f), &[]).unwrap();
                let (q, qd) = end_state(&tr);
                assert!(
                    (q[0] - 1.0).abs() < 1e-9 && (q[1] + 2.0).abs() < 1e-9,
                    "{f} {t} {q:?}"
                );
                assert!(qd.iter().all(|v| (v * t).abs() < 1e-6), "{f} {t} {qd:?}");
                // The cruise speed is the synchronised one, so the arm moves.
                assert!((tr.peak_speed(0) - 1.0 / (t - f * t)).abs() < 1e-9 / t);
                for &r in &[0.5, 0.25] {
                    let p = Profile::SCurve {
                        accel: AccelTime::Fraction(f.max(MIN_PHASE_FRACTION / r)),
                        jerk_fraction: r,
                    };
                    let tr = Trajectory::ptp(&a, &b, t, p, &[]).unwrap();
                    let (q, _) = end_state(&tr);
                    assert!((q[0] - 1.0).abs() < 1e-9, "{p:?} {t} {q:?}");
                }
            }
        }
        let tr = Trajectory::ptp(&a, &b, 1.0, Profile::trapezoid(1e-4), &[]).unwrap();
        fd_check(&tr);
        for f in [9e-7, 1e-9, 1e-12, 1e-300, f64::MIN_POSITIVE] {
            let e = Trajectory::ptp(&a, &b, 1.5, Profile::trapezoid(f), &[]).unwrap_err();
            assert!(
                matches!(
                    e,
                    TrajectoryError::PhaseTooShort {
                        which: "acceleration",
                        ..
                    }
                ),
                "{e:?}"
            );
            assert!(e.to_string().contains("acceleration fraction"), "{e}");
        }
        let p = Profile::SCurve {
            accel: AccelTime::Fraction(0.25),
            jerk_fraction: 1e-12,
        };
        let e = Trajectory::ptp(&a, &b, 1.5, p, &[]).unwrap_err();
        assert!(
            matches!(e, TrajectoryError::PhaseTooShort { which: "jerk", .. }),
            "{e:?}"
        );
        assert!(e.to_string().contains("jerk fraction"), "{e}");
    }

    #[test]
    fn huge_acceleration_limits_are_refused_not_dropped() {
        let lim = [JointLimits {
            qdd_max: Some(1e15),
            ..Default::default()
        }];
        let p = Profile::Trapezoid(AccelTime::FromLimits);
        let e = Trajectory::ptp(&[0.0], &[1.0], 1.5, p, &lim).unwrap_err();
        assert!(e.to_string().contains("qdd_max"), "{e}");
        // A large but representable limit works and reaches the goal.
        let lim = [JointLimits {
            qdd_max: Some(1e4),
            ..Default::default()
        }];
        let tr = Trajectory::ptp(&[0.0], &[1.0], 1.5, p, &lim).unwrap();
        let (q, _) = end_state(&tr);
        assert!((q[0] - 1.0).abs() < 1e-9);
        assert!((tr.peak_accel(0) - 1e4).abs() < 1e-6);
    }

    #[test]
    fn durations_are_bounded() {
        let p = Profile::trapezoid(0.25);
        assert!(Trajectory::ptp(&[0.0], &[1.0], MAX_DURATION_S, p, &[]).is_ok());
        for t in [1.000001 * MAX_DURATION_S, 1e306, f64::MAX] {
            assert_eq!(
                Trajectory::ptp(&[0.0], &[1.0], t, p, &[]),
                Err(TrajectoryError::DurationTooLong(t))
            );
        }
        let w = vec![vec![0.0], vec![1.0], vec![2.0]];
        let d = [0.6 * MAX_DURATION_S, 0.6 * MAX_DURATION_S];
        assert!(matches!(
            Trajectory::through(&w, &d, p, &[]),
            Err(TrajectoryError::DurationTooLong(_))
        ));
    }

    #[test]
    fn via_points_and_lookup() {
        let w = vec![vec![0.0, 0.0], vec![1.0, 0.5], vec![0.0, 1.0]];
        let tr = Trajectory::through(&w, &[1.0, 2.0], Profile::Quintic, &[]).unwrap();
        assert_eq!(tr.duration(), 3.0);
        assert_eq!(tr.breakpoints(), vec![0.0, 1.0, 3.0]);
        let (mut q, mut qd, mut qdd) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        tr.eval(1.0, &mut q, &mut qd, &mut qdd);
        assert!((q[0] - 1.0).abs() < 1e-12 && qd[0].abs() < 1e-12);
        fd_check(&tr);
        let r = tr.rescaled(2.0, &[]).unwrap();
        assert_eq!(r.duration(), 6.0);
        assert!(Trajectory::through(&w, &[1.0], Profile::Quintic, &[]).is_err());
    }
}
