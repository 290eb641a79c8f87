//! Robots described in URDF, the format of ROS, Pinocchio and most robot vendors.
//!
//! [`from_str`] (or [`load`]) reads a URDF and converts the path from its root link to a tip
//! link into a [`Robot`] whose joints carry their frames ([`crate::model::JointFrame`]):
//!
//! - `read`: the XML, with every element's line and column (`roxmltree`, see there why);
//!   errors name the file, line, column and an element path such as
//!   `/robot/joint[@name='j2']/origin@rpy`;
//! - `convert`: the chain. The tip is the one given, else the single leaf, else the end of
//!   the one longest path of movable joints (several fixed frames after the last joint, such
//!   as UR's `ee_link` and `tool0`, end it at that joint's child). Fixed joints are merged
//!   into the body before them, mass properties combined exactly (parallel-axis theorem).
//!   Links off the chain that hang on fixed joints are part of the body they hang from; links
//!   behind a movable joint off the chain (a gripper's fingers) are refused, or locked at 0
//!   and merged with [`OffChain::Merge`]. Each joint axis is brought to `z` by a constant
//!   rotation (exact for coordinate axes), and the result is checked against the URDF's own
//!   composition of transforms before it is returned.
//!
//! Read: `robot`, `link` (`inertial` with `origin`, `mass`, `inertia`), `joint` of type
//! `revolute`, `continuous` and `fixed` (`origin`, `axis`, `limit` `lower`/`upper`/`velocity`,
//! `parent`, `child`). Ignored: `visual`, `collision`, `material`, `transmission`, `gazebo`,
//! `calibration`, `dynamics` (damping and friction: give friction in a robot YAML),
//! `safety_controller`, `limit@effort`. Refused with a located error: `floating` and
//! `planar` joints, `mimic`, prismatic joints on the chain.
//!
//! A URDF carries no drives, cabinet or payload: the robot has ideal torque sources, gravity
//! `[0, 0, -9.81]` in the root link's frame, and its last frame is the tip link's frame.
//!
//! ```
//! let urdf = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="arm">
//!     <inertial><origin xyz="0.5 0 0"/><mass value="2"/>
//!       <inertia ixx="0" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
//!   </link>
//!   <joint name="j1" type="continuous">
//!     <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
//!   </joint>
//! </robot>"#;
//! let r = robot_spec::urdf::from_str(urdf, "pendulum.urdf", &Default::default()).unwrap();
//! assert_eq!(r.robot.dof(), 1);
//! assert_eq!(r.chain.tip, "arm");
//! ```

mod convert;
mod read;

use crate::error::{Source, SpecErrors};
use crate::model::Robot;

/// What to do with links behind a movable joint that is not on the chain.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OffChain {
    /// Refuse the file, naming the joint (the default: dropping a degree of freedom is the
    /// user's call).
    #[default]
    Refuse,
    /// Lock such joints at 0 and merge what they carry as fixed bodies.
    Merge,
}

impl OffChain {
    /// `refuse` or `merge`.
    pub fn parse(s: &str) -> Option<OffChain> {
        match s {
            "refuse" => Some(OffChain::Refuse),
            "merge" => Some(OffChain::Merge),
            _ => None,
        }
    }
}

/// How to pick the chain out of a URDF tree.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct UrdfOptions {
    /// The tip link (the tool flange), or `None` for the default (module documentation).
    pub tip: Option<String>,
    /// Links off the chain behind movable joints.
    pub off_chain: OffChain,
}

/// One movable joint of the chain, as the URDF names it.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainJoint {
    /// Joint name.
    pub name: String,
    /// URDF joint type (`revolute`, `continuous`).
    pub kind: &'static str,
    /// Parent link.
    pub parent: String,
    /// Child link.
    pub child: String,
    /// Unit axis in the joint's URDF frame.
    pub axis: [f64; 3],
}

/// A link merged into a body of the chain.
#[derive(Clone, Debug, PartialEq)]
pub struct MergedLink {
    /// The merged link.
    pub link: String,
    /// The joint it hangs on.
    pub joint: String,
    /// The body it became part of: the child link of a movable joint, or the root link
    /// (`... (base)`: it does not move and has no effect on the dynamics).
    pub into: String,
    /// True when that joint is movable and was locked at 0 ([`OffChain::Merge`]).
    pub locked: bool,
}

/// The chain a URDF was converted to (what `inspect` prints).
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfChain {
    /// The `<robot name>` as written (the robot's name is its snake_case form).
    pub urdf_name: String,
    /// Root link (the base frame).
    pub root: String,
    /// Tip link (the last frame).
    pub tip: String,
    /// Movable joints, base to tip.
    pub joints: Vec<ChainJoint>,
    /// Links merged as fixed bodies, in the order they were met.
    pub merged: Vec<MergedLink>,
}

/// A robot read from URDF, with the chain it was built from.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfRobot {
    /// The robot (ideal torque sources, no payload, no poses).
    pub robot: Robot,
    /// How it was picked out of the file.
    pub chain: UrdfChain,
}

/// Reads and converts the URDF `text`; `file` names it in errors. Every problem is reported,
/// in file order.
pub fn from_str(text: &str, file: &str, options: &UrdfOptions) -> Result<UrdfRobot, SpecErrors> {
    let raw = read::read(text, file).map_err(|errors| SpecErrors { errors })?;
    let (robot, chain) =
        convert::convert(&raw, Source { file, text }, options).map_err(|mut errors| {
            errors.sort_by_key(|e| (e.line, e.column));
            SpecErrors { errors }
        })?;
    Ok(UrdfRobot { robot, chain })
}

/// Reads the URDF file at `path` (with the size and encoding checks of [`crate::load`]) and
/// converts it.
pub fn load(path: &std::path::Path, options: &UrdfOptions) -> Result<UrdfRobot, SpecErrors> {
    let file = path.display().to_string();
    let text = crate::read_text(path, &file)?;
    from_str(&text, &file, options)
}

/// True when `path` names a URDF file (extension `.urdf`, any case).
pub fn is_urdf_path(path: &std::path::Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
}
