//! Support for the simulation tests: a small servo motor, the quintic rest-to-rest profile,
//! the parent module's one- and two-link robots built the way these tests use them, and the
//! (regeneration policy, DC link) cases of the evaluator-against-simulation comparisons, and
//! the paper structure's energy balances.

use super::{OneLink, Planar2};
use robot_energy::energy::{EnergyOptions, Regen};
use robot_energy::simulate::{PaperSummary, SimConfig, SimEnergy, WithCabinet};
use robot_energy::{Cabinet, DcLink, Drive, JointLimits, Motor, RobotDynamics};

/// A small servo motor with distinct d and q inductances (so the cross terms matter).
pub fn motor() -> Motor {
    Motor {
        pole_pairs: 4,
        rs: 0.6,
        ld: 2.0e-3,
        lq: 3.0e-3,
        psi_m: 0.08,
        j: 2.0e-4,
        b: 1.0e-4,
        tau_c: 0.0,
        i_max: None,
        speed_max: None,
        winding_temperature: 20.0,
        copper_coefficient: 0.00393,
    }
}

impl OneLink {
    /// A link of mass `m` with its centre of mass at `l` from the axis and inertia `i_c` about
    /// it, one drive, and a cabinet without auxiliary load on the DC bus `dc_bus`.
    pub fn swinging(m: f64, l: f64, i_c: f64, drive: Drive, dc_bus: Option<f64>) -> Self {
        OneLink {
            mass: m,
            l,
            izz: i_c,
            drive: Some(drive),
            limits: JointLimits::default(),
            cabinet: Cabinet {
                dc_bus,
                auxiliary_power: 0.0,
                ..Cabinet::default()
            },
        }
    }
    /// A pure inertia `i_c` (no mass on the link, so gravity does no work).
    pub fn pure_inertia(i_c: f64, drive: Drive) -> Self {
        OneLink::swinging(0.0, 0.0, i_c, drive, None)
    }
}

/// A rest-to-rest move from `a` to `b` in `t_f` seconds with the smooth profile
/// `s(t) = 10 u^3 - 15 u^4 + 6 u^5`, `u = t / t_f` (quintic, zero speed and acceleration at
/// both ends).
pub fn quintic(a: f64, b: f64, t_f: f64, t: f64) -> (f64, f64, f64) {
    let u = (t / t_f).clamp(0.0, 1.0);
    let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    let ds = 30.0 * u * u * (1.0 - u) * (1.0 - u) / t_f;
    let dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (t_f * t_f);
    let d = b - a;
    (a + d * s, d * ds, d * dds)
}

impl Planar2 {
    /// The two-link arm of the forward-dynamics tests: 0.5 m and 0.4 m links (8 kg and 4 kg),
    /// default joint limits, `drives` on a 560 V DC bus without auxiliary load.
    pub fn on_bus(drives: [Drive; 2]) -> Planar2 {
        Planar2 {
            m: [8.0, 4.0],
            a: [0.5, 0.4],
            lc: [0.25, 0.2],
            izz: [0.15, 0.05],
            drives: drives.map(Some),
            limits: [JointLimits::default(); 2],
            cabinet: Cabinet {
                dc_bus: Some(560.0),
                auxiliary_power: 0.0,
                ..Cabinet::default()
            },
        }
    }
}

/// Every regeneration policy and DC-link topology pair the drive-chain tests run.
pub const POLICIES_AND_LINKS: [(Regen, DcLink); 4] = [
    (Regen::Net, DcLink::Shared),
    (Regen::Net, DcLink::PerDrive),
    (Regen::None, DcLink::Shared),
    (Regen::None, DcLink::PerDrive),
];

/// One (regeneration policy, DC link) case of a comparison between the evaluator and a
/// simulation: the evaluator's options, the simulation's configuration (the default
/// feed-forward structure) and the model with that link (the simulations read the topology
/// from the model's cabinet, as the command line's `--dc-link` sets it).
pub struct LinkCase<'a, M: RobotDynamics + ?Sized> {
    /// The evaluator's options.
    pub opts: EnergyOptions,
    /// The simulation's configuration.
    pub config: SimConfig,
    /// `model` with the case's DC link.
    pub model: WithCabinet<'a, M>,
}

/// The case `(regen, dc_link)` on `model`.
pub fn link_case<M: RobotDynamics + ?Sized>(
    model: &M,
    regen: Regen,
    dc_link: DcLink,
) -> LinkCase<'_, M> {
    LinkCase {
        opts: EnergyOptions {
            regen,
            dc_link: Some(dc_link),
            ..EnergyOptions::default()
        },
        config: SimConfig {
            regen,
            ..SimConfig::default()
        },
        model: WithCabinet {
            model,
            cabinet: Cabinet {
                dc_link,
                ..model.cabinet()
            },
        },
    }
}

/// The paper structure's two balances as residuals, J: the DC link's (the rectifier's energy
/// is the source resistance's, the chopper's and the capacitor's plus the drives' input) and
/// the drives' (their input is every drive loss plus the stored energies plus the work on the
/// arm).
pub fn paper_balances(e: &SimEnergy, p: &PaperSummary) -> (f64, f64) {
    let link = p.rectifier_j - (p.source_resistance_j + p.chopper_j + p.capacitor_j);
    let drives = e.copper_j
        + e.friction_j
        + e.joint_friction_j
        + e.inverter_j
        + e.mechanical_j
        + e.rotor_j
        + e.magnetic_j;
    (link - p.motor_input_j, drives - p.motor_input_j)
}
