//! What the `dynamics`, `energy` and `sweep` commands share: the model behind a `<robot>`
//! argument, joint values from a pose name or a list of angles, the payload, and the motion
//! options.

use robot_energy::energy::{EnergyOptions, Regen};
use robot_energy::sweep::Motion;
use robot_energy::trajectory::{AccelTime, Profile};
use robot_energy::{Payload, RobotDynamics};
use robot_spec::Robot;
use robot_spec::numeric::NumericModel;

use super::CliError;
use super::robot_arg::RobotArg;

/// The model a `<robot>` argument stands for: a shipped robot's generated closed-form code,
/// or the numeric reference model of a YAML file.
pub enum Model {
    /// Generated code of a shipped robot.
    Generated(&'static (dyn RobotDynamics + Sync)),
    /// The numeric reference model.
    Numeric(Box<NumericModel>),
}

impl Model {
    /// The model for `arg`.
    pub fn of(arg: &RobotArg) -> Model {
        match arg.shipped {
            Some(s) => Model::Generated(s.model),
            None => Model::Numeric(Box::new(NumericModel::new(arg.robot.clone()))),
        }
    }

    /// The model as a trait object (shared between the threads of a parallel sweep).
    pub fn get(&self) -> &(dyn RobotDynamics + Sync) {
        match self {
            Model::Generated(m) => *m,
            Model::Numeric(m) => m.as_ref(),
        }
    }

    /// `generated` or `numeric`.
    pub fn kind(&self) -> &'static str {
        match self {
            Model::Generated(_) => "generated",
            Model::Numeric(_) => "numeric",
        }
    }
}

fn input(m: impl Into<String>) -> CliError {
    CliError::Input(format!("error: {}", m.into()))
}

/// One angle: radians, or degrees with a `deg` suffix (`1.57`, `-30deg`, `90 deg`).
pub fn parse_angle(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let (num, scale) = match t.strip_suffix("deg") {
        Some(n) => (n.trim(), core::f64::consts::PI / 180.0),
        None => (t.strip_suffix("rad").unwrap_or(t).trim(), 1.0),
    };
    match num.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v * scale),
        _ => Err(format!(
            "`{s}` is not an angle (radians, or degrees with a `deg` suffix)"
        )),
    }
}

/// The fields of a list option: comma separated (blanks around a comma allowed), or
/// separated by blanks when there is no comma. An empty field (`0,,0`, `,0`, `0,`) is an
/// error: a dropped value would shift every later one to the wrong joint.
pub fn list_fields<'a>(spec: &'a str, what: &str) -> Result<Vec<&'a str>, CliError> {
    if !spec.contains(',') {
        return Ok(spec.split_whitespace().collect());
    }
    let fields: Vec<&str> = spec.split(',').map(str::trim).collect();
    if let Some(k) = fields.iter().position(|f| f.is_empty()) {
        return Err(input(format!(
            "{what}: value {} of `{}` is empty; give one value per field, separated by commas",
            k + 1,
            spec.escape_debug()
        )));
    }
    Ok(fields)
}

/// Heaviest payload accepted, kg: above the heaviest industrial arm's rated payload by far,
/// and low enough that forces and torques from it stay finite.
pub const MAX_PAYLOAD_KG: f64 = 1e6;

/// Joint values from `spec`: a named pose of the robot, or `n` angles separated by commas or
/// spaces. `what` names the option in messages (`--from`).
pub fn joint_values(robot: &Robot, spec: &str, what: &str) -> Result<Vec<f64>, CliError> {
    let n = robot.dof();
    if let Some(p) = robot.pose(spec.trim()) {
        return Ok(p.q.clone());
    }
    // Loosely split first: `home,` is an unknown pose, not a list with an empty field.
    let parts: Vec<&str> = spec
        .split([',', ' '])
        .filter(|s| !s.trim().is_empty())
        .collect();
    let looks_numeric = parts.iter().all(|p| {
        let t = p.trim().trim_start_matches(['-', '+']).to_ascii_lowercase();
        // `nan` and `inf` parse as floats: meant as numbers, they get the angle error.
        t.starts_with(|c: char| c.is_ascii_digit() || c == '.')
            || t.starts_with("nan")
            || t.starts_with("inf")
    });
    if parts.is_empty() || !looks_numeric {
        let names: Vec<&str> = robot.poses.iter().map(|p| p.name.as_str()).collect();
        let list = if names.is_empty() {
            "this robot has no named poses".to_string()
        } else {
            format!("its poses are {}", names.join(", "))
        };
        return Err(input(format!(
            "{what}: unknown pose `{spec}` of robot {}; {list}, or give {n} angles (rad, or \
             with a `deg` suffix)",
            robot.name
        )));
    }
    let vals: Vec<f64> = list_fields(spec, what)?
        .iter()
        .map(|p| parse_angle(p))
        .collect::<Result<_, _>>()
        .map_err(|e| input(format!("{what}: {e}")))?;
    if vals.len() != n {
        return Err(input(format!(
            "{what}: {} angles given, but robot {} has {n} joints",
            vals.len(),
            robot.name
        )));
    }
    Ok(vals)
}

/// Values of a per-joint vector option such as `--qd` (default zeros).
pub fn joint_vector(robot: &Robot, spec: Option<&str>, what: &str) -> Result<Vec<f64>, CliError> {
    match spec {
        None => Ok(vec![0.0; robot.dof()]),
        Some(s) => {
            let parts: Vec<&str> = list_fields(s, what)?;
            let vals: Vec<f64> = parts
                .iter()
                .map(|p| parse_angle(p))
                .collect::<Result<_, _>>()
                .map_err(|e| input(format!("{what}: {e}")))?;
            if vals.len() != robot.dof() {
                return Err(input(format!(
                    "{what}: {} values given, but robot {} has {} joints",
                    vals.len(),
                    robot.name,
                    robot.dof()
                )));
            }
            Ok(vals)
        }
    }
}

/// The payload: the description's, with its mass replaced by `mass` when given (a payload
/// the description lacks sits at the tool centre point, without inertia).
pub fn payload(model: &dyn RobotDynamics, mass: Option<f64>) -> Result<Payload, CliError> {
    let mut p = model.default_payload();
    if let Some(m) = mass {
        if !(m.is_finite() && m >= 0.0) {
            return Err(input(format!(
                "--payload-mass must be a non-negative number of kg, got {m}"
            )));
        }
        if m > MAX_PAYLOAD_KG {
            return Err(input(format!(
                "--payload-mass must be at most {MAX_PAYLOAD_KG:e} kg, got {m} kg"
            )));
        }
        if p.is_none() {
            p.com = model.tcp();
        }
        p.mass = m;
    }
    Ok(p)
}

/// The velocity profile of every segment (`--profile`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProfileKind {
    /// Trapezoidal velocity (the paper's).
    #[value(alias = "trapezoidal")]
    Trapezoid,
    /// Jerk-limited S-curve.
    #[value(alias = "s-curve")]
    Scurve,
    /// Quintic polynomial (zero velocity and acceleration at both ends).
    Quintic,
}

/// `--dc-link`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DcLinkKind {
    /// One DC link for all drives.
    Shared,
    /// One DC link and brake chopper per drive.
    #[value(name = "per_drive", alias = "per-drive")]
    PerDrive,
}

impl DcLinkKind {
    /// The runtime's topology.
    pub fn dc_link(self) -> robot_energy::DcLink {
        match self {
            DcLinkKind::Shared => robot_energy::DcLink::Shared,
            DcLinkKind::PerDrive => robot_energy::DcLink::PerDrive,
        }
    }
}

/// `--regen`: `net`, `none` (or `no_regen`) or an efficiency in [0, 1].
pub fn parse_regen(s: &str) -> Result<Regen, String> {
    Regen::parse(s)
}

/// Motion options shared by `energy`, `simulate` and `sweep`.
#[derive(clap::Args, Debug, Clone)]
pub struct MotionArgs {
    /// Start: a named pose of the robot (see `inspect`) or one angle per joint, comma
    /// separated, in rad or with a `deg` suffix (`0,-90deg,90deg,0,0,0`). Default: the
    /// robot's pose named `start`.
    #[arg(long, allow_hyphen_values = true, default_value = "start")]
    pub from: String,
    /// Goal: a named pose or angles, as for `--from`. Default: the robot's pose named `goal`.
    #[arg(long, allow_hyphen_values = true, default_value = "goal")]
    pub to: String,
    /// Intermediate poses to pass through (stopping at each), in order; repeat the option.
    /// The duration is shared in proportion to each segment's largest joint displacement.
    #[arg(long, allow_hyphen_values = true)]
    pub via: Vec<String>,
    /// Velocity profile.
    #[arg(long, value_enum, default_value_t = ProfileKind::Trapezoid)]
    pub profile: ProfileKind,
    /// Acceleration time as a fraction of each segment's duration, in (0, 0.5]; or `limits`
    /// for the shortest time the joints' acceleration limits allow.
    #[arg(long, default_value = "0.25", allow_hyphen_values = true)]
    pub accel_fraction: String,
    /// S-curve only: jerk time as a fraction of the acceleration time, in (0, 0.5].
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.25)]
    pub jerk_fraction: f64,
    /// Regeneration: `net` (braking energy fully credited, the paper's Eq. 18), `none`
    /// (negative bus power counts as zero) or an efficiency in [0, 1].
    #[arg(long, default_value = "net", allow_hyphen_values = true, value_parser = parse_regen)]
    pub regen: Regen,
    /// DC-link topology, overriding the robot file's `cabinet.dc_link`: `shared` (the policy
    /// acts on the summed power of the drives) or `per_drive` (each drive has its own link and
    /// brake chopper; the policy acts on each drive's power).
    #[arg(long, value_enum)]
    pub dc_link: Option<DcLinkKind>,
    /// Payload mass, kg (at the description's payload centre of mass, or the tool centre
    /// point); default: the description's payload.
    #[arg(long, allow_hyphen_values = true)]
    pub payload_mass: Option<f64>,
}

impl MotionArgs {
    /// The profile.
    pub fn profile(&self) -> Result<Profile, CliError> {
        let accel = match self.accel_fraction.trim() {
            "limits" => AccelTime::FromLimits,
            s => match s.parse::<f64>() {
                Ok(f) if f.is_finite() && f > 0.0 && f <= 0.5 => AccelTime::Fraction(f),
                _ => {
                    return Err(input(format!(
                        "--accel-fraction must be in (0, 0.5] or `limits`, got `{s}`"
                    )));
                }
            },
        };
        match self.profile {
            ProfileKind::Trapezoid => Ok(Profile::Trapezoid(accel)),
            ProfileKind::Scurve => {
                let r = self.jerk_fraction;
                if !(r.is_finite() && r > 0.0 && r <= 0.5) {
                    return Err(input(format!(
                        "--jerk-fraction must be in (0, 0.5], got {r}"
                    )));
                }
                Ok(Profile::SCurve {
                    accel,
                    jerk_fraction: r,
                })
            }
            ProfileKind::Quintic => Ok(Profile::Quintic),
        }
    }

    /// The motion (waypoints and `profile`) on `robot`.
    pub fn motion(&self, robot: &Robot, profile: Profile) -> Result<Motion, CliError> {
        let mut w = vec![joint_values(robot, &self.from, "--from")?];
        for (k, v) in self.via.iter().enumerate() {
            w.push(joint_values(robot, v, &format!("--via #{}", k + 1))?);
        }
        w.push(joint_values(robot, &self.to, "--to")?);
        Ok(if w.len() == 2 {
            Motion::ptp(&w[0], &w[1], profile)
        } else {
            Motion::through(w, profile)
        })
    }

    /// The energy options.
    pub fn energy_options(&self, model: &dyn RobotDynamics) -> Result<EnergyOptions, CliError> {
        Ok(EnergyOptions {
            regen: self.regen,
            payload: Some(payload(model, self.payload_mass)?),
            dc_link: self.dc_link.map(DcLinkKind::dc_link),
            ..Default::default()
        })
    }
}

/// Parses a duration in seconds (positive, finite).
pub fn duration(s: &str, what: &str) -> Result<f64, CliError> {
    match s.trim().trim_end_matches('s').trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        _ => Err(input(format!(
            "{what}: a duration must be a positive number of seconds, got `{s}`"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles() {
        assert_eq!(parse_angle("1.5"), Ok(1.5));
        assert!((parse_angle("90deg").unwrap() - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((parse_angle("-45 deg").unwrap() + core::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!(parse_angle("abc").is_err());
        assert!(parse_angle("nan").is_err());
    }
}
