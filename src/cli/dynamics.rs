//! `robot-energy dynamics <robot> --q .. [--qd ..] [--qdd ..]`: the model at one state.

use robot_energy::drive::DriveConsts;
use robot_energy::finite::first_bad;
use serde_json::{Value, json};

use super::motion_arg::{Model, joint_values, joint_vector, payload};
use super::robot_arg::{self, UrdfArgs};
use super::{CliError, num, table};

/// The model at one state: B, C, g, tau (Eq. 6), and per drive tau_e, i_q, u_q, power
///
/// The rigid-body terms are the arm's alone (no rotor inertia or friction); the drive columns
/// add them on the motor side (Eq. 9) with i_d = 0.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A shipped robot's name (e.g. `kr5_arc`, generated code) or the path to a YAML robot
    /// description (numeric reference model).
    pub robot: String,
    /// Joint values: a named pose, or one angle per joint (rad, or with a `deg` suffix),
    /// comma separated. Not checked against the joint limits: the model is defined at every
    /// angle, and the limits are the motion commands' concern.
    #[arg(long, allow_hyphen_values = true)]
    pub q: String,
    /// Joint speeds, rad/s (`deg` suffix for deg/s); default zero.
    #[arg(long, allow_hyphen_values = true)]
    pub qd: Option<String>,
    /// Joint accelerations, rad/s^2 (`deg` suffix for deg/s^2); default zero.
    #[arg(long, allow_hyphen_values = true)]
    pub qdd: Option<String>,
    /// Payload mass, kg; default: the description's payload.
    #[arg(long, allow_hyphen_values = true)]
    pub payload_mass: Option<f64>,
    /// Also give the partial derivatives of tau with respect to q and qd (d tau / d qdd is
    /// the mass matrix), exact, from the expressions robot! generates.
    #[arg(long)]
    pub derivatives: bool,
    /// Print JSON (keys: see docs/cli-json.md).
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub urdf: UrdfArgs,
}

fn rows(m: &[f64], n: usize) -> Vec<Vec<f64>> {
    m.chunks(n).map(|r| r.to_vec()).collect()
}

/// The JSON document of the command.
pub fn document(args: &Args) -> Result<(Value, String), CliError> {
    let arg = robot_arg::resolve_with(&args.robot, &args.urdf)?;
    let model = Model::of(&arg);
    let m = model.get();
    let n = m.dof();
    let q = joint_values(&arg.robot, &args.q, "--q")?;
    let qd = joint_vector(&arg.robot, args.qd.as_deref(), "--qd")?;
    let qdd = joint_vector(&arg.robot, args.qdd.as_deref(), "--qdd")?;
    let p = payload(m, args.payload_mass)?;
    let fail = |e: robot_energy::DimensionError| CliError::Failed(format!("error: {e}"));
    let (mut b, mut c, mut g, mut tau) = (
        vec![0.0; n * n],
        vec![0.0; n * n],
        vec![0.0; n],
        vec![0.0; n],
    );
    m.mass_matrix(&q, &p, &mut b).map_err(fail)?;
    m.coriolis_matrix(&q, &qd, &p, &mut c).map_err(fail)?;
    m.gravity(&q, &p, &mut g).map_err(fail)?;
    m.inverse_dynamics(&q, &qd, &qdd, &p, &mut tau)
        .map_err(fail)?;
    // Each input is finite, but together they can overflow: name the one responsible.
    let largest = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let overflow = |what: &str, cause: String| {
        CliError::Input(format!(
            "error: {what} is not a finite number: {cause} (too large for floating point)"
        ))
    };
    if first_bad(&b).is_some() || first_bad(&g).is_some() {
        return Err(overflow(
            "the mass matrix or gravity vector",
            format!(
                "the robot's link masses and inertias or --payload-mass ({} kg)",
                num(p.mass)
            ),
        ));
    }
    if first_bad(&c).is_some() {
        return Err(overflow(
            "the Coriolis matrix C(q, qd)",
            format!("--qd (largest |qd| {} rad/s)", num(largest(&qd))),
        ));
    }
    if first_bad(&tau).is_some() {
        return Err(overflow(
            "the joint torque tau",
            format!(
                "--qdd (largest |qdd| {} rad/s^2) or --qd (largest |qd| {} rad/s)",
                num(largest(&qdd)),
                num(largest(&qd))
            ),
        ));
    }
    let derivatives = if args.derivatives {
        let (mut t, mut dq, mut dqd) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * n]);
        m.inverse_dynamics_derivatives(&q, &qd, &qdd, &p, &mut t, &mut dq, &mut dqd)
            .map_err(|e| CliError::Failed(format!("error: {e}")))?;
        if first_bad(&dq).is_some() || first_bad(&dqd).is_some() {
            return Err(overflow(
                "d tau / d q or d tau / d qd",
                format!(
                    "--qdd (largest |qdd| {} rad/s^2) or --qd (largest |qd| {} rad/s)",
                    num(largest(&qdd)),
                    num(largest(&qd))
                ),
            ));
        }
        Some((dq, dqd))
    } else {
        None
    };
    let mut drives = Vec::new();
    let mut text_rows = Vec::new();
    let mut total = 0.0;
    for j in 0..n {
        let dc = DriveConsts::new(m.drive(j).as_ref());
        let d = dc.point(tau[j], qd[j], qdd[j]);
        let values = [
            d.w_m, d.tau_load, d.tau_e, d.i_q, d.u_d, d.u_q, d.power_w, d.copper_w, d.tau,
        ];
        if first_bad(&values).is_some()
            || !(total + d.power_w).is_finite()
            || !d.voltage().is_finite()
        {
            return Err(overflow(
                &format!("joint {}'s drive (current, voltage or power)", j + 1),
                format!(
                    "--qd {} rad/s and --qdd {} rad/s^2 of that joint, with its gear ratio and \
                     motor constants",
                    num(qd[j]),
                    num(qdd[j])
                ),
            ));
        }
        total += d.power_w;
        let name = m.joint_name(j).unwrap_or("").to_string();
        drives.push(if dc.driven {
            json!({"joint": j + 1, "name": name, "driven": true, "w_m": d.w_m, "tau_load": d.tau_load,
                   "tau_e": d.tau_e, "i_q": d.i_q, "u_d": d.u_d, "u_q": d.u_q,
                   "voltage": d.voltage(), "power_w": d.power_w, "copper_w": d.copper_w})
        } else {
            json!({"joint": j + 1, "name": name, "driven": false, "w_m": d.w_m, "tau_load": d.tau,
                   "tau_e": d.tau, "i_q": null, "u_d": null, "u_q": null, "voltage": null,
                   "power_w": d.power_w, "copper_w": 0.0})
        });
        text_rows.push(vec![
            format!("{}", j + 1),
            name,
            num(tau[j]),
            if dc.driven { num(d.tau_e) } else { "-".into() },
            if dc.driven { num(d.i_q) } else { "-".into() },
            if dc.driven { num(d.u_q) } else { "-".into() },
            num(d.power_w),
        ]);
    }
    let mut doc = json!({
        "robot": m.name(),
        "model": model.kind(),
        "q": q, "qd": qd, "qdd": qdd,
        "payload_mass_kg": p.mass,
        "mass_matrix": rows(&b, n),
        "coriolis_matrix": rows(&c, n),
        "gravity": g,
        "tau": tau,
        "drives": drives,
        "power_w": total,
    });
    if let Some((dq, dqd)) = &derivatives {
        doc["dtau_dq"] = json!(rows(dq, n));
        doc["dtau_dqd"] = json!(rows(dqd, n));
    }
    let mut text = format!(
        "robot {} ({} model), payload {} kg\n",
        m.name(),
        model.kind(),
        num(p.mass)
    );
    let mat = |title: &str, x: &[f64], out: &mut String| {
        out.push_str(&format!("\n{title}\n"));
        for r in x.chunks(n) {
            out.push_str("  ");
            out.push_str(
                &r.iter()
                    .map(|v| format!("{:>12}", num(*v)))
                    .collect::<Vec<_>>()
                    .join(""),
            );
            out.push('\n');
        }
    };
    mat("mass matrix B(q) [kg m^2]", &b, &mut text);
    mat("Coriolis matrix C(q, qd) [kg m^2/s]", &c, &mut text);
    if let Some((dq, dqd)) = &derivatives {
        mat("d tau / d q [N m/rad] (row i: tau_i)", dq, &mut text);
        mat("d tau / d qd [N m s/rad]", dqd, &mut text);
    }
    text.push_str("\njoint torques (arm alone, Eq. 6) and drives\n");
    text.push_str(&table(
        &[
            "joint",
            "name",
            "tau [N m]",
            "tau_e [N m]",
            "i_q [A]",
            "u_q [V]",
            "power [W]",
        ],
        &text_rows,
    ));
    text.push_str(&format!(
        "  gravity g(q) [N m]: {}\n  total input power: {} W\n",
        g.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", "),
        num(total)
    ));
    Ok((doc, text))
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    let (doc, text) = document(&args)?;
    if args.json {
        super::print(&super::json_text(&doc))
    } else {
        super::print(&text)
    }
}
