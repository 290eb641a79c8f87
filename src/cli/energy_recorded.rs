//! `robot-energy energy <robot> --trajectory log.csv`: the energy of a recorded motion, its
//! trace, and its comparison with the log's measured columns (docs/recorded-format.md).

use std::path::Path;

use serde_json::json;

use robot_energy::recorded::energy::{Comparison, RecordedEnergy};
use robot_energy::recorded::{self, RecordedMotion, RecordedOptions};

use super::energy::Args;
use super::motion_arg::Model;
use super::plot::{Curve, Panel};
use super::report::energy_text;
use super::{CliError, csv_num, num, robot_arg};

/// Runs `energy --trajectory`.
pub fn run(args: &Args, path: &Path) -> Result<(), CliError> {
    let arg = robot_arg::resolve(&args.robot)?;
    let model = Model::of(&arg);
    let m = model.get();
    let opts = args.motion.energy_options(m)?;
    let names = recorded::joint_names(m);
    let ropts = RecordedOptions {
        window: args.window,
        max_samples: args.max_samples,
    };
    let motion =
        recorded::load(path, &names, &ropts).map_err(|e| CliError::Input(e.to_string()))?;
    if !motion.log.ignored.is_empty() {
        super::note(&format!(
            "note: {}: columns not read (not a time, joint or power column of robot {}): {}",
            path.display(),
            m.name(),
            motion.log.ignored.join(", ")
        ));
    }
    let r = recorded::energy::evaluate(m, &motion, &opts)
        .map_err(|e| CliError::Input(format!("error: {e}")))?;
    for n in &r.comparison.notes {
        super::note(&format!("note: {n}"));
    }
    if let Some(dir) = &args.out {
        let mut inputs: Vec<&Path> = vec![path];
        if arg.shipped.is_none() {
            inputs.push(Path::new(&arg.source));
        }
        write_outputs(dir, &inputs, &names, &motion, &r)?;
    }
    let shown = path.display().to_string();
    if args.json {
        let mut doc = robot_energy::report::recorded_json(&r, &motion, &shown);
        doc["robot"] = json!(m.name());
        doc["model"] = json!(model.kind());
        super::print(&super::json_text(&doc))?;
    } else {
        let mut s = format!(
            "robot {} ({} model), recorded motion {} ({} samples, {} s)\n{}",
            m.name(),
            model.kind(),
            shown,
            motion.len(),
            num(motion.duration()),
            energy_text(&r.report)
        );
        s.push_str(&comparison_text(&r.comparison, &names));
        super::print(&s)?;
    }
    if r.report.feasible {
        Ok(())
    } else {
        Err(super::report::infeasible(
            r.report.duration_s,
            &r.report.violations,
            args.json,
        ))
    }
}

fn comparison_text(c: &Comparison, names: &[String]) -> String {
    let mut s = String::new();
    if c.torque.is_none() && c.current.is_none() && c.power.is_none() {
        return s;
    }
    s.push_str("\nmeasured against modelled\n");
    if let Some(p) = &c.power {
        s.push_str(&format!(
            "  power: RMSE {} W; energy measured {} J, modelled {} J (drives + auxiliary), \
             difference {} J ({}%)\n",
            num(p.rmse_w),
            num(p.measured_j),
            num(p.modelled_j),
            num(p.difference_j),
            num(100.0 * p.relative_difference)
        ));
    }
    for (what, unit, sig) in [("torque", "N m", &c.torque), ("current", "A", &c.current)] {
        if let Some(sg) = sig {
            let per: Vec<String> = sg
                .joints
                .iter()
                .map(|(j, e, _)| format!("{} {}", names[*j], num(*e)))
                .collect();
            s.push_str(&format!(
                "  {what}: RMSE {} {unit} (per joint: {})\n",
                num(sg.rmse),
                per.join(", ")
            ));
        }
    }
    s
}

fn write_outputs(
    dir: &Path,
    inputs: &[&Path],
    names: &[String],
    motion: &RecordedMotion,
    r: &RecordedEnergy,
) -> Result<(), CliError> {
    let mut out = super::output_dir(dir, inputs)?;
    let log = &motion.log;
    let n = names.len();
    let mut header = vec![
        "t".to_string(),
        "power_w".into(),
        "grid_w".into(),
        "link_w".into(),
    ];
    for nm in names {
        for p in ["q", "qd", "qdd", "tau", "iq", "drive_power_w"] {
            header.push(format!("{p}_{nm}"));
        }
    }
    if log.power_w.is_some() {
        header.push("measured_power_w".into());
    }
    for (j, nm) in names.iter().enumerate() {
        if log.tau[j].is_some() {
            header.push(format!("measured_tau_{nm}"));
        }
        if log.iq[j].is_some() {
            header.push(format!("measured_iq_{nm}"));
        }
    }
    let mut csv = header.join(",");
    csv.push('\n');
    for (k, p) in r.trace.iter().enumerate() {
        let mut row = vec![
            csv_num(p.t),
            csv_num(p.total_w),
            csv_num(p.grid_w),
            csv_num(p.link_w),
        ];
        for j in 0..n {
            let d = &p.drives[j];
            row.extend([
                csv_num(log.q[j][k]),
                csv_num(motion.qd[j][k]),
                csv_num(motion.qdd[j][k]),
                csv_num(d.tau + d.tau_f),
                csv_num(d.i_q),
                csv_num(d.power_w),
            ]);
        }
        if let Some(pw) = &log.power_w {
            row.push(csv_num(pw[k]));
        }
        for j in 0..n {
            if let Some(v) = &log.tau[j] {
                row.push(csv_num(v[k]));
            }
            if let Some(v) = &log.iq[j] {
                row.push(csv_num(v[k]));
            }
        }
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    super::stage(&mut out, "trace.csv", csv.as_bytes())?;
    let t: Vec<f64> = r.trace.iter().map(|p| p.t).collect();
    let series = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        t.iter().enumerate().map(|(k, &x)| (x, f(k))).collect()
    };
    let mut curves = Vec::new();
    if let Some(pw) = &log.power_w {
        curves.push(Curve::line("measured", series(&|k| pw[k])));
    } else {
        curves.push(Curve::line("model: drives", series(&|k| r.trace[k].grid_w)));
    }
    curves.push(Curve::line(
        "model: drives + auxiliary",
        series(&|k| r.trace[k].total_w),
    ));
    super::plot::chart(
        &mut out,
        "power",
        "Electrical power along the recorded motion",
        "t [s]",
        "power [W]",
        curves,
    )?;
    for (stem, title, unit, measured) in [
        (
            "torque",
            "Joint torque: measured and modelled",
            "torque [N m]",
            &log.tau,
        ),
        (
            "current",
            "q-axis current: measured and modelled",
            "i_q [A]",
            &log.iq,
        ),
    ] {
        if measured.iter().all(Option::is_none) {
            continue;
        }
        let panels: Vec<Panel> = (0..n)
            .filter_map(|j| {
                let m = measured[j].as_ref()?;
                let model_curve = series(&|k| {
                    let d = &r.trace[k].drives[j];
                    if stem == "torque" {
                        d.tau + d.tau_f
                    } else {
                        d.i_q
                    }
                });
                Some(Panel {
                    title: names[j].clone(),
                    y_label: unit.to_owned(),
                    // The measured (noisy) trace first, the model drawn over it.
                    curves: vec![
                        Curve::line("measured", series(&|k| m[k])),
                        Curve::line("model", model_curve),
                    ],
                    zero_line: true,
                })
            })
            .collect();
        super::plot::panels(&mut out, stem, title, "t [s]", &panels)?;
    }
    super::commit(out)
}
