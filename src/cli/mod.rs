//! The subcommands, one module each, and what they share: robot argument resolution, error
//! reporting with exit codes, table formatting, output that survives a closed pipe.

pub mod dynamics;
pub mod energy;
pub mod energy_recorded;
pub mod excite;
pub mod fk;
pub mod identify;
pub mod inspect;
pub mod mass_properties;
pub mod motion_arg;
pub mod ops;
pub mod plot;
pub mod program;
pub mod report;
pub mod robot_arg;
pub mod session;
pub mod sim_args;
pub mod simulate;
pub mod sweep;

use std::io::Write as _;
use std::process::ExitCode;

/// Why a command failed; decides the exit code.
#[derive(Debug)]
pub enum CliError {
    /// The user's input is wrong (a bad robot description, an unknown robot name, a value out
    /// of range): exit code 2. The text is printed as is.
    Input(String),
    /// The command could not do its job for another reason (e.g. writing a file failed):
    /// exit code 1.
    Failed(String),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Failed(_) => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Input(m) | CliError::Failed(m) => f.write_str(m),
        }
    }
}

impl From<robot_spec::SpecErrors> for CliError {
    fn from(e: robot_spec::SpecErrors) -> Self {
        CliError::Input(e.to_string())
    }
}

/// Prints the error, if any, and turns the outcome into the exit code.
pub fn finish(result: Result<(), CliError>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // If stderr is gone there is nobody left to tell. Messages quote file names and
            // joint names: their control characters are shown as escapes.
            let _ = writeln!(
                std::io::stderr().lock(),
                "{}",
                robot_energy::text::escape_lines(&e.to_string())
            );
            ExitCode::from(e.exit_code())
        }
    }
}

/// The error clap reports for a bad command line, as the rest of the program reports bad
/// input: one line naming the option and the value, and a help line with the valid values
/// (exit code 2). Other outcomes of parsing (`--help`, `--version`, an unknown option, a
/// missing argument) are left as clap renders them.
pub fn argument_error(e: clap::Error) -> Result<CliError, clap::Error> {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    let text = |k: ContextKind| match e.get(k) {
        Some(ContextValue::String(s)) => Some(s.clone()),
        _ => None,
    };
    let list = |k: ContextKind| match e.get(k) {
        Some(ContextValue::Strings(v)) if !v.is_empty() => Some(v.join(", ")),
        Some(ContextValue::String(s)) => Some(s.clone()),
        _ => None,
    };
    // `--profile <PROFILE>` -> `--profile`.
    let option =
        text(ContextKind::InvalidArg).map(|a| a.split(' ').next().unwrap_or("").to_owned());
    let (Some(option), Some(value)) = (option, text(ContextKind::InvalidValue)) else {
        return Err(e);
    };
    match e.kind() {
        ErrorKind::InvalidValue => {
            let mut help = String::new();
            if let Some(s) = list(ContextKind::SuggestedValue) {
                help.push_str(&format!("did you mean `{s}`? "));
            }
            if let Some(v) = list(ContextKind::ValidValue) {
                help.push_str(&format!("valid values: {v}"));
            }
            let help = if help.is_empty() {
                String::new()
            } else {
                format!("\n  = help: {}", help.trim_end())
            };
            Ok(CliError::Input(format!(
                "error: {option}: `{}` is not a valid value{help}",
                value.escape_debug()
            )))
        }
        ErrorKind::ValueValidation => {
            let why = std::error::Error::source(&e)
                .map(|s| s.to_string())
                .unwrap_or_else(|| format!("`{}` is not a valid value", value.escape_debug()));
            Ok(CliError::Input(format!("error: {option}: {why}")))
        }
        _ => Err(e),
    }
}

/// Writes `text` to standard output. A closed pipe (`robot-energy inspect kr5_arc | head`) is
/// not an error: the reader has what it wanted.
pub fn print(text: &str) -> Result<(), CliError> {
    // Joint and robot names come from the user's file: no control character of theirs
    // reaches the terminal raw (JSON output has them escaped already).
    let text = robot_energy::text::escape_lines(text);
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::Failed(format!(
            "error: cannot write the output: {e}"
        ))),
    }
}

/// A note on stderr (a warning, the files an output replaced); a closed stderr is ignored.
pub fn note(text: &str) {
    let _ = writeln!(
        std::io::stderr().lock(),
        "{}",
        robot_energy::text::escape_lines(text)
    );
}

/// An output error as a command error: a refused output (onto an input file, a directory)
/// is bad input, exit code 2; a failing write is exit code 1.
pub fn output_error(
    kind: robot_energy::output::OutputErrorKind,
    e: robot_energy::output::OutputError,
) -> CliError {
    match kind {
        robot_energy::output::OutputErrorKind::Refused => CliError::Input(e.to_string()),
        robot_energy::output::OutputErrorKind::Io => CliError::Failed(e.to_string()),
    }
}

/// Stages file `name` of `out` with `bytes`, mapping the error.
pub fn stage(
    out: &mut robot_energy::output::OutputSet,
    name: &str,
    bytes: &[u8],
) -> Result<(), CliError> {
    out.write(name, bytes)
        .map_err(|e| output_error(out.error_kind(), e))
}

/// Puts the staged files of `out` in place and names on stderr those that replaced files
/// of an earlier run.
pub fn commit(out: robot_energy::output::OutputSet) -> Result<(), CliError> {
    let written = out.commit().map_err(|e| CliError::Failed(e.to_string()))?;
    if let Some(n) = robot_energy::output::replaced_note(&written) {
        note(&n);
    }
    Ok(())
}

/// An output set for directory `dir` that refuses to write over the robot description
/// `source` (when it is a file).
pub fn output_dir(
    dir: &std::path::Path,
    inputs: &[&std::path::Path],
) -> Result<robot_energy::output::OutputSet, CliError> {
    let mut out = robot_energy::output::OutputSet::in_dir(dir)
        .map_err(|e| CliError::Failed(e.to_string()))?;
    for i in inputs {
        out.protect(i);
    }
    Ok(out)
}

/// A number for humans: six significant digits, no trailing zeros (`0.18`, `-1.5708`,
/// `3e-05`).
pub fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let exp = x.abs().log10().floor() as i32;
    let s = if (-4..6).contains(&exp) {
        format!("{:.*}", (5 - exp).max(0) as usize, x)
    } else {
        let s = format!("{x:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        return format!("{m}e{e}");
    };
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// A vector as `[x, y, z]` with [`num`] entries.
pub fn vec_str(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", ")
    )
}

/// A number for a CSV cell: the shortest form that reads back exactly (`0.1`, `1200`, and
/// `1.5e-7` for magnitudes that would need many zeros), `0` for negative zero.
pub fn csv_num(x: f64) -> String {
    if x == 0.0 {
        "0".to_owned()
    } else if x.is_finite() && (x.abs() < 1e-5 || x.abs() >= 1e16) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A number with `decimals` decimals for a table, without a sign when it rounds to zero
/// (`-0.0` is `0.0`).
pub fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        _ => s,
    }
}

/// A JSON document as pretty-printed text with a final newline; negative zeros are written
/// as `0.0`.
pub fn json_text(doc: &serde_json::Value) -> String {
    fn positive_zeros(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Number(n) => {
                if n.as_f64() == Some(0.0) && n.as_f64().is_some_and(f64::is_sign_negative) {
                    *v = serde_json::json!(0.0);
                }
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(positive_zeros),
            serde_json::Value::Object(o) => o.values_mut().for_each(positive_zeros),
            _ => {}
        }
    }
    let mut doc = doc.clone();
    positive_zeros(&mut doc);
    format!(
        "{}\n",
        serde_json::to_string_pretty(&doc).expect("a JSON value serialises")
    )
}

/// A plain-text table: a header row, a rule under it, then rows; columns separated by ` | `
/// and padded to their widest cell, numbers right-aligned, each line indented by two spaces.
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let ncols = rows
        .iter()
        .map(Vec::len)
        .chain(std::iter::once(header.len()))
        .max()
        .unwrap_or(0);
    let cell = |row: &[String], i: usize| row.get(i).map_or("", String::as_str).to_owned();
    let mut widths = vec![0; ncols];
    for (i, w) in widths.iter_mut().enumerate() {
        *w = header.get(i).map_or(0, |h| h.chars().count());
        for row in rows {
            *w = (*w).max(cell(row, i).chars().count());
        }
    }
    // A column of numbers (or `-` for none) reads best right-aligned.
    let numeric: Vec<bool> = (0..ncols)
        .map(|i| {
            rows.iter().any(|r| !cell(r, i).is_empty())
                && rows.iter().all(|r| {
                    let c = cell(r, i);
                    c.is_empty() || c == "-" || c.parse::<f64>().is_ok()
                })
        })
        .collect();
    let line = |cells: Vec<String>| {
        let mut parts = Vec::with_capacity(ncols);
        for (i, c) in cells.iter().enumerate() {
            let pad = widths[i].saturating_sub(c.chars().count());
            parts.push(if numeric[i] {
                format!("{}{c}", " ".repeat(pad))
            } else {
                format!("{c}{}", " ".repeat(pad))
            });
        }
        let mut s = format!("  {}", parts.join(" | ")).trim_end().to_owned();
        s.push('\n');
        s
    };
    let head: Vec<String> = (0..ncols)
        .map(|i| header.get(i).map_or(String::new(), |h| (*h).to_owned()))
        .collect();
    let mut out = line(head);
    out.push_str(&format!(
        "  {}\n",
        widths
            .iter()
            .map(|w| "-".repeat(*w))
            .collect::<Vec<_>>()
            .join("-+-")
    ));
    for row in rows {
        out.push_str(&line((0..ncols).map(|i| cell(row, i)).collect()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact_enough() {
        assert_eq!(num(0.18), "0.18");
        assert_eq!(num(1.5707963267948966), "1.5708");
        assert_eq!(num(-9.81), "-9.81");
        assert_eq!(num(121.0), "121");
        assert_eq!(num(3.0e-5), "3e-5");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(123456789.0), "1.23457e8");
    }

    #[test]
    fn tables_separate_and_align_columns() {
        let t = table(&["a", "bb"], &[vec!["long".into(), "1".into()]]);
        assert_eq!(t, "  a    | bb\n  -----+---\n  long |  1\n");
        let t = table(&["x"], &[vec!["1".into(), "extra".into()]]);
        assert_eq!(t, "  x |\n  --+------\n  1 | extra\n");
    }

    #[test]
    fn no_negative_zero() {
        assert_eq!(csv_num(-0.0), "0");
        assert_eq!(csv_num(-1e-300), "-1e-300");
        assert_eq!(csv_num(1200.0), "1200");
        assert_eq!(csv_num(0.1), "0.1");
        assert_eq!(fixed(-0.04, 1), "0.0");
        assert_eq!(fixed(-0.06, 1), "-0.1");
        let doc = serde_json::json!({"a": -0.0, "b": [-0.0, -1.0]});
        assert_eq!(
            json_text(&doc),
            "{\n  \"a\": 0.0,\n  \"b\": [\n    0.0,\n    -1.0\n  ]\n}\n"
        );
    }
}
