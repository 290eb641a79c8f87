//! The simulation beside the algebraic evaluator: the energy difference split by part, and each
//! drive's peak current from both, each named for what it is.
//!
//! Both sides close their balance (`energy = copper + friction + joint friction + inverter +
//! supply + chopper + mechanical + rotor`, the simulation also `+ magnetic`), so the parts'
//! differences add up to the energy difference; `rest_j` is what they leave (the two balances'
//! own errors, about 1e-9 of the energy turnover). The simulation's magnetic energy change
//! `3/4 sum (Ld i_d^2 + Lq i_q^2)` has no counterpart in the evaluator (it neglects `L di/dt`).
//!
//! The peaks are different quantities: the evaluator's is the supremum of `|i_q|` over the
//! motion with ideal tracking and `i_d = 0`; the simulation's the largest current amplitude
//! `sqrt(i_d^2 + i_q^2)` its drive carried, controller transients included.

use crate::energy::EnergyReport;

use super::SimResult;

/// One part of the energy from both sides, J.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct PartDifference {
    /// The simulation's value, J.
    pub simulated_j: f64,
    /// The evaluator's value, J.
    pub algebraic_j: f64,
    /// `simulated_j - algebraic_j`, J.
    pub difference_j: f64,
}

impl PartDifference {
    fn of(simulated_j: f64, algebraic_j: f64) -> PartDifference {
        PartDifference {
            simulated_j,
            algebraic_j,
            difference_j: simulated_j - algebraic_j,
        }
    }
}

/// The energy difference split by part (module doc).
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct EnergyParts {
    /// Copper loss.
    pub copper: PartDifference,
    /// Motor friction plus gear loss.
    pub friction: PartDifference,
    /// Gear loss (part of `friction`).
    pub gear: PartDifference,
    /// Joint-side friction loss.
    pub joint_friction: PartDifference,
    /// Inverter loss.
    pub inverter: PartDifference,
    /// Supply (rectifier) loss.
    pub supply: PartDifference,
    /// Braking energy burnt in the chopper (not credited by the policy).
    pub chopper: PartDifference,
    /// Work on the arm (its change of kinetic plus potential energy).
    pub mechanical: PartDifference,
    /// Change of the rotors' kinetic energy.
    pub rotor: PartDifference,
    /// Change of the motors' magnetic energy (0 in the evaluator).
    pub magnetic: PartDifference,
}

/// One drive's peak current from both sides.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct PeakCurrent {
    /// 1-based joint number.
    pub joint: usize,
    /// Largest `sqrt(i_d^2 + i_q^2)` the simulated drive carried, A.
    pub simulated_peak_current_a: f64,
    /// Supremum of `|i_q|` over the motion with ideal tracking and `i_d = 0`, A.
    pub algebraic_peak_i_q_a: f64,
    /// `100 (simulated / algebraic - 1)`, % (0 when the algebraic peak is 0).
    pub difference_pct: f64,
}

/// The simulation against the algebraic evaluator on the same motion (module doc).
#[derive(Clone, Debug, PartialEq, Default, serde::Serialize)]
pub struct Comparison {
    /// Both sides' `energy_j` (the grid energy under the policy, through the supply).
    pub energy: PartDifference,
    /// `100 difference / |algebraic|`, % (0 when the algebraic energy is 0).
    pub energy_difference_pct: f64,
    /// The difference split by part.
    pub parts: EnergyParts,
    /// What the parts' differences leave of the energy difference, J. The paper structure's
    /// source-resistance loss and capacitor energy change, which the evaluator has no part
    /// for, are here.
    pub rest_j: f64,
    /// Per drive.
    pub peak_current: Vec<PeakCurrent>,
}

/// `sim` against `alg` (the evaluator's report of the same motion and options).
pub fn compare(sim: &SimResult, alg: &EnergyReport) -> Comparison {
    let e = &sim.energy;
    let parts = EnergyParts {
        copper: PartDifference::of(e.copper_j, alg.copper_j),
        friction: PartDifference::of(e.friction_j, alg.friction_j),
        gear: PartDifference::of(e.gear_j, alg.gear_j),
        joint_friction: PartDifference::of(e.joint_friction_j, alg.joint_friction_j),
        inverter: PartDifference::of(e.inverter_j, alg.inverter_j),
        supply: PartDifference::of(e.supply_j, alg.supply_j),
        chopper: PartDifference::of(e.chopper_j, alg.chopper_j),
        mechanical: PartDifference::of(e.mechanical_j, alg.mechanical_j),
        rotor: PartDifference::of(e.rotor_j, alg.rotor_j),
        magnetic: PartDifference::of(e.magnetic_j, 0.0),
    };
    let energy = PartDifference::of(e.energy_j, alg.energy_j);
    let p = &parts;
    let explained = [
        p.copper,
        p.friction,
        p.joint_friction,
        p.inverter,
        p.supply,
        p.chopper,
        p.mechanical,
        p.rotor,
        p.magnetic,
    ]
    .iter()
    .map(|d| d.difference_j)
    .sum::<f64>();
    let pct = |d: f64, base: f64| {
        if base != 0.0 {
            100.0 * d / base.abs()
        } else {
            0.0
        }
    };
    Comparison {
        energy,
        energy_difference_pct: pct(energy.difference_j, alg.energy_j),
        parts,
        rest_j: energy.difference_j - explained,
        peak_current: sim
            .report
            .drives
            .iter()
            .zip(&alg.drives)
            .map(|(s, a)| PeakCurrent {
                joint: s.joint + 1,
                simulated_peak_current_a: s.peak_current_a,
                algebraic_peak_i_q_a: a.peak_current_a,
                difference_pct: pct(s.peak_current_a - a.peak_current_a, a.peak_current_a),
            })
            .collect(),
    }
}
