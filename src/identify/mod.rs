//! Identification: fit a robot file's unknown parameters to recorded motions
//! (docs/identification.md), and the excitation trajectories to record for it.
//!
//! Start at [`identify`]: it takes the nominal [`Robot`] and loaded logs
//! ([`crate::recorded`]), and runs
//! - [`rigid`]: weighted least squares (Gautier's weights) of the base inertial parameters
//!   and friction from torque and current columns;
//! - [`consistency`]: the link parameters nearest to nominal with those base parameters,
//!   checked per link (positive mass, triangle inequality);
//! - [`power`]: the drive loss parameters (auxiliary power, winding resistance, inverter
//!   threshold) from an electrical power column;
//!
//! and returns the calibrated robot, every parameter with its standard deviation, the
//! condition numbers and the residuals, which [`yaml::write`] turns into a robot file
//! ([`yaml::write_with_urdf`] a URDF and a robot file for a robot read from a URDF).
//! [`excite`] makes the periodic excitation motion (Swevers et al. 1997) to log.
//! [`lsq`] holds the least-squares machinery.

pub mod consistency;
pub mod excite;
pub mod files;
pub mod lsq;
pub mod power;
pub mod rigid;
pub mod urdf;
pub mod yaml;

use robot_core::Payload;
use robot_spec::Robot;
use robot_spec::numeric::NumericModel;
use robot_spec::numeric::regressor::base_parameters;

use crate::energy::{EnergyOptions, Regen};
use crate::recorded::RecordedMotion;
use crate::recorded::energy::{Comparison, evaluate};

/// What a parameter is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Base inertial parameter `k` (of the link parameters' base).
    Base(usize),
    /// Joint-side viscous friction of a joint, N m s/rad.
    JointViscous(usize),
    /// Joint-side Coulomb friction, N m.
    JointCoulomb(usize),
    /// Rotor inertia referred to the joint, `N^2 Jm`, kg m^2.
    Rotor(usize),
    /// Motor viscous friction referred to the joint, `N^2 Bm`, N m s/rad.
    MotorViscous(usize),
    /// Motor Coulomb friction referred to the joint, `|N| tau_c`, N m.
    MotorCoulomb(usize),
    /// Auxiliary power of the cabinet, W.
    Auxiliary,
    /// A factor on every drive's winding resistance.
    ResistanceScale,
    /// A shift of every inverter's threshold voltage, V.
    InverterShift,
}

/// One identified (or fixed) parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// What it is.
    pub kind: Kind,
    /// Name for tables (`base XX_a2`, `viscous a1`, `rs a3`).
    pub name: String,
    /// The nominal file's value.
    pub nominal: f64,
    /// The estimate (the nominal value when not identified).
    pub value: f64,
    /// Standard deviation of the estimate (0 when not identified).
    pub std: f64,
    /// Whether the data determined it (otherwise it stays nominal).
    pub identified: bool,
    /// The files it was identified from (comma-separated; empty when not identified).
    pub sources: String,
    /// For a base parameter: the combination of standard parameters it stands for.
    pub regrouping: Option<String>,
}

impl Parameter {
    fn new(kind: Kind, name: String, nominal: f64, sources: &str) -> Parameter {
        Parameter {
            kind,
            name,
            nominal,
            value: nominal,
            std: 0.0,
            identified: false,
            sources: sources.to_owned(),
            regrouping: None,
        }
    }
}

/// How to identify.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdentifyOptions {
    /// Payload carried during the logs (`None`: the file's).
    pub payload: Option<Payload>,
    /// Regeneration policy behind a `power_w` column.
    pub regen: Regen,
    /// Use every `stride`-th sample in the fits (derivatives use all samples).
    pub stride: usize,
    /// Seed of the random states that find the base parameters.
    pub seed: u64,
    /// A joint's torque and current samples below this speed are not fitted, rad/s: near
    /// rest, friction is not the Coulomb-plus-viscous model (stiction, Stribeck effect) and
    /// the sign of a differentiated speed is not reliable.
    pub min_speed: f64,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        IdentifyOptions {
            payload: None,
            regen: Regen::Net,
            stride: 1,
            seed: 1,
            min_speed: DEFAULT_MIN_SPEED,
        }
    }
}

/// The model against one log, before and after.
#[derive(Clone, Debug)]
pub struct LogCheck {
    /// The log, as named.
    pub file: String,
    /// Whether it was held out (not used in the fit).
    pub held_out: bool,
    /// The nominal robot against its measured columns.
    pub nominal: Comparison,
    /// The calibrated robot against them.
    pub calibrated: Comparison,
}

/// The outcome of [`identify`].
#[derive(Clone, Debug)]
pub struct Identification {
    /// The torque and current fit, when a log had such columns.
    pub rigid: Option<rigid::RigidFit>,
    /// The power fit, when a log had a `power_w` column.
    pub power: Option<power::PowerFit>,
    /// How the consistency step came out (with a rigid fit).
    pub consistency: Option<consistency::Consistency>,
    /// Per log (fitted and held out): RMSE before and after.
    pub checks: Vec<LogCheck>,
    /// The calibrated robot.
    pub robot: Robot,
    /// Things the user should know (parameters clamped, links kept nominal).
    pub notes: Vec<String>,
}

impl Identification {
    /// Every parameter, rigid fit first.
    pub fn parameters(&self) -> Vec<&Parameter> {
        let mut v: Vec<&Parameter> = Vec::new();
        if let Some(r) = &self.rigid {
            v.extend(&r.params);
        }
        if let Some(p) = &self.power {
            v.extend(&p.params);
        }
        v
    }
}

/// Why identification could not run.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifyError(pub String);

impl core::fmt::Display for IdentifyError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for IdentifyError {}

/// Default of [`IdentifyOptions::min_speed`], rad/s.
pub const DEFAULT_MIN_SPEED: f64 = 0.01;

/// Above this condition number a fit is reported as poorly conditioned.
pub const POOR_CONDITION: f64 = 1e4;

fn energy_options(robot: &Robot, opts: &IdentifyOptions) -> EnergyOptions {
    EnergyOptions {
        regen: opts.regen,
        payload: Some(opts.payload.unwrap_or(robot.payload)),
        ..Default::default()
    }
}

/// Identifies `robot`'s parameters from `logs` (name, loaded log), and checks the result on
/// `holdout` too (module docs).
pub fn identify(
    robot: &Robot,
    logs: &[(&str, &RecordedMotion)],
    holdout: Option<(&str, &RecordedMotion)>,
    opts: &IdentifyOptions,
) -> Result<Identification, IdentifyError> {
    let n = robot.dof();
    for (name, log) in logs.iter().copied().chain(holdout) {
        if log.dof() != n {
            return Err(IdentifyError(format!(
                "error: {name}: the log has {} joints, robot {} has {n}",
                log.dof(),
                robot.name
            )));
        }
        let l = &log.log;
        if l.tau.iter().all(Option::is_none)
            && l.iq.iter().all(Option::is_none)
            && l.power_w.is_none()
        {
            return Err(IdentifyError(format!(
                "error: {name}: the log has no measured column: identification needs \
                 `tau_<joint>` (N m), `iq_<joint>` (A) or `power_w` (W) columns \
                 (docs/recorded-format.md)"
            )));
        }
    }
    let payload = opts.payload.unwrap_or(robot.payload);
    let eopts = energy_options(robot, opts);
    let model = NumericModel::new(robot.clone());
    let mut notes = Vec::new();
    let mut calibrated = robot.clone();
    let mut consistency = None;
    let has_rigid = logs.iter().any(|(_, l)| {
        l.log.tau.iter().any(Option::is_some)
            || l.log
                .iq
                .iter()
                .zip(&robot.joints)
                .any(|(c, j)| c.is_some() && j.drive.is_some())
    });
    let rigid = if has_rigid {
        let base = base_parameters(&model, &rigid::link_columns(n), 60, opts.seed);
        let fit = rigid::fit(&model, &base, &payload, logs, opts.stride, opts.min_speed)
            .ok_or_else(|| {
                IdentifyError(
                    "error: the torque and current columns do not determine any parameter (too \
                 few samples, or a motion that does not move the joints); record a longer, \
                 richer motion (`robot-energy excite`)"
                        .into(),
                )
            })?;
        if fit.condition > POOR_CONDITION {
            notes.push(format!(
                "the torque/current fit is poorly conditioned (condition number {:.3e}): the \
                 motion does not excite every base parameter, so the values and their standard \
                 deviations are not reliable; record a richer motion (`robot-energy excite`)",
                fit.condition
            ));
        }
        consistency = Some(apply_rigid(
            robot,
            &base,
            &model,
            &fit,
            &mut calibrated,
            &mut notes,
        ));
        Some(fit)
    } else {
        None
    };
    let power = if logs.iter().any(|(_, l)| l.log.power_w.is_some()) {
        let p = power::fit(&calibrated, logs, &eopts, opts.stride);
        match &p {
            Some(p) => {
                if p.condition > POOR_CONDITION {
                    notes.push(format!(
                        "the power fit is poorly conditioned (condition number {:.3e}); its \
                         values are not reliable",
                        p.condition
                    ));
                }
                let x: Vec<f64> = p.params.iter().map(|q| q.value).collect();
                let mut fixed = x.clone();
                for (c, q) in p.params.iter().enumerate() {
                    let bad = match q.kind {
                        Kind::Auxiliary => q.value < 0.0,
                        Kind::ResistanceScale => q.value <= 0.0,
                        _ => false,
                    };
                    if bad {
                        notes.push(format!(
                            "{} came out {} (not physical); the nominal {} is kept",
                            q.name, q.value, q.nominal
                        ));
                        fixed[c] = q.nominal;
                    }
                }
                calibrated = power::apply(&calibrated, &p.params, &fixed);
                for j in calibrated.joints.iter_mut() {
                    if let Some(inv) = j.drive.as_mut().and_then(|d| d.inverter.as_mut())
                        && inv.v_threshold < 0.0
                    {
                        notes.push(format!(
                            "inverter v_threshold of {} came out {} V; 0 is written",
                            j.name, inv.v_threshold
                        ));
                        inv.v_threshold = 0.0;
                    }
                }
            }
            None => notes
                .push("the power column determines no drive parameter; they stay nominal".into()),
        }
        p
    } else {
        None
    };
    let cal_model = NumericModel::new(calibrated.clone());
    let mut checks = Vec::new();
    for (name, log, held) in logs
        .iter()
        .map(|(a, b)| (*a, *b, false))
        .chain(holdout.map(|(a, b)| (a, b, true)))
    {
        let before = evaluate(&model, log, &eopts)
            .map_err(|e| IdentifyError(format!("error: {name}: {e}")))?;
        let after = evaluate(&cal_model, log, &eopts)
            .map_err(|e| IdentifyError(format!("error: {name}: {e}")))?;
        checks.push(LogCheck {
            file: name.to_owned(),
            held_out: held,
            nominal: before.comparison,
            calibrated: after.comparison,
        });
    }
    Ok(Identification {
        rigid,
        power,
        consistency,
        checks,
        robot: calibrated,
        notes,
    })
}

/// Writes the rigid fit into `calibrated`: links through the consistency step, friction and
/// rotor terms clamped at zero.
fn apply_rigid(
    robot: &Robot,
    base: &robot_spec::numeric::regressor::BaseParameters,
    model: &NumericModel,
    fit: &rigid::RigidFit,
    calibrated: &mut Robot,
    notes: &mut Vec<String>,
) -> consistency::Consistency {
    use robot_spec::numeric::regressor::PER_JOINT;
    let pi0 = model.standard_parameters(&Payload::NONE);
    let r = base.len();
    let cols = fit.params.len();
    let b: Vec<f64> = fit.params[..r].iter().map(|p| p.value).collect();
    let constrained: Vec<bool> = fit.params[..r].iter().map(|p| p.identified).collect();
    let mut cov = vec![0.0; r * r];
    for i in 0..r {
        for j in 0..r {
            cov[i * r + j] = fit.cov[i * cols + j];
        }
    }
    let nominal: Vec<robot_spec::Link> = robot.joints.iter().map(|j| j.link).collect();
    let mut c = consistency::recover(base, &b, &cov, &constrained, &nominal, &pi0);
    for l in c.links.iter_mut() {
        let o = PER_JOINT * l.joint;
        // A link the data did not move keeps the file's values exactly.
        let scale = (0..10).map(|t| pi0[o + t].abs()).fold(0.0f64, f64::max);
        let moved = (0..10).any(|t| (c.pi[o + t] - pi0[o + t]).abs() > 1e-6 * scale);
        if l.adjusted && moved {
            calibrated.joints[l.joint].link = l.link;
        } else {
            l.adjusted = false;
        }
    }
    if c.rms_sigma > 3.0 {
        let (w, k) = c.worst_sigma;
        notes.push(format!(
            "no physically consistent arm reproduces the identified base parameters within \
             their uncertainty: RMS misfit {:.2} standard deviations, worst {:.1} ({}); the \
             data and the model disagree (payload, friction model, a joint not moving)",
            c.rms_sigma, w, fit.params[k].name
        ));
    }
    let clamp = |v: f64, what: &str, notes: &mut Vec<String>| -> f64 {
        if v < 0.0 {
            notes.push(format!("{what} came out {v} (negative); 0 is written"));
            0.0
        } else {
            v
        }
    };
    for p in &fit.params {
        if !p.identified {
            continue;
        }
        match p.kind {
            Kind::JointViscous(j) => {
                calibrated.joints[j].friction.viscous = clamp(p.value, &p.name, notes)
            }
            Kind::JointCoulomb(j) => {
                calibrated.joints[j].friction.coulomb = clamp(p.value, &p.name, notes)
            }
            Kind::Rotor(j) | Kind::MotorViscous(j) | Kind::MotorCoulomb(j) => {
                let v = clamp(p.value, &p.name, notes);
                if let Some(d) = &mut calibrated.joints[j].drive {
                    let nn = d.gear_ratio;
                    match p.kind {
                        Kind::Rotor(_) => d.motor.j = v / (nn * nn),
                        Kind::MotorViscous(_) => d.motor.b = v / (nn * nn),
                        _ => d.motor.tau_c = v / nn.abs(),
                    }
                }
            }
            _ => {}
        }
    }
    c
}

/// The comments of the calibrated file: what was identified from which file.
pub fn notes(id: &Identification, nominal_source: &str) -> yaml::Notes {
    let mut out = yaml::Notes::default();
    out.header.push(format!(
        "Calibrated from {nominal_source} by `robot-energy identify` (docs/identification.md)."
    ));
    out.header.push(
        "Values without a comment are the nominal file's; `[identified]` marks a value fitted \
         to the logs named beside it."
            .into(),
    );
    let src = id
        .rigid
        .as_ref()
        .and_then(|r| r.params.first())
        .map_or(String::new(), |p| p.sources.clone());
    for l in id.consistency.iter().flat_map(|c| &c.links) {
        if l.adjusted {
            for f in ["mass", "com", "inertia"] {
                out.fields.insert(
                    format!("joints[{}].link.{f}", l.joint),
                    format!(
                        "[identified] physically consistent, nearest to nominal with the identified base parameters; from {src}"
                    ),
                );
            }
        }
    }
    for p in id.parameters() {
        if !p.identified {
            continue;
        }
        let path = match p.kind {
            Kind::JointViscous(j) => format!("joints[{j}].friction.viscous"),
            Kind::JointCoulomb(j) => format!("joints[{j}].friction.coulomb"),
            Kind::Rotor(j) => format!("joints[{j}].drive.motor.j"),
            Kind::MotorViscous(j) => format!("joints[{j}].drive.motor.b"),
            Kind::MotorCoulomb(j) => format!("joints[{j}].drive.motor.tau_c"),
            Kind::Auxiliary => "cabinet.auxiliary_power".into(),
            Kind::ResistanceScale => {
                for (j, joint) in id.robot.joints.iter().enumerate() {
                    if joint.drive.is_some() {
                        out.fields.insert(
                            format!("joints[{j}].drive.motor.rs"),
                            format!(
                                "[identified] nominal x {:.4} +- {:.4} (all drives); from {}",
                                p.value, p.std, p.sources
                            ),
                        );
                    }
                }
                continue;
            }
            Kind::InverterShift => {
                for (j, joint) in id.robot.joints.iter().enumerate() {
                    if joint.drive.as_ref().is_some_and(|d| d.inverter.is_some()) {
                        out.fields.insert(
                            format!("joints[{j}].drive.inverter.v_threshold"),
                            format!(
                                "[identified] shifted by {:.4} +- {:.4} V (all drives); from {}",
                                p.value, p.std, p.sources
                            ),
                        );
                    }
                }
                continue;
            }
            Kind::Base(_) => continue,
        };
        out.fields.insert(
            path,
            format!(
                "[identified] {} = {} +- {:.3e} (1 sigma), nominal {}; from {}",
                p.name,
                yaml::number(p.value),
                p.std,
                yaml::number(p.nominal),
                p.sources
            ),
        );
    }
    for n in &id.notes {
        out.header.push(format!("Note: {n}"));
    }
    out
}
