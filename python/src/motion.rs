//! The motion arguments that `energy`, `sweep` and `simulate` share, read as the command
//! line reads its options: poses by name or as angles, the profile, the regeneration policy,
//! the DC link and the payload.

use energy::energy::{EnergyOptions, EnergyReport, Regen};
use energy::sweep::{Motion, Sweeper};
use energy::trajectory::{AccelTime, Profile};
use energy::{DcLink, RobotDynamics};
use pyo3::prelude::*;

use crate::errors::{self, InfeasibleError};
use crate::robot::Robot;

/// The motion options of one call, as given from Python.
pub struct MotionArgs<'a, 'py> {
    pub from: &'a Bound<'py, PyAny>,
    pub to: &'a Bound<'py, PyAny>,
    pub via: &'a [Bound<'py, PyAny>],
    pub profile: &'a str,
    pub accel_fraction: Option<&'a Bound<'py, PyAny>>,
    pub jerk_fraction: f64,
    pub regen: Option<&'a Bound<'py, PyAny>>,
    pub dc_link: Option<&'a str>,
    pub payload: Option<&'a Bound<'py, PyAny>>,
}

/// A motion on a robot with its energy options (the command line's session).
pub struct Session {
    pub profile: Profile,
    pub motion: Motion,
    pub opts: EnergyOptions,
}

/// A duration in seconds: positive and finite.
pub fn duration(t: f64, what: &str) -> PyResult<f64> {
    if t.is_finite() && t > 0.0 {
        Ok(t)
    } else {
        Err(errors::input(format!(
            "{what}: a duration must be a positive number of seconds, got {t}"
        )))
    }
}

/// Joint angles from a pose name or a sequence of angles in rad.
fn pose(robot: &Robot, v: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let r = &robot.robot;
    let n = r.dof();
    if let Ok(name) = v.extract::<String>() {
        if let Some(p) = r.pose(name.trim()) {
            return Ok(p.q.clone());
        }
        let names: Vec<&str> = r.poses.iter().map(|p| p.name.as_str()).collect();
        let list = if names.is_empty() {
            "this robot has no named poses".to_string()
        } else {
            format!("its poses are {}", names.join(", "))
        };
        return Err(errors::input(format!(
            "{what}: unknown pose `{name}` of robot {}; {list}, or give {n} angles (rad)",
            r.name
        )));
    }
    let j = crate::arrays::joints(v, what, n)?;
    if j.batched {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: expected one pose of shape ({n},), got a batch of {} poses",
            j.rows
        )));
    }
    Ok(j.values)
}

fn profile(args: &MotionArgs<'_, '_>) -> PyResult<Profile> {
    let accel = match args.accel_fraction {
        None => AccelTime::Fraction(0.25),
        Some(a) => match a.extract::<String>() {
            Ok(s) if s.trim() == "limits" => AccelTime::FromLimits,
            Ok(s) => {
                return Err(errors::input(format!(
                    "accel_fraction must be in (0, 0.5] or \"limits\", got \"{s}\""
                )));
            }
            Err(_) => {
                let f: f64 = a.extract().map_err(|_| {
                    errors::input("accel_fraction must be a number in (0, 0.5] or \"limits\"")
                })?;
                if !(f.is_finite() && f > 0.0 && f <= 0.5) {
                    return Err(errors::input(format!(
                        "accel_fraction must be in (0, 0.5] or \"limits\", got {f}"
                    )));
                }
                AccelTime::Fraction(f)
            }
        },
    };
    match args.profile {
        "trapezoid" | "trapezoidal" => Ok(Profile::Trapezoid(accel)),
        "scurve" | "s-curve" => {
            let r = args.jerk_fraction;
            if !(r.is_finite() && r > 0.0 && r <= 0.5) {
                return Err(errors::input(format!(
                    "jerk_fraction must be in (0, 0.5], got {r}"
                )));
            }
            Ok(Profile::SCurve {
                accel,
                jerk_fraction: r,
            })
        }
        "quintic" => Ok(Profile::Quintic),
        p => Err(errors::input(format!(
            "profile: `{}` is not a valid value\n  = help: valid values: trapezoid, scurve, quintic",
            p.escape_debug()
        ))),
    }
}

pub fn regen(v: Option<&Bound<'_, PyAny>>) -> PyResult<Regen> {
    let Some(v) = v else { return Ok(Regen::Net) };
    if let Ok(s) = v.extract::<String>() {
        return Regen::parse(&s).map_err(errors::input);
    }
    let e: f64 = v
        .extract()
        .map_err(|_| errors::input("regen must be \"net\", \"none\" or an efficiency in [0, 1]"))?;
    if (0.0..=1.0).contains(&e) {
        Ok(Regen::Efficiency(e))
    } else {
        Err(errors::input(format!(
            "regeneration must be `net`, `none` or an efficiency in [0, 1], got {e}"
        )))
    }
}

fn dc_link(v: Option<&str>) -> PyResult<Option<DcLink>> {
    match v {
        None => Ok(None),
        Some("shared") => Ok(Some(DcLink::Shared)),
        Some("per_drive" | "per-drive") => Ok(Some(DcLink::PerDrive)),
        Some(s) => Err(errors::input(format!(
            "dc_link: `{}` is not a valid value\n  = help: valid values: shared, per_drive",
            s.escape_debug()
        ))),
    }
}

/// The energy options of a call: regeneration policy, DC link and payload as given.
pub fn energy_options(
    robot: &Robot,
    regen_arg: Option<&Bound<'_, PyAny>>,
    dc_link_arg: Option<&str>,
    payload: Option<&Bound<'_, PyAny>>,
) -> PyResult<EnergyOptions> {
    Ok(EnergyOptions {
        regen: regen(regen_arg)?,
        payload: Some(robot.payload(payload)?),
        dc_link: dc_link(dc_link_arg)?,
        ..Default::default()
    })
}

impl Session {
    /// The session of `args` on `robot`.
    pub fn new(robot: &Robot, args: &MotionArgs<'_, '_>) -> PyResult<Session> {
        let profile = profile(args)?;
        let mut w = vec![pose(robot, args.from, "from_")?];
        for (k, v) in args.via.iter().enumerate() {
            w.push(pose(robot, v, &format!("via[{k}]"))?);
        }
        w.push(pose(robot, args.to, "to")?);
        let motion = if w.len() == 2 {
            Motion::ptp(&w[0], &w[1], profile)
        } else {
            Motion::through(w, profile)
        };
        let opts = energy_options(robot, args.regen, args.dc_link, args.payload)?;
        Ok(Session {
            profile,
            motion,
            opts,
        })
    }

    /// A sweeper of the motion on `model` (checks the waypoints).
    pub fn sweeper<'m>(
        &self,
        model: &'m (dyn RobotDynamics + Sync),
    ) -> PyResult<Sweeper<'m, dyn RobotDynamics + Sync + 'm>> {
        Sweeper::new(model, self.motion.clone(), self.opts).map_err(errors::input)
    }

    /// The energy report at `t`, or `InfeasibleError` when no trajectory exists.
    pub fn point(&self, robot: &Robot, t: f64) -> PyResult<EnergyReport> {
        let p = self
            .sweeper(robot.model.get())?
            .point(t)
            .map_err(errors::input)?;
        match p.report {
            Some(r) => Ok(r),
            None => Err(InfeasibleError::new_err(format!(
                "error: the motion is infeasible in {t} s: {}",
                p.reason
            ))),
        }
    }
}
