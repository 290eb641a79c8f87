//! The JSON documents of the command line (schema: docs/cli-json.md), built once here so
//! that the CLI and the Python bindings print the same keys from the same code.
//!
//! Each function turns one library result into a `serde_json::Value`; the callers add their
//! own tags (robot, model, profile, files).

use serde_json::{Value, json};

use crate::energy::EnergyReport;
use crate::program::cell::{CellReport, MoveReport};
use crate::program::study::Study;
use crate::program::{Certificate, Program};
use crate::recorded::RecordedMotion;
use crate::recorded::energy::{Comparison, RecordedEnergy, SignalComparison};
use crate::simulate::SimResult;
use crate::sweep::{Optimum, SweepPoint};

/// The energy fields of a report, in joules (plus duration, speeds, feasibility).
pub fn energy_json(r: &EnergyReport) -> Value {
    json!({
        "duration_s": r.duration_s,
        "regen": r.regen.label(),
        "dc_link": dc_link_name(r.dc_link),
        "energy_j": r.energy_j,
        "copper_j": r.copper_j,
        "friction_j": r.friction_j,
        "gear_j": r.gear_j,
        "joint_friction_j": r.joint_friction_j,
        "inverter_j": r.inverter_j,
        "supply_j": r.supply_j,
        "chopper_j": r.chopper_j,
        "mechanical_j": r.mechanical_j,
        "regenerated_j": r.regenerated_j,
        "recovered_j": r.recovered_j,
        "auxiliary_j": r.auxiliary_j,
        "total_j": r.total_j,
        "error_estimate_j": r.error_estimate_j,
        "tcp_speed_max_mps": r.tcp_speed_max_mps,
        "tcp_speed_mean_mps": r.tcp_speed_mean_mps,
        "feasible": r.feasible,
        "reason": r.reason(),
        "violations": r.violations.iter().map(|v| json!({
            "joint": v.joint + 1, "kind": v.kind.name(), "needed": v.needed, "limit": v.limit,
        })).collect::<Vec<_>>(),
        "drives": r.drives.iter().map(|d| json!({
            "joint": d.joint + 1,
            "driven": d.driven,
            "energy_j": d.energy_j,
            "copper_j": d.copper_j,
            "friction_j": d.friction_j,
            "gear_j": d.gear_j,
            "joint_friction_j": d.joint_friction_j,
            "inverter_j": d.inverter_j,
            "mechanical_j": d.mechanical_j,
            "peak_current_a": d.peak_current_a,
            "peak_voltage_v": d.peak_voltage_v,
            "peak_torque_nm": d.peak_torque_nm,
            "peak_motor_speed_radps": d.peak_motor_speed,
            "peak_joint_speed_radps": d.peak_joint_speed,
        })).collect::<Vec<_>>(),
    })
}

/// `shared` or `per_drive`, as the robot format spells them.
pub fn dc_link_name(d: crate::DcLink) -> &'static str {
    match d {
        crate::DcLink::Shared => "shared",
        crate::DcLink::PerDrive => "per_drive",
    }
}

/// A sweep point: the report's fields, or `null` energies when no trajectory exists.
pub fn point_json(p: &SweepPoint) -> Value {
    point_document(p.duration_s, p.report.as_ref(), p.feasible, &p.reason)
}

/// [`point_json`] from the parts of a point, for callers that keep their own point type.
pub fn point_document(
    duration_s: f64,
    report: Option<&EnergyReport>,
    feasible: bool,
    reason: &str,
) -> Value {
    match report {
        Some(r) => {
            let mut v = energy_json(r);
            v["feasible"] = json!(feasible);
            v["reason"] = json!(reason);
            v
        }
        None => json!({
            "duration_s": duration_s,
            "energy_j": null, "copper_j": null, "friction_j": null, "gear_j": null,
            "joint_friction_j": null, "inverter_j": null, "supply_j": null, "chopper_j": null,
            "mechanical_j": null, "regenerated_j": null, "recovered_j": null,
            "auxiliary_j": null, "total_j": null, "error_estimate_j": null,
            "tcp_speed_max_mps": null, "tcp_speed_mean_mps": null,
            "feasible": false, "reason": reason, "violations": [], "drives": [],
        }),
    }
}

/// The optimum.
pub fn optimum_json(o: &Optimum) -> Value {
    let mut v = energy_json(&o.report);
    v["objective"] = json!(o.objective.field());
    v["accel_fraction"] = json!(o.accel_fraction);
    v["min_feasible_duration_s"] = json!(o.min_feasible_duration_s);
    v["interval"] = json!(o.interval);
    v["evaluations"] = json!(o.evaluations);
    v
}

/// The `simulation` object of `simulate --json`: the simulation's own quantities and its
/// difference from the algebraic evaluator's `algebraic_j` for the same motion.
pub fn simulation_json(r: &SimResult, algebraic_j: f64, files: &[String]) -> Value {
    let diff = r.energy.energy_j - algebraic_j;
    // No wall time here: the same command must give the same bytes (the text output has it).
    let mut v = json!({
        "step_s": r.step_s,
        "steps": r.steps,
        "net_j": r.energy.net_j,
        "magnetic_j": r.energy.magnetic_j,
        "rotor_j": r.energy.rotor_j,
        "max_tracking_error_rad": r.max_tracking_error,
        "algebraic_energy_j": algebraic_j,
        "difference_j": diff,
        "difference_pct": relative_difference_pct(diff, algebraic_j),
        "drives": r.drives.iter().enumerate().map(|(j, d)| json!({
            "joint": j + 1,
            "max_tracking_error_rad": d.max_tracking_error,
            "max_voltage_demand_v": d.max_voltage_demand,
            "max_current_a": d.max_current,
            "max_current_demand_a": d.max_current_demand,
            "max_motor_speed_radps": d.max_speed,
            "voltage_limit_hit": d.voltage_limit_hit,
            "current_limit_hit": d.current_limit_hit,
            "speed_limit_hit": d.speed_limit_hit,
        })).collect::<Vec<_>>(),
        "gains": r.gains,
        "files": files,
    });
    // Only the paper structure has these quantities; the key is absent otherwise (no `null`).
    if let Some(p) = &r.paper {
        v["paper"] = json!(p);
    }
    // Absent only when the evaluator could not run on the simulated motion.
    if let Some(c) = &r.comparison {
        v["comparison"] = json!(c);
    }
    v
}

/// `100 diff / |reference|`, or 0 when the reference is 0.
pub fn relative_difference_pct(diff: f64, reference: f64) -> f64 {
    if reference != 0.0 {
        100.0 * diff / reference.abs()
    } else {
        0.0
    }
}

/// The document of `robot-energy program --json` (docs/cli-json.md).
pub fn program_json(p: &Program, study: &Study) -> Value {
    let mut optimized = Value::Null;
    if let Some(o) = &study.optimized {
        optimized = cell_report_json(&o.report);
        optimized["certificate"] = certificate_json(&o.certificate);
    }
    let (saving_j, saving_percent) = match study.saving() {
        Some((a, b)) => (json!(a), json!(b)),
        None => (Value::Null, Value::Null),
    };
    json!({
        "program": p.file,
        "cycle_time_s": p.cycle_time,
        "min_cycle_time_s": study.fastest_cycle,
        "regen": p.regen.label(),
        "robots": p.robots.iter().zip(&study.kinds).map(|(r, k)| json!({
            "name": r.name,
            "robot": r.robot.name,
            "model": k,
            "auxiliary_power_w": r.robot.cabinet.auxiliary_power,
        })).collect::<Vec<_>>(),
        "fastest": cell_report_json(&study.fastest),
        "optimized": optimized,
        "saving_j": saving_j,
        "saving_percent": saving_percent,
        "pareto": study.pareto.iter().map(|q| json!({
            "cycle_time_s": q.cycle_time_s,
            "energy_j": q.energy_j,
            "total_j": q.total_j,
        })).collect::<Vec<_>>(),
    })
}

fn moves_json(ms: &[MoveReport]) -> Value {
    Value::Array(
        ms.iter()
            .map(|m| {
                json!({
                    "robot": m.robot,
                    "index": m.index,
                    "kind": if m.dwell { "dwell" } else { "move" },
                    "start_s": m.start_s,
                    "duration_s": m.duration_s,
                    "accel_fraction": m.accel_fraction,
                    "energy_j": m.energy_j,
                    "min_duration_s": m.min_duration_s,
                    "fixed": m.fixed,
                })
            })
            .collect(),
    )
}

/// One timing of a cell: its energy, moves and waits.
pub fn cell_report_json(r: &CellReport) -> Value {
    json!({
        "cycle_time_s": r.cycle_time_s,
        "energy_j": r.energy_j,
        "auxiliary_j": r.auxiliary_j,
        "total_j": r.total_j,
        "moves": moves_json(&r.moves),
        "waits": r.waits.iter().map(|w| json!({
            "robot": w.robot,
            "after": w.after,
            "start_s": w.start_s,
            "duration_s": w.duration_s,
            "energy_j": w.energy_j,
        })).collect::<Vec<_>>(),
    })
}

fn certificate_json(c: &Certificate) -> Value {
    json!({
        "lower_bound_j": c.lower_bound_j,
        "upper_bound_j": c.upper_bound_j,
        "gap_j": c.gap_j,
        "relative_gap": c.relative_gap,
        "lp_primal_residual": c.lp_primal_residual,
        "lp_dual_residual": c.lp_dual_residual,
        "lp_duality_gap_j": c.lp_duality_gap_j,
        "rounds": c.rounds,
        "cuts": c.cuts,
        "nonconvex_moves": c.nonconvex_moves,
    })
}

/// The document of `energy --trajectory FILE --json` without the robot and model tags: the
/// energy report of the recorded motion `r` read from `file`, how the log was read, and the
/// comparison with its measured columns.
pub fn recorded_json(r: &RecordedEnergy, motion: &RecordedMotion, file: &str) -> Value {
    let mut doc = energy_json(&r.report);
    doc["profile"] = json!("recorded");
    doc["trajectory"] = json!({
        "file": file,
        "samples": motion.len(),
        "window": motion.window,
        "integration": "trapezoid",
        "qd_source": motion.qd_source.iter().map(|d| d.name()).collect::<Vec<_>>(),
        "qdd_source": motion.qdd_source.iter().map(|d| d.name()).collect::<Vec<_>>(),
        "ignored_columns": motion.log.ignored,
    });
    doc["comparison"] = comparison_json(&r.comparison);
    doc
}

fn signal_json(s: &Option<SignalComparison>, unit: &str) -> Value {
    match s {
        None => Value::Null,
        Some(s) => json!({
            format!("rmse_{unit}"): s.rmse,
            "joints": s.joints.iter().map(|(j, e, rms)| json!({
                "joint": j + 1,
                format!("rmse_{unit}"): e,
                format!("measured_rms_{unit}"): rms,
            })).collect::<Vec<_>>(),
        }),
    }
}

/// The `comparison` object: the log's measured columns against the model.
pub fn comparison_json(c: &Comparison) -> Value {
    json!({
        "torque": signal_json(&c.torque, "nm"),
        "current": signal_json(&c.current, "a"),
        "power": c.power.as_ref().map(|p| json!({
            "rmse_w": p.rmse_w,
            "measured_j": p.measured_j,
            "modelled_j": p.modelled_j,
            "difference_j": p.difference_j,
            "relative_difference": p.relative_difference,
        })),
        "notes": c.notes,
    })
}

/// The `kind` of an identified parameter in the `identify` document.
fn parameter_kind(k: crate::identify::Kind) -> &'static str {
    use crate::identify::Kind;
    match k {
        Kind::Base(_) => "base_inertial",
        Kind::JointViscous(_) => "joint_viscous",
        Kind::JointCoulomb(_) => "joint_coulomb",
        Kind::Rotor(_) => "rotor_inertia",
        Kind::MotorViscous(_) => "motor_viscous",
        Kind::MotorCoulomb(_) => "motor_coulomb",
        Kind::Auxiliary => "auxiliary_power",
        Kind::ResistanceScale => "resistance_scale",
        Kind::InverterShift => "inverter_threshold_shift",
    }
}

fn parameter_json(p: &crate::identify::Parameter) -> Value {
    use crate::identify::Kind;
    let joint = match p.kind {
        Kind::JointViscous(j)
        | Kind::JointCoulomb(j)
        | Kind::Rotor(j)
        | Kind::MotorViscous(j)
        | Kind::MotorCoulomb(j) => json!(j + 1),
        _ => Value::Null,
    };
    json!({
        "name": p.name,
        "kind": parameter_kind(p.kind),
        "joint": joint,
        "nominal": p.nominal,
        "value": p.value,
        "std": p.std,
        "identified": p.identified,
        "sources": if p.sources.is_empty() { Vec::new() } else {
            p.sources.split(", ").map(str::to_owned).collect::<Vec<_>>()
        },
        "regrouping": p.regrouping,
    })
}

/// A log's residuals in the `identify` document.
fn residuals_json(c: &Comparison) -> Value {
    json!({
        "torque_rmse_nm": c.torque.as_ref().map(|s| s.rmse),
        "current_rmse_a": c.current.as_ref().map(|s| s.rmse),
        "power_rmse_w": c.power.as_ref().map(|p| p.rmse_w),
        "power_energy_difference_j": c.power.as_ref().map(|p| p.difference_j),
    })
}

/// The `identify --json` document of `id`: the parameters, the fits, the physical
/// consistency step and each log's residuals; the caller adds `robot`, `nominal` and `out`.
pub fn identification_json(id: &crate::identify::Identification) -> Value {
    let rigid = id.rigid.as_ref().map(|r| {
        json!({
            "rows": r.rows,
            "iterations": r.iterations,
            "condition_number": r.condition,
            "signals": r.signals.iter().enumerate().map(|(g, s)| json!({
                "kind": if s.current { "iq" } else { "tau" },
                "joint": s.joint + 1,
                "rmse": r.rmse[g],
                "weight": r.weights[g],
            })).collect::<Vec<_>>(),
        })
    });
    let power = id.power.as_ref().map(|p| {
        json!({
            "rows": p.rows,
            "iterations": p.iterations,
            "condition_number": p.condition,
            "rmse_w": p.rmse_w,
        })
    });
    json!({
        "parameters": id.parameters().into_iter().map(parameter_json).collect::<Vec<_>>(),
        "rigid": rigid,
        "power": power,
        "consistency": id.consistency.as_ref().map(|c| json!({
            "method": "physical parametrisation (log mass, centre of mass, Cholesky factor of the second moment), Levenberg-Marquardt",
            "rms_misfit_sigma": c.rms_sigma,
            "worst_misfit_sigma": c.worst_sigma.0,
            "iterations": c.iterations,
            "links": c.links.iter().map(|l| json!({
                "joint": l.joint + 1,
                "adjusted": l.adjusted,
                "mass": l.link.mass,
                "com": l.link.com,
            })).collect::<Vec<_>>(),
        })),
        "logs": id.checks.iter().map(|c| json!({
            "file": c.file,
            "held_out": c.held_out,
            "nominal": residuals_json(&c.nominal),
            "calibrated": residuals_json(&c.calibrated),
        })).collect::<Vec<_>>(),
        "notes": id.notes,
    })
}

/// The `excite --json` document of `e` (made with `harmonics` harmonics, for the joints
/// `names`); the caller adds `robot` and `out`. `start` is the pose at `t = 0`, rad; `drives`
/// each drive's peaks along the motion with its limits.
pub fn excitation_json(
    e: &crate::identify::excite::Excitation,
    harmonics: usize,
    names: &[String],
) -> Value {
    let n = e.q0.len();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    e.eval(0.0, &mut q, &mut qd, &mut qdd);
    json!({
        "period_s": e.period,
        "harmonics": harmonics,
        "base_parameters": e.base_parameters,
        "initial_condition_number": e.initial_condition,
        "condition_number": e.condition,
        "evaluations": e.evaluations,
        "start": q,
        "q0": e.q0,
        "a": e.a,
        "b": e.b,
        "drives": e.peaks.iter().enumerate().map(|(j, p)| json!({
            "joint": j + 1,
            "name": names.get(j),
            "joint_speed": p.joint_speed,
            "joint_speed_max": p.joint_speed_max,
            "motor_speed_rad_s": p.motor_speed,
            "motor_speed_max_rad_s": p.motor_speed_max,
            "motor_torque_nm": p.motor_torque,
            "current_a": p.current,
            "i_max_a": p.current_max,
            "voltage_v": p.voltage,
            "u_max_v": p.voltage_max,
        })).collect::<Vec<_>>(),
    })
}
