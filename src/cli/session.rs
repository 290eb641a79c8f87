//! What the motion commands (`energy`, `simulate`, `sweep`) build once from their arguments:
//! the robot's model, the motion and the energy options, and how their outputs name them.

use serde_json::{Value, json};

use robot_energy::RobotDynamics;
use robot_energy::energy::EnergyOptions;
use robot_energy::sweep::{Motion, Sweeper};
use robot_energy::trajectory::Profile;

use super::CliError;
use super::motion_arg::{Model, MotionArgs};
use super::robot_arg;

/// A sweeper borrowing a session's model.
pub type SessionSweeper<'a> = Sweeper<'a, dyn RobotDynamics + Sync + 'a>;

/// A resolved robot's model, a motion on it and the energy options.
pub struct Session {
    /// The model behind it.
    pub model: Model,
    /// The motion's profile.
    pub profile: Profile,
    /// The motion: waypoints and profile, without a duration.
    pub motion: Motion,
    /// Regeneration policy and payload (always set, so simulation and evaluation agree).
    pub opts: EnergyOptions,
    /// The robot description's file, when given by path (outputs must not overwrite it).
    pub source: Option<std::path::PathBuf>,
}

impl Session {
    /// Resolves `robot` and builds the motion and options of `args` on it.
    pub fn new(robot: &str, args: &MotionArgs) -> Result<Session, CliError> {
        let arg = robot_arg::resolve(robot)?;
        let model = Model::of(&arg);
        let profile = args.profile()?;
        let motion = args.motion(&arg.robot, profile)?;
        let opts = args.energy_options(model.get())?;
        let source = arg.shipped.is_none().then(|| arg.source.clone().into());
        Ok(Session {
            model,
            profile,
            motion,
            opts,
            source,
        })
    }

    /// The files the command reads, which no output may replace.
    pub fn inputs(&self) -> Vec<&std::path::Path> {
        self.source.iter().map(|p| p.as_path()).collect()
    }

    /// The model as a trait object.
    pub fn model(&self) -> &(dyn RobotDynamics + Sync) {
        self.model.get()
    }

    /// A sweeper of the motion (checks the waypoints against the model).
    pub fn sweeper(&self) -> Result<SessionSweeper<'_>, CliError> {
        Sweeper::new(self.model(), self.motion.clone(), self.opts)
            .map_err(|e| CliError::Input(format!("error: {e}")))
    }

    /// `robot kr5_arc (generated model)`: how text output starts.
    pub fn heading(&self) -> String {
        format!(
            "robot {} ({} model)",
            self.model().name(),
            self.model.kind()
        )
    }

    /// Adds `robot`, `model` and `profile` to a JSON object.
    pub fn tag_json(&self, doc: &mut Value) {
        doc["robot"] = json!(self.model().name());
        doc["model"] = json!(self.model.kind());
        doc["profile"] = json!(self.profile.name());
    }
}
