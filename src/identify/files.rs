//! The files of a calibrated robot: the URDF written beside its YAML, the check that the pair
//! loads before either is put in place, and the URDF a nominal YAML takes its arm from (an
//! input, never to be overwritten). Shared by the command line's `identify` and Python's
//! `Robot.identify`.

use std::path::{Path, PathBuf};

use robot_spec::Robot;

/// The calibrated URDF's file name beside the YAML named `yaml_name`: `calibrated.yaml` ->
/// `calibrated.urdf`.
pub fn urdf_name_beside(yaml_name: &str) -> String {
    let stem = Path::new(yaml_name)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or(yaml_name);
    format!("{stem}.urdf")
}

/// Loads the calibrated description as it will be written: the YAML alone, or with the URDF
/// it names as `urdf_name` (put in a scratch directory, since the files are moved into place
/// only after this check). `shown` names the YAML in messages.
pub fn load_written(
    yaml: &str,
    urdf: Option<&str>,
    urdf_name: &str,
    shown: &str,
) -> Result<Robot, String> {
    let Some(u) = urdf else {
        return robot_spec::load_str(yaml, shown).map_err(|e| e.to_string());
    };
    let dir = std::env::temp_dir().join(format!(
        "robot-energy-identify-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let result = std::fs::write(dir.join(urdf_name), u)
        .map_err(|e| format!("{}: {e}", dir.display()))
        .and_then(|()| robot_spec::load_str_in(yaml, shown, &dir).map_err(|e| e.to_string()));
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// The URDF the robot YAML at `path` takes its arm from (`urdf:`), as a path; `None` for a
/// YAML without one, a URDF itself, or a file that does not parse.
pub fn referenced_urdf(path: &Path) -> Option<PathBuf> {
    let text = std::fs::read_to_string(path).ok()?;
    let raw = robot_spec::parse::parse_str(&text, &path.display().to_string()).ok()?;
    let u = raw.urdf?;
    Some(path.parent().unwrap_or(Path::new("")).join(u.value))
}
