//! Closed-form kinematics and dynamics of a [`Robot`] as symbolic expressions.
//!
//! [`derive()`] builds every function of the generated robot type in one [`Arena`], so all of
//! them share the joint sines and cosines and every common subterm:
//! Joint `i` is revolute (`q_i` an angle, `tau_i` a torque) or prismatic (`q_i` a travel in m
//! along the joint axis, `tau_i` a force in N); only a robot read from URDF has prismatic
//! joints, and a robot without them gets exactly the expressions of a revolute-only chain.
//!
//! - `T_0n(q)` and the tool centre point velocity (the exact directional derivative of the
//!   TCP position along `qd`);
//! - `tau(q, qd, qdd)` from a symbolic recursive Newton-Euler pass, unrolled, in joint frames
//!   (see [`frames`]), with the payload's mass properties as run-time inputs;
//! - `g(q)` from composite first moments accumulated from the tip (cheaper than the pass
//!   with `qd = qdd = 0`, which carries the unused velocity and inertia terms);
//! - `B(q)` column by column from the same recursion with `qd = 0`, `g = 0`, `qdd = e_j`,
//!   keeping rows `i >= j` only (the rows above come from symmetry): this is the composite
//!   rigid-body algorithm's cost, O(n^2), without a second formulation;
//! - the Christoffel-form `C(q, qd)` (MODEL.md section 2) without differentiating every
//!   entry of `B` with respect to every joint: with the generalised momentum `p = B(q) qd`
//!   (the recursion with `qdd = qd`, O(n) operations), `J = dp/dq` and `Bdot = sum_k
//!   dB/dq_k qd_k`, the definition `C_ij = 1/2 sum_k (dB_ij/dq_k + dB_ik/dq_j - dB_jk/dq_i)
//!   qd_k` reads exactly `C = 1/2 (Bdot + J - J^T)`, because
//!   `sum_k dB_ik/dq_j qd_k = d(B qd)_i/dq_j` (`qd` does not depend on `q`); and the same `C`
//!   from composite-body quantities in joint frame 0 (module `derive::coriolis`), whichever
//!   of the two has fewer operations (the composite form on the shipped arms: KR 5 arc 1695
//!   against 2399, Panda 2487 against 4279);
//! - the PMSM update of each drive (paper Eqs. 7-8, 10-12) with its motor constants folded.
//!
//! The dynamics use the links' regrouped (base) parameters (module `derive::regroup`): the
//! same torques with fewer non-zero constants, so the per-link forces of the recursions are
//! those of the regrouped links and only their joint-axis components are physical.

mod coriolis;
pub mod frames;
pub mod regressor;
mod regroup;

use crate::model::Robot;
use std::sync::Arc;

use crate::sym::{Arena, Id, OpCount};
use frames::{
    JointFrames, V3, add3, cmat_t_vec, cmat_vec, const3, cross, mat_cmat, mat_rz, rz, rz_t, scale3,
};

/// The meaning of an input variable `Node::Var(k)` of the derived expressions, for a robot
/// with `n` joints (`k` is [`Input::var`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// Joint speed `qd_i`, rad/s (m/s for a prismatic joint).
    Qd(usize),
    /// Joint acceleration `qdd_i`, rad/s^2 (m/s^2 for a prismatic joint).
    Qdd(usize),
    /// Payload mass, kg.
    PayloadMass,
    /// Payload centre of mass component, last frame, m.
    PayloadCom(usize),
    /// Payload inertia entry in the order `xx, yy, zz, xy, xz, yz`, kg m^2.
    PayloadInertia(usize),
    /// A scalar argument of the PMSM functions.
    Pmsm(PmsmInput),
}

/// Scalar arguments of the PMSM functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PmsmInput {
    /// d current, A.
    Id,
    /// q current, A.
    Iq,
    /// d voltage, V.
    Ud,
    /// q voltage, V.
    Uq,
    /// Mechanical rotor speed, rad/s.
    Wm,
    /// `di_d/dt`, A/s.
    DId,
    /// `di_q/dt`, A/s.
    DIq,
}

const PMSM_INPUTS: [PmsmInput; 7] = [
    PmsmInput::Id,
    PmsmInput::Iq,
    PmsmInput::Ud,
    PmsmInput::Uq,
    PmsmInput::Wm,
    PmsmInput::DId,
    PmsmInput::DIq,
];

impl Input {
    /// The variable number of this input for a robot with `n` joints.
    pub fn var(self, n: usize) -> u32 {
        let k = match self {
            Input::Qd(i) => i,
            Input::Qdd(i) => n + i,
            Input::PayloadMass => 2 * n,
            Input::PayloadCom(k) => 2 * n + 1 + k,
            Input::PayloadInertia(k) => 2 * n + 4 + k,
            Input::Pmsm(p) => 2 * n + 10 + PMSM_INPUTS.iter().position(|&x| x == p).unwrap(),
        };
        k as u32
    }

    /// The input with variable number `k`, for a robot with `n` joints.
    pub fn from_var(k: u32, n: usize) -> Option<Input> {
        let k = k as usize;
        Some(if k < n {
            Input::Qd(k)
        } else if k < 2 * n {
            Input::Qdd(k - n)
        } else if k == 2 * n {
            Input::PayloadMass
        } else if k < 2 * n + 4 {
            Input::PayloadCom(k - 2 * n - 1)
        } else if k < 2 * n + 10 {
            Input::PayloadInertia(k - 2 * n - 4)
        } else {
            Input::Pmsm(*PMSM_INPUTS.get(k - 2 * n - 10)?)
        })
    }
}

/// The PMSM expressions of one drive (inputs [`PmsmInput`]).
#[derive(Clone, Debug)]
pub struct PmsmExprs {
    /// `[di_d/dt, di_q/dt, tau_e]` from `i_d, i_q, u_d, u_q, w_m` (Eqs. 10-12).
    pub derivatives: [Id; 3],
    /// `[u_d, u_q]` from `i_d, i_q, di_d/dt, di_q/dt, w_m` (Eqs. 7-8).
    pub voltages: [Id; 2],
}

/// Every generated function of one robot, as expressions in one arena.
#[derive(Clone, Debug)]
pub struct Dynamics {
    /// The arena all expressions live in.
    pub arena: Arena,
    /// Number of joints `n`.
    pub dof: usize,
    /// `B(q)`, `n * n` row-major (symmetric: `B_ij` and `B_ji` are one node).
    pub mass_matrix: Vec<Id>,
    /// Christoffel `C(q, qd)`, `n * n` row-major: of its two forms (module documentation),
    /// the one with fewer operations.
    pub coriolis_matrix: Vec<Id>,
    /// `g(q)`, `n`.
    pub gravity: Vec<Id>,
    /// `tau(q, qd, qdd)`, `n`.
    pub inverse_dynamics: Vec<Id>,
    /// `T_0n(q)`, 4 x 4 row-major (the last row is the constants `0 0 0 1`).
    pub forward_kinematics: Vec<Id>,
    /// TCP position in the base frame, 3.
    pub tcp_position: Vec<Id>,
    /// TCP linear velocity in the base frame, 3.
    pub tcp_velocity: Vec<Id>,
    /// Generalised momentum `p = B(q) qd`, `n` (an intermediate of `C`, exposed for tests).
    pub momentum: Vec<Id>,
    /// The form of `C` that is not [`Dynamics::coriolis_matrix`] (same values; for the tests).
    pub coriolis_other: Vec<Id>,
    /// The regressor `Y(q, qd, qdd)`, `n x 13 n` row-major ([`regressor`]; its Coulomb
    /// columns, `sign(qd_i)`, are the constant 0 here and written by the code generator).
    pub regressor: Vec<Id>,
    /// `d tau / d q`, `n * n` row-major (`[i * n + j]` is `d tau_i / d q_j`): the exact
    /// derivative of [`Dynamics::inverse_dynamics`], forward mode over its expressions.
    pub inverse_dynamics_dq: Vec<Id>,
    /// `d tau / d qd`, `n * n` row-major: forward mode likewise, or `2 C(q, qd)` (exact: `tau`
    /// is quadratic in `qd`) when that has fewer operations; `d tau / d qdd` is `B(q)`.
    pub inverse_dynamics_dqd: Vec<Id>,
    /// PMSM update per joint (`None` for a joint without drive).
    pub pmsm: Vec<Option<PmsmExprs>>,
    /// Joint angle offsets: `theta_i = q_i + offsets[i]`, rad.
    pub offsets: Vec<f64>,
}

impl Dynamics {
    /// The generated functions by name, with their outputs, in emission order.
    pub fn functions(&self) -> Vec<(&'static str, &[Id])> {
        vec![
            ("mass_matrix", &self.mass_matrix[..]),
            ("coriolis_matrix", &self.coriolis_matrix[..]),
            ("gravity", &self.gravity[..]),
            ("inverse_dynamics", &self.inverse_dynamics[..]),
            ("forward_kinematics", &self.forward_kinematics[..]),
            ("tcp_velocity", &self.tcp_velocity[..]),
            ("regressor", &self.regressor[..]),
        ]
    }

    /// The fused functions (several outputs from one set of temporaries) with the functions
    /// they join, in emission order: their op counts against the sum of the parts show
    /// what sharing saves.
    pub fn fused_functions(&self) -> Vec<(&'static str, Vec<&'static str>, Vec<Id>)> {
        let join = |parts: &[&[Id]]| parts.iter().flat_map(|p| p.iter().copied()).collect();
        vec![
            (
                "inverse_dynamics_and_tcp_velocity",
                vec!["inverse_dynamics", "tcp_velocity"],
                join(&[&self.inverse_dynamics, &self.tcp_velocity]),
            ),
            (
                "mass_matrix_and_inverse_dynamics",
                vec!["mass_matrix", "inverse_dynamics"],
                join(&[&self.mass_matrix, &self.inverse_dynamics]),
            ),
        ]
    }

    /// The outputs of the generated `inverse_dynamics_derivatives`: `tau`, then `d tau / d q`
    /// and `d tau / d qd` row-major, computed together.
    pub fn inverse_dynamics_derivatives(&self) -> Vec<Id> {
        [
            &self.inverse_dynamics[..],
            &self.inverse_dynamics_dq,
            &self.inverse_dynamics_dqd,
        ]
        .concat()
    }

    /// Operation counts of every generated function: `(name, before CSE, after CSE)`, where
    /// "before" evaluates each output as an independent expression tree and "after" computes
    /// every shared node once (what the emitted code does). The PMSM functions are counted
    /// over all drives together.
    pub fn op_counts(&self) -> Vec<(&'static str, OpCount, OpCount)> {
        let mut out: Vec<(&'static str, OpCount, OpCount)> = self
            .functions()
            .into_iter()
            .map(|(name, ids)| {
                (
                    name,
                    self.arena.op_count_tree(ids),
                    self.arena.op_count(ids),
                )
            })
            .collect();
        let d: Vec<Id> = self
            .pmsm
            .iter()
            .flatten()
            .flat_map(|e| e.derivatives)
            .collect();
        let u: Vec<Id> = self
            .pmsm
            .iter()
            .flatten()
            .flat_map(|e| e.voltages)
            .collect();
        for (name, _, ids) in self.fused_functions() {
            out.push((
                name,
                self.arena.op_count_tree(&ids),
                self.arena.op_count(&ids),
            ));
        }
        let dd = self.inverse_dynamics_derivatives();
        out.push((
            "inverse_dynamics_derivatives",
            self.arena.op_count_tree(&dd),
            self.arena.op_count(&dd),
        ));
        out.push((
            "pmsm_derivatives",
            self.arena.op_count_tree(&d),
            self.arena.op_count(&d),
        ));
        out.push((
            "pmsm_voltages",
            self.arena.op_count_tree(&u),
            self.arena.op_count(&u),
        ));
        out
    }

    /// A plain-text table of [`Dynamics::op_counts`] for the robot `name`: adds (including
    /// subtractions), muls, divs, negations and `sin_cos` calls of every generated function,
    /// before and after common-subexpression elimination. The counts are those of the code
    /// `robot!` emits, computed from the expressions alone (no code generator needed).
    pub fn ops_table(&self, name: &str) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(s, "{name}: {} joints", self.dof);
        let _ = writeln!(
            s,
            "{:<33} {:>14} | {:>7} {:>7} {:>5} {:>5} {:>7} {:>8}",
            "function", "ops before CSE", "adds", "muls", "divs", "negs", "sin_cos", "total"
        );
        for (f, before, after) in self.op_counts() {
            let _ = writeln!(
                s,
                "{:<33} {:>14.0} | {:>7.0} {:>7.0} {:>5.0} {:>5.0} {:>7.0} {:>8.0}",
                f,
                before.arithmetic(),
                after.adds,
                after.muls,
                after.divs,
                after.negs,
                after.sin_cos,
                after.arithmetic()
            );
        }
        s
    }

    /// Evaluates `outputs` by interpreting the expression graph (for tests and tools; the
    /// generated code computes the same operations). `qd`, `qdd` may be empty when the
    /// outputs do not use them (they then read as zero), `pmsm` gives the [`PmsmInput`]s in
    /// their declaration order.
    pub fn eval(
        &self,
        outputs: &[Id],
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &robot_core::Payload,
        pmsm: &[f64; 7],
    ) -> Vec<f64> {
        let n = self.dof;
        let pi = &payload.inertia;
        let var = |k: u32| match Input::from_var(k, n) {
            Some(Input::Qd(i)) => qd.get(i).copied().unwrap_or(0.0),
            Some(Input::Qdd(i)) => qdd.get(i).copied().unwrap_or(0.0),
            Some(Input::PayloadMass) => payload.mass,
            Some(Input::PayloadCom(i)) => payload.com[i],
            Some(Input::PayloadInertia(i)) => [pi.xx, pi.yy, pi.zz, pi.xy, pi.xz, pi.yz][i],
            Some(Input::Pmsm(p)) => pmsm[PMSM_INPUTS.iter().position(|&x| x == p).unwrap()],
            None => f64::NAN,
        };
        let angle = |j: u32| q[j as usize] + self.offsets[j as usize];
        self.arena.eval(outputs, &var, &angle)
    }
}

/// Mass properties of one body about its joint frame's origin, in joint-frame axes: mass
/// `m`, first moment `h = m c`, rotational inertia about the origin
/// `I_o = I_c + m (|c|^2 E - c c^T)` as `[xx, yy, zz, xy, xz, yz]`.
#[derive(Clone, Copy, Debug)]
struct OriginInertia {
    m: Id,
    h: V3,
    io: [Id; 6],
}

/// `R I R^T` of a symmetric tensor `[xx, yy, zz, xy, xz, yz]` with a constant rotation.
fn rotate_inertia(a: &mut Arena, r: &[[f64; 3]; 3], i: [Id; 6]) -> [Id; 6] {
    let full = [[i[0], i[3], i[4]], [i[3], i[1], i[5]], [i[4], i[5], i[2]]];
    let entry = |a: &mut Arena, p: usize, q: usize| {
        let mut terms = Vec::new();
        for k in 0..3 {
            for l in 0..3 {
                let c = r[p][k] * r[q][l];
                if c != 0.0 {
                    let c = a.constant(c);
                    terms.push(a.mul(c, full[k][l]));
                }
            }
        }
        a.sum_all(&terms)
    };
    [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)].map(|(p, q)| entry(a, p, q))
}

/// The mass properties about the joint-frame origin of a body of mass `m`, centre of mass `c`
/// and central inertia `ic` (joint-frame axes).
fn body(a: &mut Arena, m: Id, c: V3, ic: [Id; 6]) -> OriginInertia {
    let h = scale3(a, m, c);
    let sq = c.map(|x| a.mul(x, x));
    let s12 = a.sum(sq[1], sq[2]);
    let s02 = a.sum(sq[0], sq[2]);
    let s01 = a.sum(sq[0], sq[1]);
    let par = [s12, s02, s01].map(|s| a.mul(m, s));
    let mut io = [ic[0], ic[1], ic[2], ic[3], ic[4], ic[5]];
    for k in 0..3 {
        io[k] = a.sum(ic[k], par[k]);
    }
    for (slot, (p, q)) in [(3, (0, 1)), (4, (0, 2)), (5, (1, 2))] {
        let cc = a.mul(c[p], c[q]);
        let mcc = a.mul(m, cc);
        io[slot] = a.sub(ic[slot], mcc);
    }
    OriginInertia { m, h, io }
}

fn inertia_times(a: &mut Arena, i: &[Id; 6], w: V3) -> V3 {
    let rows = [[i[0], i[3], i[4]], [i[3], i[1], i[5]], [i[4], i[5], i[2]]];
    rows.map(|row| {
        let t: Vec<Id> = (0..3).map(|k| a.mul(row[k], w[k])).collect();
        a.sum_all(&t)
    })
}

struct Model {
    chain: JointFrames,
    bodies: Vec<OriginInertia>,
    trig: Vec<(Id, Id)>,
    /// `q_i` of each prismatic joint (`None` for a revolute one).
    travel: Vec<Option<Id>>,
    gravity: V3,
    /// Joint names, for the notes of the named nodes.
    joint_names: Vec<String>,
}

/// Which Newton-Euler pass is built, for the names and notes of its nodes: the inverse
/// dynamics (no prefix), a column of `B`, or the momentum `B qd`.
struct Pass {
    prefix: String,
    what: String,
}

/// Names the components of `v` `{ident}_x`, `{ident}_y`, `{ident}_z` if the current pass,
/// which began when the arena had `since` nodes, built them: a node built earlier (by
/// another pass, or the mass properties) is not what this pass's name says.
/// The inertial wrench of a body with mass `m`, first moment `h` and inertia `io` about its
/// frame origin, moving with `w`, `wd` and origin acceleration `acc` (all in its frame):
/// `F = m a + wd x h + w x (w x h)`, `N = I wd + w x (I w) + h x a`.
fn body_wrench(
    a: &mut Arena,
    (m, h, io): (Id, V3, &[Id; 6]),
    (w, wd, acc): (V3, V3, V3),
) -> (V3, V3) {
    let ma = scale3(a, m, acc);
    let wdxh = cross(a, wd, h);
    let wxh = cross(a, w, h);
    let wwxh = cross(a, w, wxh);
    let f = add3(a, ma, wdxh);
    let f = add3(a, f, wwxh);
    let iwd = inertia_times(a, io, wd);
    let iw = inertia_times(a, io, w);
    let wxiw = cross(a, w, iw);
    let hxa = cross(a, h, acc);
    let n = add3(a, iwd, wxiw);
    let n = add3(a, n, hxa);
    (f, n)
}

fn name3(a: &mut Arena, since: usize, v: V3, ident: &str, note: &Arc<str>) {
    for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
        if v[k].index() >= since {
            a.set_name(v[k], &format!("{ident}_{axis}"), note);
        }
    }
}

impl Model {
    /// `v` in joint frame `i`'s axes, from the axes of `J_{i-1} P_i` (before the joint
    /// moves): `Rz(theta_i)^T v`, or `v` for a prismatic joint (a slide turns nothing).
    fn joint_in(&self, a: &mut Arena, i: usize, v: V3) -> V3 {
        if self.travel[i].is_some() {
            return v;
        }
        let (s, c) = self.trig[i];
        rz_t(a, s, c, v)
    }

    /// The inverse of [`Model::joint_in`]: `Rz(theta_i) v`, or `v`.
    fn joint_out(&self, a: &mut Arena, i: usize, v: V3) -> V3 {
        if self.travel[i].is_some() {
            return v;
        }
        let (s, c) = self.trig[i];
        rz(a, s, c, v)
    }

    /// The origin of joint frame `i` in joint frame `i - 1`: `P_i`'s translation, plus
    /// `q_i` along the joint axis (`P_i`'s rotated z) for a prismatic joint.
    fn origin(&self, a: &mut Arena, i: usize) -> V3 {
        let pre = self.chain.pre[i];
        let pp = const3(a, pre.trans);
        match self.travel[i] {
            None => pp,
            Some(q) => {
                let axis = const3(a, [pre.rot[0][2], pre.rot[1][2], pre.rot[2][2]]);
                let slide = scale3(a, q, axis);
                add3(a, pp, slide)
            }
        }
    }

    /// The note of joint `i`'s named nodes: `joint i (name), what`.
    fn note(&self, i: usize, what: &str) -> Arc<str> {
        let name = self.joint_names.get(i).map_or("", String::as_str);
        format!("joint {i} ({name}), {what}").into()
    }

    /// Gravity torques `g(q)` from composite first moments, without the velocity and
    /// acceleration terms of a full Newton-Euler pass. With `H_i = sum_{k >= i} m_k (c_k - o_i)`
    /// the first moment of links `i..n` (payload included) about joint `i`'s origin, the
    /// holding torque is `g_i = -z_i . (H_i x g0)`. `H` is accumulated from the tip:
    /// `H_i = h_i + R_{i+1} H_{i+1} + M_{i+1} p_{i+1}` with `M_{i+1}` the mass outboard of
    /// joint `i`, so each joint costs one rotation, one scaled offset and one cross
    /// component. `(u x v) . z` is invariant under rotations about `z`, so joint `i` is
    /// evaluated with `Rz(theta_i) H_i` (needed by the recursion anyway) against gravity in
    /// joint frame `i` before its own rotation; gravity needs the full rotation only to
    /// reach the next frame.
    fn gravity_torques(&self, a: &mut Arena) -> Vec<Id> {
        let since = a.len();
        let n = self.bodies.len();
        // g_pre[i]: gravity in `J_{i-1} P_i` axes (joint frame i before Rz(theta_i)).
        let mut g_pre = Vec::with_capacity(n);
        let mut g = self.gravity;
        for i in 0..n {
            let u = cmat_t_vec(a, &self.chain.pre[i].rot, g);
            let note = self.note(
                i,
                &format!("gravity: g{i} in frame {i} before the joint turns"),
            );
            name3(a, since, u, &format!("g{i}"), &note);
            g_pre.push(u);
            g = self.joint_in(a, i, u);
        }
        let zero = a.constant(0.0);
        let mut tau = vec![zero; n];
        let mut h = self.bodies[n - 1].h;
        let mut m = self.bodies[n - 1].m;
        for i in (0..n).rev() {
            // About the origin of `J_{i-1} P_i`: turned by a revolute joint, moved by `q_i z`
            // (with the outboard mass) by a prismatic one.
            let hr = match self.travel[i] {
                None => self.joint_out(a, i, h),
                Some(q) => {
                    let mq = a.mul(m, q);
                    [h[0], h[1], a.sum(h[2], mq)]
                }
            };
            let note = self.note(
                i,
                &format!(
                    "gravity: mass m{i} and first moment h{i} of links {i}.. about origin {i} \
                     (hr{i}: turned by the joint)"
                ),
            );
            name3(a, since, h, &format!("h{i}"), &note);
            name3(a, since, hr, &format!("hr{i}"), &note);
            if m.index() >= since {
                a.set_name(m, &format!("m{i}"), &note);
            }
            let gp = g_pre[i];
            tau[i] = if self.travel[i].is_some() {
                // A slide holds the outboard weight along its axis: g_i = -M_i g0 . z_i.
                let mg = a.mul(m, gp[2]);
                a.neg(mg)
            } else {
                let p = a.mul(hr[0], gp[1]);
                let q = a.mul(hr[1], gp[0]);
                a.sub(q, p)
            };
            if i > 0 {
                let pre = self.chain.pre[i];
                let moved = cmat_vec(a, &pre.rot, hr);
                let pp = const3(a, pre.trans);
                let mp = scale3(a, m, pp);
                let b = self.bodies[i - 1];
                let acc = add3(a, b.h, moved);
                h = add3(a, acc, mp);
                m = a.sum(b.m, m);
            }
        }
        tau
    }

    /// One step of the Newton-Euler outward pass: joint `i`'s angular velocity, angular
    /// acceleration and origin acceleration (frame `i` axes) from those of frame `i - 1`
    /// (`prev`; for `i = 0` the base's, with gravity as an upward base acceleration).
    fn outward_step(
        &self,
        a: &mut Arena,
        i: usize,
        (w, wd, acc): (V3, V3, V3),
        qd: &[Id],
        qdd: &[Id],
    ) -> (V3, V3, V3) {
        let pre = self.chain.pre[i];
        let pp = self.origin(a, i);
        // Origin acceleration, still in J_{i-1} axes.
        let wxp = cross(a, w, pp);
        let wwxp = cross(a, w, wxp);
        let wdxp = cross(a, wd, pp);
        let acc_prev = add3(a, acc, wdxp);
        let acc_prev = add3(a, acc_prev, wwxp);
        let acc_r = {
            let u = cmat_t_vec(a, &pre.rot, acc_prev);
            self.joint_in(a, i, u)
        };
        let wr = {
            let u = cmat_t_vec(a, &pre.rot, w);
            self.joint_in(a, i, u)
        };
        let wdr = {
            let u = cmat_t_vec(a, &pre.rot, wd);
            self.joint_in(a, i, u)
        };
        if self.travel[i].is_none() {
            let w_i = [wr[0], wr[1], a.sum(wr[2], qd[i])];
            // wr x (qd z) = [wr1 qd, -wr0 qd, 0]
            let t0 = a.mul(wr[1], qd[i]);
            let t1 = a.mul(wr[0], qd[i]);
            let wd_i = [a.sum(wdr[0], t0), a.sub(wdr[1], t1), a.sum(wdr[2], qdd[i])];
            (w_i, wd_i, acc_r)
        } else {
            // The slide adds the Coriolis term 2 w x (qd z) = 2 qd [w1, -w0, 0] and qdd z
            // (its travel's w x p terms are in `pp`).
            let two_qd = {
                let two = a.constant(2.0);
                a.mul(two, qd[i])
            };
            let t0 = a.mul(wr[1], two_qd);
            let t1 = a.mul(wr[0], two_qd);
            let acc_i = [
                a.sum(acc_r[0], t0),
                a.sub(acc_r[1], t1),
                a.sum(acc_r[2], qdd[i]),
            ];
            (wr, wdr, acc_i)
        }
    }

    /// Recursive Newton-Euler in joint frames: joint torques for speeds `qd`, accelerations
    /// `qdd` and gravity `grav` (base frame). Returns `tau_i = n_i . z` per revolute joint,
    /// `f_i . z` per prismatic one.
    fn rnea(&self, a: &mut Arena, qd: &[Id], qdd: &[Id], grav: V3, pass: &Pass) -> Vec<Id> {
        let since = a.len();
        let n = self.bodies.len();
        let zero = a.constant(0.0);
        let mut w = [zero; 3];
        let mut wd = [zero; 3];
        // A base accelerating upwards at -g is gravity (the usual Newton-Euler device).
        let mut acc = grav.map(|g| a.neg(g));
        let mut forces = Vec::with_capacity(n);
        for i in 0..n {
            let (w_i, wd_i, acc_i) = self.outward_step(a, i, (w, wd, acc), qd, qdd);
            let b = self.bodies[i];
            let (f, m) = body_wrench(a, (b.m, b.h, &b.io), (w_i, wd_i, acc_i));
            let note = self.note(
                i,
                &format!(
                    "outward{}: angular velocity w{i}, acceleration dw{i}, origin acceleration \
                     acc{i}, inertial force fi{i} and moment ni{i} of link {i}'s regrouped \
                     parameters (frame {i} axes)",
                    pass.what
                ),
            );
            let p = &pass.prefix;
            name3(a, since, w_i, &format!("{p}w{i}"), &note);
            name3(a, since, wd_i, &format!("{p}dw{i}"), &note);
            name3(a, since, acc_i, &format!("{p}acc{i}"), &note);
            name3(a, since, f, &format!("{p}fi{i}"), &note);
            name3(a, since, m, &format!("{p}ni{i}"), &note);
            forces.push((f, m));
            w = w_i;
            wd = wd_i;
            acc = acc_i;
        }
        let mut tau = vec![zero; n];
        let mut child: Option<(V3, V3)> = None;
        for i in (0..n).rev() {
            let (mut f, mut m) = forces[i];
            if let Some((fc, mc)) = child {
                let pre = self.chain.pre[i + 1];
                let fr = {
                    let u = self.joint_out(a, i + 1, fc);
                    cmat_vec(a, &pre.rot, u)
                };
                let mr = {
                    let u = self.joint_out(a, i + 1, mc);
                    cmat_vec(a, &pre.rot, u)
                };
                let pp = self.origin(a, i + 1);
                let pxf = cross(a, pp, fr);
                f = add3(a, f, fr);
                m = add3(a, m, mr);
                m = add3(a, m, pxf);
            }
            let from = match i {
                0 => "the base".to_owned(),
                _ => format!("link {}", i - 1),
            };
            let note = self.note(
                i,
                &format!(
                    "inward{}: force f{i} and moment n{i} on link {i} from {from}, regrouped \
                     parameters (frame {i} axes; tau_{i} = {}{i}_z)",
                    pass.what,
                    if self.travel[i].is_some() { "f" } else { "n" },
                ),
            );
            name3(a, since, f, &format!("{}f{i}", pass.prefix), &note);
            name3(a, since, m, &format!("{}n{i}", pass.prefix), &note);
            tau[i] = if self.travel[i].is_some() { f[2] } else { m[2] };
            child = Some((f, m));
        }
        tau
    }
}

/// Derives every function of `robot` (see the module documentation).
pub fn derive(robot: &Robot) -> Dynamics {
    derive_from(robot, true)
}

/// [`derive`], from the regrouped parameters or (for the tests) from the links' own.
fn derive_from(robot: &Robot, regrouped: bool) -> Dynamics {
    let n = robot.joints.len();
    let mut a = Arena::new();
    let chain = JointFrames::new(robot);
    let trig: Vec<(Id, Id)> = (0..n as u32).map(|j| (a.sin(j), a.cos(j))).collect();
    let travel: Vec<Option<Id>> = (0..n)
        .map(|j| chain.prismatic[j].then(|| a.travel(j as u32)))
        .collect();
    let qd: Vec<Id> = (0..n).map(|i| a.var(Input::Qd(i).var(n))).collect();
    let qdd: Vec<Id> = (0..n).map(|i| a.var(Input::Qdd(i).var(n))).collect();
    let zero = a.constant(0.0);

    // Each link's mass properties about its joint-frame origin, numerically, then regrouped
    // into base parameters (see `regroup`).
    let links: Vec<regroup::Params> = robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let frame = chain.body_frame[i];
            let l = &j.link;
            let at_com = regroup::Params {
                m: l.mass,
                h: [0.0; 3],
                io: l.inertia.to_array(),
            };
            at_com.moved_by(&frame.rot, frame.apply(l.com))
        })
        .collect();
    let links = if regrouped {
        regroup::regroup(&chain, &links)
    } else {
        links
    };
    let mut bodies = Vec::with_capacity(n);
    for (i, l) in links.iter().enumerate() {
        let mut b = OriginInertia {
            m: a.constant(l.m),
            h: const3(&mut a, l.h),
            io: l.io.map(|x| a.constant(x)),
        };
        if i + 1 == n {
            // The payload: a rigid body on the last DH frame, its mass properties run-time
            // inputs, so it is added symbolically.
            let frame = chain.body_frame[i];
            let pm = a.var(Input::PayloadMass.var(n));
            let pc = [0, 1, 2].map(|k| a.var(Input::PayloadCom(k).var(n)));
            let pi = [0, 1, 2, 3, 4, 5].map(|k| a.var(Input::PayloadInertia(k).var(n)));
            let pcj = {
                let r = cmat_vec(&mut a, &frame.rot, pc);
                let t = const3(&mut a, frame.trans);
                add3(&mut a, r, t)
            };
            let pij = rotate_inertia(&mut a, &frame.rot, pi);
            let p = body(&mut a, pm, pcj, pij);
            b = OriginInertia {
                m: a.sum(b.m, p.m),
                h: add3(&mut a, b.h, p.h),
                io: [0, 1, 2, 3, 4, 5].map(|k| a.sum(b.io[k], p.io[k])),
            };
        }
        bodies.push(b);
    }
    let gravity = const3(&mut a, robot.gravity);
    let model = Model {
        chain,
        bodies,
        trig,
        travel,
        gravity,
        joint_names: robot.joints.iter().map(|j| j.name.clone()).collect(),
    };
    let zeros = vec![zero; n];
    let zero3 = [zero; 3];

    let tau_pass = Pass {
        prefix: String::new(),
        what: String::new(),
    };
    let inverse_dynamics = model.rnea(&mut a, &qd, &qdd, model.gravity, &tau_pass);
    let gravity_torque = model.gravity_torques(&mut a);

    let mut mass_matrix = vec![zero; n * n];
    for j in 0..n {
        let mut e = zeros.clone();
        e[j] = a.constant(1.0);
        let pass = Pass {
            prefix: format!("col{j}_"),
            what: format!(", column {j} of B (qdd = e_{j}, no velocity, no gravity)"),
        };
        let col = model.rnea(&mut a, &zeros, &e, zero3, &pass);
        for i in j..n {
            mass_matrix[i * n + j] = col[i];
            mass_matrix[j * n + i] = col[i];
        }
    }

    let pass = Pass {
        prefix: "mom_".to_owned(),
        what: ", momentum B qd (qdd = qd, no velocity, no gravity)".to_owned(),
    };
    let momentum = model.rnea(&mut a, &zeros, &qd, zero3, &pass);
    let jac: Vec<Vec<Id>> = (0..n as u32).map(|j| a.diff(&momentum, j)).collect();
    let rates: Vec<Option<Id>> = qd.iter().map(|&x| Some(x)).collect();
    let b_dot = a.diff_dir(&mass_matrix, &rates);
    let half = a.constant(0.5);
    // The momentum form of C; the composite-body form is built below.
    let mut coriolis_matrix = vec![zero; n * n];
    for i in 0..n {
        for j in 0..n {
            // J_ij = dp_i/dq_j is jac[j][i].
            let skew = a.sub(jac[j][i], jac[i][j]);
            let s = a.sum(b_dot[i * n + j], skew);
            coriolis_matrix[i * n + j] = a.mul(half, s);
        }
    }

    let (forward_kinematics, tcp_position) = forward_kinematics(&mut a, &model, robot);
    let tcp_velocity = a.diff_dir(&tcp_position, &rates);

    let regressor = regressor::regressor(&mut a, &model, &qd, &qdd);

    let pmsm = robot
        .joints
        .iter()
        .map(|j| j.drive.map(|d| pmsm_exprs(&mut a, &d.motor, n)))
        .collect();

    // Last, so that the functions above keep their node numbers (and their emitted code).
    let (inverse_dynamics_dq, inverse_dynamics_dqd) =
        inverse_dynamics_derivatives(&mut a, &inverse_dynamics, n);
    // The composite-body C, built last so that the functions above keep their node numbers
    // and names; whichever form has fewer operations is emitted.
    let composite = coriolis::coriolis(&mut a, &model, &qd);
    let (coriolis_matrix, coriolis_other) =
        if a.op_count(&composite).arithmetic() < a.op_count(&coriolis_matrix).arithmetic() {
            (composite, coriolis_matrix)
        } else {
            (coriolis_matrix, composite)
        };
    // tau is quadratic in qd through C(q, qd) qd with C the Christoffel form, so
    // d tau / d qd = 2 C: emitted when it is cheaper than the forward-mode derivative.
    let mut inverse_dynamics_dqd = inverse_dynamics_dqd;
    let twice_c: Vec<Id> = {
        let two = a.constant(2.0);
        coriolis_matrix.iter().map(|&c| a.mul(two, c)).collect()
    };
    let ops_with = |a: &Arena, dqd: &[Id]| {
        let all = [&inverse_dynamics[..], &inverse_dynamics_dq, dqd].concat();
        a.op_count(&all).arithmetic()
    };
    if ops_with(&a, &twice_c) < ops_with(&a, &inverse_dynamics_dqd) {
        inverse_dynamics_dqd = twice_c;
    }

    Dynamics {
        arena: a,
        dof: n,
        mass_matrix,
        coriolis_matrix,
        gravity: gravity_torque,
        inverse_dynamics,
        forward_kinematics,
        tcp_position,
        tcp_velocity,
        momentum,
        coriolis_other,
        regressor,
        pmsm,
        inverse_dynamics_dq,
        inverse_dynamics_dqd,
        offsets: robot.joints.iter().map(|j| j.theta_offset).collect(),
    }
}

/// `d tau / d q` and `d tau / d qd`, each `n * n` row-major: one forward-mode pass per
/// joint coordinate and per joint speed. A pass only touches what depends on its variable
/// (joint `j`'s angle enters the links from `j` outward), and the arena's hash-consing shares
/// what the passes and `tau` have in common.
fn inverse_dynamics_derivatives(a: &mut Arena, tau: &[Id], n: usize) -> (Vec<Id>, Vec<Id>) {
    let by_q: Vec<Vec<Id>> = (0..n as u32).map(|j| a.diff(tau, j)).collect();
    let by_qd: Vec<Vec<Id>> = (0..n)
        .map(|j| a.diff_var(tau, Input::Qd(j).var(n)))
        .collect();
    // Column j of each matrix is one pass; store row-major.
    let row_major =
        |cols: &[Vec<Id>]| -> Vec<Id> { (0..n * n).map(|k| cols[k % n][k / n]).collect() };
    (row_major(&by_q), row_major(&by_qd))
}

/// `T_0n` (16 entries, row-major) and the TCP position.
fn forward_kinematics(a: &mut Arena, model: &Model, robot: &Robot) -> (Vec<Id>, Vec<Id>) {
    let since = a.len();
    let zero = a.constant(0.0);
    let one = a.constant(1.0);
    let mut rot = [[zero, zero, zero], [zero, zero, zero], [zero, zero, zero]];
    for (k, row) in rot.iter_mut().enumerate() {
        row[k] = one;
    }
    let mut pos = [zero; 3];
    let mat_vec = |a: &mut Arena, r: &[[Id; 3]; 3], v: [f64; 3]| -> V3 {
        [0, 1, 2].map(|i| {
            let t: Vec<Id> = (0..3)
                .map(|k| {
                    let c = a.constant(v[k]);
                    a.mul(r[i][k], c)
                })
                .collect();
            a.sum_all(&t)
        })
    };
    for (i, pre) in model.chain.pre.iter().enumerate() {
        let dp = mat_vec(a, &rot, pre.trans);
        pos = add3(a, pos, dp);
        let r = mat_cmat(a, &rot, &pre.rot);
        if let Some(q) = model.travel[i] {
            // r * Tz(q): the origin moves along column 2.
            let slide: Vec<Id> = (0..3).map(|k| a.mul(r[k][2], q)).collect();
            pos = [0, 1, 2].map(|k| a.sum(pos[k], slide[k]));
            rot = r;
        } else {
            let (s, c) = model.trig[i];
            rot = mat_rz(a, &r, s, c);
        }
        let note = model.note(
            i,
            &format!("pose: rotation r{i} and origin p{i} of frame {i} in the base frame"),
        );
        name3(a, since, pos, &format!("p{i}"), &note);
        for (k, row) in rot.iter().enumerate() {
            for (l, &x) in row.iter().enumerate() {
                if x.index() >= since {
                    a.set_name(x, &format!("r{i}_{k}{l}"), &note);
                }
            }
        }
    }
    let last = *model.chain.body_frame.last().expect("a robot has joints");
    let tcp_in_joint_frame = last.apply(robot.tcp);
    let tcp_rel = mat_vec(a, &rot, tcp_in_joint_frame);
    let tcp = add3(a, pos, tcp_rel);
    let dp = mat_vec(a, &rot, last.trans);
    let pos_n = add3(a, pos, dp);
    let rot_n = mat_cmat(a, &rot, &last.rot);
    let mut t = Vec::with_capacity(16);
    for k in 0..3 {
        t.extend_from_slice(&rot_n[k]);
        t.push(pos_n[k]);
    }
    t.extend_from_slice(&[zero, zero, zero, one]);
    (t, tcp.to_vec())
}

/// The PMSM functions of one motor, constants folded (products of constants are formed at
/// derivation time; `1/Ld`, `1/Lq` are multiplied, not divided, within one rounding of the
/// textbook form).
fn pmsm_exprs(a: &mut Arena, m: &robot_core::Motor, n: usize) -> PmsmExprs {
    let v = |a: &mut Arena, p: PmsmInput| a.var(Input::Pmsm(p).var(n));
    let (id, iq, ud, uq, wm, did, diq) = (
        v(a, PmsmInput::Id),
        v(a, PmsmInput::Iq),
        v(a, PmsmInput::Ud),
        v(a, PmsmInput::Uq),
        v(a, PmsmInput::Wm),
        v(a, PmsmInput::DId),
        v(a, PmsmInput::DIq),
    );
    let p = m.pole_pairs as f64;
    let k = |a: &mut Arena, c: f64, x: Id| {
        let c = a.constant(c);
        a.mul(c, x)
    };
    let wm_iq = a.mul(wm, iq);
    let wm_id = a.mul(wm, id);
    // Eq. 11: di_d = (u_d - Rs i_d + Lq p w_m i_q) / Ld
    let t1 = k(a, m.rs, id);
    let t2 = k(a, m.lq * p, wm_iq);
    let x = a.sub(ud, t1);
    let x = a.sum(x, t2);
    let di_d = k(a, 1.0 / m.ld, x);
    // Eq. 12: di_q = (u_q - Rs i_q - Ld p w_m i_d - psi_m p w_m) / Lq
    let t1 = k(a, m.rs, iq);
    let t2 = k(a, m.ld * p, wm_id);
    let t3 = k(a, m.psi_m * p, wm);
    let x = a.sub(uq, t1);
    let x = a.sub(x, t2);
    let x = a.sub(x, t3);
    let di_q = k(a, 1.0 / m.lq, x);
    // Eq. 10: tau_e = 3/2 p (psi_m i_q + (Ld - Lq) i_d i_q)
    let t1 = k(a, 1.5 * p * m.psi_m, iq);
    let idiq = a.mul(id, iq);
    let t2 = k(a, 1.5 * p * (m.ld - m.lq), idiq);
    let tau_e = a.sum(t1, t2);
    // Eqs. 7-8: u_d = Rs i_d + Ld di_d - Lq p w_m i_q; u_q = Rs i_q + Lq di_q + Ld p w_m i_d + psi_m p w_m
    let t1 = k(a, m.rs, id);
    let t2 = k(a, m.ld, did);
    let t3 = k(a, m.lq * p, wm_iq);
    let x = a.sum(t1, t2);
    let u_d = a.sub(x, t3);
    let t1 = k(a, m.rs, iq);
    let t2 = k(a, m.lq, diq);
    let t3 = k(a, m.ld * p, wm_id);
    let t4 = k(a, m.psi_m * p, wm);
    let x = a.sum(t1, t2);
    let x = a.sum(x, t3);
    let u_q = a.sum(x, t4);
    PmsmExprs {
        derivatives: [di_d, di_q, tau_e],
        voltages: [u_d, u_q],
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
pub(crate) mod tests_support;
