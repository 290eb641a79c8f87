//! Regrouping the links' inertial parameters into base parameters before the expressions are
//! built, so that the recursions carry fewer non-zero constants (Khalil and Kleinfinger's
//! grouped parameters, derived here for the joint-frame form of [`super::frames`]).
//!
//! The joint torques are linear in each link's ten parameters about its joint-frame origin,
//! `pi_i = (m, h = m c, I_o)`. Part of `pi_i` moves exactly like the parent link, and can be
//! added to the parent's parameters without changing any torque, for every `q, qd, qdd`:
//! - a revolute joint turns link `i` about `z` through the origin, which leaves the mass at
//!   the origin, the first moment along `z`, and an inertia `a (E - z z^T)` unchanged, and the
//!   rotational energy of that inertia does not see the joint's own speed (`z` is its null
//!   direction). With `a = I_yy` the link keeps `m = 0`, `h = (h_x, h_y, 0)` and
//!   `I_o = (I_xx - I_yy, 0, I_zz, I_xy, I_xz, I_yz)`;
//! - a prismatic joint slides link `i` without turning it, so a pure rotational inertia
//!   (`m = 0, h = 0`) moves with the parent: the whole `I_o` moves, `m` and `h` stay.
//!
//! Working from the tip, the moved part is expressed in the parent's joint frame through the
//! constant transform `P_i` (the joint's own turn or slide does not change it) and added to
//! the parent, which may pass it on in turn; what the first joint moves goes to the fixed
//! base and drops out. `B`, `C`, `g`, `tau` and their derivatives are unchanged (they are
//! functions of the torques alone); the per-link forces of the recursion are then those of
//! the regrouped links, and only their joint-axis components are the real joint torques.
//! The identification regressor keeps the standard parameters (it is built without them).

use super::frames::JointFrames;

/// One link's numeric mass properties about its joint-frame origin, in joint-frame axes:
/// mass, first moment `m c`, and the inertia about the origin `[xx, yy, zz, xy, xz, yz]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Params {
    pub m: f64,
    pub h: [f64; 3],
    pub io: [f64; 6],
}

impl Params {
    const ZERO: Params = Params {
        m: 0.0,
        h: [0.0; 3],
        io: [0.0; 6],
    };

    fn add(&mut self, o: &Params) {
        self.m += o.m;
        for k in 0..3 {
            self.h[k] += o.h[k];
        }
        for k in 0..6 {
            self.io[k] += o.io[k];
        }
    }

    /// The same body's parameters about the origin of, and in the axes of, a frame in which
    /// this body's frame has rotation `rot` and origin `p`: `h' = R h + m p` and
    /// `I' = R I R^T + m (p.p E - p p^T) + 2 (p . R h) E - p (R h)^T - (R h) p^T`.
    pub(super) fn moved_by(&self, rot: &[[f64; 3]; 3], p: [f64; 3]) -> Params {
        let rh = mat_vec(rot, self.h);
        let h = [0, 1, 2].map(|k| rh[k] + self.m * p[k]);
        let i = full(&self.io);
        let rir = [0, 1, 2].map(|r| {
            [0, 1, 2].map(|c| {
                let mut s = 0.0;
                for k in 0..3 {
                    for l in 0..3 {
                        s += rot[r][k] * i[k][l] * rot[c][l];
                    }
                }
                s
            })
        });
        let pp = dot(p, p);
        let prh = dot(p, rh);
        let entry = |r: usize, c: usize| {
            let e = if r == c { 1.0 } else { 0.0 };
            rir[r][c] + self.m * (pp * e - p[r] * p[c]) + 2.0 * prh * e
                - p[r] * rh[c]
                - rh[r] * p[c]
        };
        Params {
            m: self.m,
            h,
            io: [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)].map(|(r, c)| entry(r, c)),
        }
    }
}

fn full(i: &[f64; 6]) -> [[f64; 3]; 3] {
    [[i[0], i[3], i[4]], [i[3], i[1], i[5]], [i[4], i[5], i[2]]]
}

fn mat_vec(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

fn dot(u: [f64; 3], v: [f64; 3]) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

/// Splits `p` into the part that stays on the link and the part that moves like the parent
/// (see the module documentation).
fn split(p: &Params, prismatic: bool) -> (Params, Params) {
    if prismatic {
        let stays = Params { io: [0.0; 6], ..*p };
        let moves = Params {
            io: p.io,
            ..Params::ZERO
        };
        return (stays, moves);
    }
    let [xx, yy, zz, xy, xz, yz] = p.io;
    let stays = Params {
        m: 0.0,
        h: [p.h[0], p.h[1], 0.0],
        io: [xx - yy, 0.0, zz, xy, xz, yz],
    };
    let moves = Params {
        m: p.m,
        h: [0.0, 0.0, p.h[2]],
        io: [yy, yy, 0.0, 0.0, 0.0, 0.0],
    };
    (stays, moves)
}

/// The regrouped parameters of every link of `chain` (`links[i]` about joint frame `i`).
pub(super) fn regroup(chain: &JointFrames, links: &[Params]) -> Vec<Params> {
    let mut out = links.to_vec();
    for i in (0..out.len()).rev() {
        let (stays, moves) = split(&out[i], chain.prismatic[i]);
        out[i] = stays;
        if i > 0 {
            let pre = &chain.pre[i];
            let m = moves.moved_by(&pre.rot, pre.trans);
            out[i - 1].add(&m);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Params, b: &Params) -> bool {
        let v = |p: &Params| {
            let mut v = vec![p.m];
            v.extend(p.h);
            v.extend(p.io);
            v
        };
        v(a).iter().zip(v(b)).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    /// The parallel-axis form of `moved_by` against the body built from a point mass.
    #[test]
    fn moved_by_is_the_parallel_axis_theorem_of_a_point_mass() {
        let m = 2.0;
        let s = [0.1, -0.3, 0.2];
        let point = |m: f64, c: [f64; 3]| {
            let cc = dot(c, c);
            Params {
                m,
                h: c.map(|x| m * x),
                io: [
                    m * (cc - c[0] * c[0]),
                    m * (cc - c[1] * c[1]),
                    m * (cc - c[2] * c[2]),
                    -m * c[0] * c[1],
                    -m * c[0] * c[2],
                    -m * c[1] * c[2],
                ],
            }
        };
        let (ca, sa) = (0.6f64, 0.8f64);
        let rot = [[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]];
        let p = [0.5, 0.25, -1.0];
        let moved = point(m, s).moved_by(&rot, p);
        let c = mat_vec(&rot, s);
        let expect = point(m, [c[0] + p[0], c[1] + p[1], c[2] + p[2]]);
        assert!(close(&moved, &expect), "{moved:?} against {expect:?}");
    }

    /// What a revolute joint moves is invariant under its turn, and nothing is lost.
    #[test]
    fn a_revolute_split_keeps_the_sum_and_moves_only_what_the_turn_leaves_alone() {
        let p = Params {
            m: 3.0,
            h: [0.2, -0.1, 0.4],
            io: [0.5, 0.4, 0.3, 0.01, -0.02, 0.03],
        };
        let (stays, moves) = split(&p, false);
        let mut sum = stays;
        sum.add(&moves);
        assert!(close(&sum, &p));
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let rz = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        assert!(close(&moves.moved_by(&rz, [0.0; 3]), &moves));
        assert_eq!((stays.m, stays.h[2], stays.io[1]), (0.0, 0.0, 0.0));
    }
}
