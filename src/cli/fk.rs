//! `robot-energy fk <robot> --q ..`: the tool pose at one configuration, to check a new
//! description against the robot's teach pendant.

use robot_spec::Pose3;
use serde_json::{Value, json};

use super::motion_arg::{Model, joint_values};
use super::robot_arg::{self, UrdfArgs};
use super::{CliError, num, table, vec_str};

/// Print the pose of the last frame (the tool flange; a URDF's tip link) in the base frame:
/// position, rotation matrix and roll-pitch-yaw, and the tool centre point.
///
/// Roll, pitch, yaw are URDF's (and most pendants' "RPY"): `R = Rz(yaw) Ry(pitch)
/// Rx(roll)`, fixed axes x, y, z in that order.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A shipped robot's name (e.g. `kr5_arc`) or the path to a YAML robot description or a
    /// URDF file.
    pub robot: String,
    /// Joint values: a named pose, or one angle per joint (rad, or with a `deg` suffix),
    /// comma separated.
    #[arg(long, allow_hyphen_values = true)]
    pub q: String,
    /// Print JSON (keys: see docs/cli-json.md).
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub urdf: UrdfArgs,
}

/// The JSON document and the text of the command.
pub fn document(args: &Args) -> Result<(Value, String), CliError> {
    let arg = robot_arg::resolve_with(&args.robot, &args.urdf)?;
    let model = Model::of(&arg);
    let m = model.get();
    let q = joint_values(&arg.robot, &args.q, "--q")?;
    let mut t = [[0.0; 4]; 4];
    m.forward_kinematics(&q, &mut t)
        .map_err(|e| CliError::Failed(format!("error: {e}")))?;
    let pose = Pose3 {
        rot: [0, 1, 2].map(|r| [t[r][0], t[r][1], t[r][2]]),
        trans: [t[0][3], t[1][3], t[2][3]],
    };
    let tcp = pose.apply(m.tcp());
    let rpy = pose.rpy();
    let deg = rpy.map(f64::to_degrees);
    let frame = arg.urdf.as_ref().map_or_else(
        || "last frame".to_owned(),
        |c| format!("tip link `{}`", c.tip),
    );
    let doc = json!({
        "robot": m.name(),
        "model": model.kind(),
        "frame": frame,
        "q": q,
        "transform": t,
        "position": pose.trans,
        "rotation": pose.rot,
        "rpy": rpy,
        "rpy_deg": deg,
        "tcp": m.tcp(),
        "tcp_position": tcp,
    });
    let mut text = format!(
        "robot {} ({} model): pose of the {frame} in the base frame\n",
        m.name(),
        model.kind()
    );
    text.push_str(&format!("  position [m]: {}\n", vec_str(&pose.trans)));
    text.push_str(&format!(
        "  rpy [deg]: {}  (R = Rz(yaw) Ry(pitch) Rx(roll)); rpy [rad]: {}\n",
        vec_str(&deg),
        vec_str(&rpy)
    ));
    text.push_str("  rotation (columns: the frame's x, y, z axes)\n");
    let rows: Vec<Vec<String>> = pose
        .rot
        .iter()
        .map(|r| r.iter().map(|v| num(*v)).collect())
        .collect();
    text.push_str(&table(&["x", "y", "z"], &rows));
    if m.tcp() != [0.0; 3] {
        text.push_str(&format!(
            "  tool centre point {} m in that frame: {} m in the base frame\n",
            vec_str(&m.tcp()),
            vec_str(&tcp)
        ));
    }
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
