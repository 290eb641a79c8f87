//! The Christoffel `C(q, qd)` from composite-body quantities in joint frame 0, O(n^2)
//! pairings of 6-vectors instead of differentiating the momentum and `B`.
//!
//! Spatial vectors are in joint frame 0's axes about its origin (any frame gives the same
//! pairings; this one does not need joint 0's angle), motions `(w, v)` (angular,
//! then the velocity of the body point at the origin), forces `(n, f)`. With `S_i` joint `i`'s
//! motion axis, `v_i` link `i`'s velocity, `Sd_i = v_i x S_i`, `I_k` link `k`'s spatial inertia,
//! `Id_k` its rate of change, `h_k = I_k v_k` its momentum, and `IC_j`, `IdC_j`, `hC_j` their
//! sums over links `j..n`: `B_ij = S_i . IC_j S_j` for `i <= j`, and differentiating the
//! momentum `p_i = S_i . hC_i` (a joint turning moves everything beyond it rigidly) gives
//! `dp_i/dq_j = S_i . IC_i Sd_j` for `j <= i` and `S_i . (S_j x* hC_j + IC_j Sd_j)` for `j > i`.
//! Put into `C = 1/2 (Bdot + dp/dq - (dp/dq)^T)` (the Christoffel form, module [`super`]):
//!
//! ```text
//! C_ij = S_i . (IC_j Sd_j + 1/2 (IdC_j S_j + S_j x* hC_j))      i <= j
//! C_ji = Sd_i . IC_j S_j + 1/2 S_i . (IdC_j S_j - S_j x* hC_j)   i < j
//! ```

use super::frames::{M3, V3, add3, cross, mat_cmat, mat_rz, scale3};
use super::{Model, OriginInertia, inertia_times, name3};
use crate::sym::{Arena, Id};

/// A spatial vector: angular part, linear part.
type S6 = (V3, V3);

/// Mass properties about frame 0's origin in its axes: mass, first moment, inertia
/// `[xx, yy, zz, xy, xz, yz]` (for a rate of change, the mass is zero).
#[derive(Clone, Copy)]
struct Params {
    m: Id,
    h: V3,
    i: [Id; 6],
}

fn dot3(a: &mut Arena, u: V3, v: V3) -> Id {
    let t = [0, 1, 2].map(|k| a.mul(u[k], v[k]));
    a.sum_all(&t)
}

fn sub3(a: &mut Arena, u: V3, v: V3) -> V3 {
    [0, 1, 2].map(|k| a.sub(u[k], v[k]))
}

/// `motion . force`.
fn pair(a: &mut Arena, m: S6, f: S6) -> Id {
    let x = dot3(a, m.0, f.0);
    let y = dot3(a, m.1, f.1);
    a.sum(x, y)
}

/// `m x s` for motions.
fn cross_motion(a: &mut Arena, m: S6, s: S6) -> S6 {
    let w = cross(a, m.0, s.0);
    let v1 = cross(a, m.0, s.1);
    let v2 = cross(a, m.1, s.0);
    (w, add3(a, v1, v2))
}

/// `m x* f` for a motion and a force.
fn cross_force(a: &mut Arena, m: S6, f: S6) -> S6 {
    let n1 = cross(a, m.0, f.0);
    let n2 = cross(a, m.1, f.1);
    let fl = cross(a, m.0, f.1);
    (add3(a, n1, n2), fl)
}

/// The spatial inertia `p` times the motion `(w, v)`: `(I w + h x v, m v - h x w)`.
fn inertia_motion(a: &mut Arena, p: &Params, m: S6) -> S6 {
    let iw = inertia_times(a, &p.i, m.0);
    let hxv = cross(a, p.h, m.1);
    let mv = scale3(a, p.m, m.1);
    let hxw = cross(a, p.h, m.0);
    (add3(a, iw, hxv), sub3(a, mv, hxw))
}

fn add_params(a: &mut Arena, x: &Params, y: &Params) -> Params {
    Params {
        m: a.sum(x.m, y.m),
        h: add3(a, x.h, y.h),
        i: [0, 1, 2, 3, 4, 5].map(|k| a.sum(x.i[k], y.i[k])),
    }
}

/// `R x` for a symbolic rotation.
fn rot_vec(a: &mut Arena, r: &M3, x: V3) -> V3 {
    [0, 1, 2].map(|k| dot3(a, r[k], x))
}

/// Link `b` (about its joint frame's origin, in its axes) about frame 0's origin in its axes,
/// its joint frame at rotation `r` and origin `o`: `h = R h + m o`,
/// `I = R I R^T + m (o.o E - o o^T) + 2 (o . R h) E - o (R h)^T - (R h) o^T`.
fn to_base(a: &mut Arena, b: &OriginInertia, r: &M3, o: V3) -> Params {
    let rh = rot_vec(a, r, b.h);
    let mo = scale3(a, b.m, o);
    let h = add3(a, rh, mo);
    let io = &b.io;
    let full = [
        [io[0], io[3], io[4]],
        [io[3], io[1], io[5]],
        [io[4], io[5], io[2]],
    ];
    // ri = R I, then (R I) R^T entry (p, q) = row p of ri . row q of R.
    let ri: M3 = [0, 1, 2].map(|p| {
        [0, 1, 2].map(|q| {
            let t: Vec<Id> = (0..3).map(|k| a.mul(r[p][k], full[k][q])).collect();
            a.sum_all(&t)
        })
    });
    let oo = dot3(a, o, o);
    let orh = dot3(a, o, rh);
    let two = a.constant(2.0);
    let diag = {
        let moo = a.mul(b.m, oo);
        let t = a.mul(two, orh);
        a.sum(moo, t)
    };
    let i = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)].map(|(p, q)| {
        let rir = dot3(a, ri[p], r[q]);
        let moo = a.mul(o[p], o[q]);
        let moo = a.mul(b.m, moo);
        let x1 = a.mul(o[p], rh[q]);
        let x2 = a.mul(rh[p], o[q]);
        let mut e = a.sub(rir, moo);
        e = a.sub(e, x1);
        e = a.sub(e, x2);
        if p == q { a.sum(e, diag) } else { e }
    });
    Params { m: b.m, h, i }
}

/// The rate of change of `p` moving rigidly with `(w, v)`: `hd = m v + w x h`,
/// `Id = 2 (h . v) E - v h^T - h v^T + W I - I W` (`W` the cross-product matrix of `w`).
fn rate(a: &mut Arena, b: &Params, m: S6) -> Params {
    let (w, v) = m;
    let mv = scale3(a, b.m, v);
    let wxh = cross(a, w, b.h);
    let hd = add3(a, mv, wxh);
    let hv = dot3(a, b.h, v);
    let two = a.constant(2.0);
    let d = a.mul(two, hv);
    let full = [
        [b.i[0], b.i[3], b.i[4]],
        [b.i[3], b.i[1], b.i[5]],
        [b.i[4], b.i[5], b.i[2]],
    ];
    // W I - I W = W I + (W I)^T, column q of W I being w x (column q of I).
    let wi: Vec<V3> = (0..3)
        .map(|q| cross(a, w, [full[0][q], full[1][q], full[2][q]]))
        .collect();
    let i = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)].map(|(r, c)| {
        let x = a.sum(wi[c][r], wi[r][c]);
        let vh = a.mul(v[r], b.h[c]);
        let hv2 = a.mul(b.h[r], v[c]);
        let mut e = a.sub(x, vh);
        e = a.sub(e, hv2);
        if r == c { a.sum(e, d) } else { e }
    });
    Params {
        m: a.constant(0.0),
        h: hd,
        i,
    }
}

/// Names a spatial vector's components `{ident}_w_x` .. `{ident}_v_z` (a force's `_n_x` ..
/// `_f_z`).
fn name6(a: &mut Arena, since: usize, x: S6, ident: &str, force: bool, note: &std::sync::Arc<str>) {
    let (p, q) = if force { ("n", "f") } else { ("w", "v") };
    name3(a, since, x.0, &format!("{ident}_{p}"), note);
    name3(a, since, x.1, &format!("{ident}_{q}"), note);
}

/// `C(q, qd)`, `n * n` row-major (module documentation).
pub(super) fn coriolis(a: &mut Arena, model: &Model, qd: &[Id]) -> Vec<Id> {
    let since = a.len();
    let n = model.bodies.len();
    let zero = a.constant(0.0);
    let one = a.constant(1.0);
    let half = a.constant(0.5);
    let mut rot: M3 = [[zero; 3]; 3];
    for (k, row) in rot.iter_mut().enumerate() {
        row[k] = one;
    }
    let mut pos = [zero; 3];
    let mut vel: S6 = ([zero; 3], [zero; 3]);
    let (mut axes, mut rates, mut links, mut moms, mut drates) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    // The pairings are the same in any frame: everything is written in joint frame 0's axes
    // about its origin (where joint 0's axis is `z`), so joint 0's angle is not needed.
    for i in 0..n {
        if i == 0 {
            let z = [zero, zero, one];
            let s = if model.travel[0].is_some() {
                ([zero; 3], z)
            } else {
                (z, [zero; 3])
            };
            axes.push(s);
        } else {
            let pre = model.chain.pre[i];
            let dp = {
                let t = pre.trans.map(|x| a.constant(x));
                rot_vec(a, &rot, t)
            };
            pos = add3(a, pos, dp);
            let r = mat_cmat(a, &rot, &pre.rot);
            let z = [r[0][2], r[1][2], r[2][2]];
            let s = match model.travel[i] {
                Some(q) => {
                    let slide = scale3(a, q, z);
                    pos = add3(a, pos, slide);
                    rot = r;
                    ([zero; 3], z)
                }
                None => {
                    let (sn, c) = model.trig[i];
                    rot = mat_rz(a, &r, sn, c);
                    (z, cross(a, pos, z))
                }
            };
            axes.push(s);
        }
        let s = axes[i];
        let sq = (scale3(a, qd[i], s.0), scale3(a, qd[i], s.1));
        vel = (add3(a, vel.0, sq.0), add3(a, vel.1, sq.1));
        let sd = cross_motion(a, vel, s);
        let note = model.note(
            i,
            "coriolis (composite bodies, frame 0): joint axis s, link velocity v, sd = v x s",
        );
        name6(a, since, s, &format!("cs{i}"), false, &note);
        name6(a, since, vel, &format!("cv{i}"), false, &note);
        name6(a, since, sd, &format!("csd{i}"), false, &note);
        let p = to_base(a, &model.bodies[i], &rot, pos);
        let h = inertia_motion(a, &p, vel);
        let pd = rate(a, &p, vel);
        rates.push(sd);
        links.push(p);
        moms.push(h);
        drates.push(pd);
    }
    // Composites from the tip.
    let mut ic = links[n - 1];
    let mut idc = drates[n - 1];
    let mut hc = moms[n - 1];
    let mut c = vec![zero; n * n];
    for j in (0..n).rev() {
        if j + 1 < n {
            ic = add_params(a, &ic, &links[j]);
            idc = add_params(a, &idc, &drates[j]);
            hc = (add3(a, hc.0, moms[j].0), add3(a, hc.1, moms[j].1));
        }
        let (s, sd) = (axes[j], rates[j]);
        let y = inertia_motion(a, &ic, s);
        let zz = inertia_motion(a, &ic, sd);
        let w = inertia_motion(a, &idc, s);
        let x = cross_force(a, s, hc);
        let wpx = (add3(a, w.0, x.0), add3(a, w.1, x.1));
        let wmx = (sub3(a, w.0, x.0), sub3(a, w.1, x.1));
        let hw = (scale3(a, half, wpx.0), scale3(a, half, wpx.1));
        let f = (add3(a, zz.0, hw.0), add3(a, zz.1, hw.1));
        let g = (scale3(a, half, wmx.0), scale3(a, half, wmx.1));
        let note = model.note(
            j,
            &format!(
                "coriolis: with IC, IdC, hC the inertia, its rate and the momentum of links \
                 {j}..: y = IC s, f = IC sd + (IdC s + s x* hC) / 2, g = (IdC s - s x* hC) / 2"
            ),
        );
        name6(a, since, y, &format!("cy{j}"), true, &note);
        name6(a, since, f, &format!("cf{j}"), true, &note);
        name6(a, since, g, &format!("cg{j}"), true, &note);
        for i in 0..=j {
            c[i * n + j] = pair(a, axes[i], f);
            if i < j {
                let u = pair(a, rates[i], y);
                let v = pair(a, axes[i], g);
                c[j * n + i] = a.sum(u, v);
            }
        }
    }
    c
}
