//! The robots shipped with robot-energy.
//!
//! Each robot is a YAML description under `generated/robots/`, turned into closed-form code by
//! `robot_dynamics::robot!` at compile time. [`ROBOTS`] lists them so that the command line can take a
//! shipped robot by name.
//!
//! The generated types: [`Kr5Arc`] (KUKA KR 5 arc, standard DH), [`Panda`] (Franka Emika
//! Panda, modified DH) and [`Planar2`] (a two-link planar arm with a textbook closed form).
//! Each has fixed-size-array functions (`mass_matrix`, `coriolis_matrix`, `gravity`,
//! `inverse_dynamics`, `forward_kinematics`, `tcp_velocity`, `pmsm_derivatives`, ...) and
//! implements [`robot_dynamics::RobotDynamics`].
//!
//! ```
//! let kr5 = robot_generated::find("kr5_arc").unwrap();
//! assert_eq!(kr5.model.dof(), 6);
//! let b = robot_generated::Kr5Arc.mass_matrix(&[0.0; 6], &robot_dynamics::Payload::NONE);
//! assert!(b[0][0] > 0.0);
//! ```
#![deny(missing_docs)]

robot_dynamics::robot!("robots/kr5_arc.yaml");
robot_dynamics::robot!("robots/panda.yaml");
robot_dynamics::robot!("robots/planar2.yaml");

/// A robot shipped with the project.
#[derive(Clone, Copy)]
pub struct Shipped {
    /// Its name, as the command line takes it (the YAML `name`).
    pub name: &'static str,
    /// Path of its description relative to this crate's directory.
    pub file: &'static str,
    /// The description's text (compiled in, so the binary needs no files at run time).
    pub yaml: &'static str,
    /// Its generated closed-form model.
    pub model: &'static (dyn robot_dynamics::RobotDynamics + Sync),
}

impl core::fmt::Debug for Shipped {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        // The model is a trait object without `Debug`; its name says which one it is.
        f.debug_struct("Shipped")
            .field("name", &self.name)
            .field("file", &self.file)
            .field("model", &self.model.name())
            .finish_non_exhaustive()
    }
}

/// Every shipped robot.
pub const ROBOTS: &[Shipped] = &[
    Shipped {
        name: "kr5_arc",
        file: "robots/kr5_arc.yaml",
        yaml: include_str!("../robots/kr5_arc.yaml"),
        model: &Kr5Arc,
    },
    Shipped {
        name: "panda",
        file: "robots/panda.yaml",
        yaml: include_str!("../robots/panda.yaml"),
        model: &Panda,
    },
    Shipped {
        name: "planar2",
        file: "robots/planar2.yaml",
        yaml: include_str!("../robots/planar2.yaml"),
        model: &Planar2,
    },
];

/// The shipped robot called `name`.
pub fn find(name: &str) -> Option<&'static Shipped> {
    ROBOTS.iter().find(|r| r.name == name)
}
