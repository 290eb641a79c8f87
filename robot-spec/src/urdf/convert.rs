//! A read URDF tree to the internal chain: the path from the root link to the tip, fixed
//! joints folded into the body before them, joint axes brought to `z` by a constant rotation
//! (see [`crate::model::JointFrame`]).
//!
//! The conversion is exact: only products of the file's own rotations and translations,
//! quarter turns exact (`cos(pi/2) = 0`), mass properties combined by the parallel-axis
//! theorem. What cannot be expressed exactly is refused, and the result is checked against
//! the URDF's own composition of transforms before it is returned.

use std::collections::BTreeMap;

use nalgebra::{Matrix3, Vector3};
use robot_core::{Cabinet, Inertia, JointFriction, JointLimits, Payload};

use super::read::{JointType, Loc, Origin, RawJoint, RawUrdf};
use super::{ChainJoint, MergedLink, OffChain, UrdfChain, UrdfOptions};
use crate::derive::frames::exact_cos_sin;
use crate::error::{Source, SpecError, clip};
use crate::model::{DhConvention, Joint, JointFrame, JointKind, Link, Pose3, Robot};
use crate::parse::MAX_JOINTS;
use crate::validate::{DEFAULT_GRAVITY, inertia_problem, name_problem};

/// `Rz(yaw) Ry(pitch) Rx(roll)`, URDF's fixed-axis roll-pitch-yaw, quarter turns exact.
pub(crate) fn rpy_matrix(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let (cr, sr) = exact_cos_sin(rpy[0]);
    let (cp, sp) = exact_cos_sin(rpy[1]);
    let (cy, sy) = exact_cos_sin(rpy[2]);
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

pub(crate) fn origin_pose(o: &Origin) -> Pose3 {
    Pose3 {
        rot: rpy_matrix(o.rpy),
        trans: o.xyz,
    }
}

/// A rotation whose third column is the unit vector `a`: the identity for `z`, a half turn
/// about `x` for `-z`, else `[b, a x b, a]` with `b` normal to `a`, built from the coordinate
/// axis `a` is least aligned with. For a coordinate axis (`0 1 0`, `0 0 -1`) every entry is
/// exactly 0 or +-1.
pub(crate) fn axis_alignment(a: [f64; 3]) -> [[f64; 3]; 3] {
    if a == [0.0, 0.0, 1.0] {
        return Pose3::IDENTITY.rot;
    }
    if a == [0.0, 0.0, -1.0] {
        return [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    }
    let k = (0..3)
        .min_by(|&i, &j| a[i].abs().total_cmp(&a[j].abs()))
        .unwrap_or(0);
    let mut e = [0.0; 3];
    e[k] = 1.0;
    let cross = |u: [f64; 3], v: [f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let b = cross(e, a);
    let nb = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    let b = b.map(|x| x / nb);
    let c = cross(a, b);
    [0, 1, 2].map(|r| [b[r], c[r], a[r]])
}

/// A rigid body in one frame's coordinates: mass, centre of mass, inertia about the centre of
/// mass.
#[derive(Clone, Copy, Debug)]
struct Body {
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

fn mat(r: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    )
}

impl Body {
    const NONE: Body = Body {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// The body given in frame `t`'s coordinates, expressed in the frame `t` is given in.
    fn moved(&self, t: &Pose3) -> Body {
        let r = mat(&t.rot);
        Body {
            mass: self.mass,
            com: Vector3::from(t.apply(self.com.into())),
            inertia: r * self.inertia * r.transpose(),
        }
    }

    fn merge(&self, other: &Body) -> Body {
        let steiner = |m: f64, d: Vector3<f64>| {
            (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
        };
        let mass = self.mass + other.mass;
        if mass == 0.0 {
            return Body::NONE;
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let inertia = self.inertia
            + steiner(self.mass, self.com - com)
            + other.inertia
            + steiner(other.mass, other.com - com);
        Body { mass, com, inertia }
    }
}

struct Converter<'a> {
    urdf: &'a RawUrdf,
    source: Source<'a>,
    errors: Vec<SpecError>,
}

impl Converter<'_> {
    fn error(&mut self, loc: &Loc, message: String, help: Option<String>) {
        self.errors.push(SpecError::at(
            &self.source,
            loc.span,
            loc.path.clone(),
            message,
            help,
        ));
    }

    fn general(&mut self, message: String, help: Option<String>) {
        self.errors
            .push(SpecError::without_location(self.source.file, message, help));
    }
}

/// What a URDF link holds, moved to its own frame (checked).
fn link_body(c: &mut Converter<'_>, link: usize) -> Option<Body> {
    let l = &c.urdf.links[link];
    let Some(i) = &l.inertial else {
        return Some(Body::NONE);
    };
    let mut ok = true;
    if i.mass < 0.0 {
        let loc = i.mass_loc.clone();
        c.error(
            &loc,
            format!("mass must not be negative, found {}", i.mass),
            Some("a link's mass is in kg; use 0 only for a massless link with zero inertia".into()),
        );
        ok = false;
    }
    let v = i.inertia;
    let inertia = Inertia::from(v);
    if ok && let Some((message, help)) = inertia_problem(&inertia, Some(i.mass)) {
        let loc = i.inertia_loc.clone();
        c.error(&loc, message, Some(help.to_owned()));
        ok = false;
    }
    ok.then(|| {
        let local = Body {
            mass: i.mass,
            com: Vector3::zeros(),
            inertia: Matrix3::new(v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2]),
        };
        local.moved(&origin_pose(&i.origin))
    })
}

/// A URDF robot name as a snake_case identifier (`UR5e-arm` -> `ur5e_arm`), since the
/// generated type is named after it.
fn robot_name(name: &str) -> String {
    let mut s: String = name
        .trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .take(crate::validate::MAX_NAME_CHARS - 6)
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_lowercase()) {
        s.insert_str(0, "robot_");
    }
    if crate::validate::is_keyword(&s) {
        s.push_str("_arm");
    }
    s
}

/// The tree's indices: link by name, the joint whose child each link is, the joints out of
/// each link (file order).
struct Tree {
    link_index: BTreeMap<String, usize>,
    parent_joint: Vec<Option<usize>>,
    child_joints: Vec<Vec<usize>>,
}

fn tree(c: &mut Converter<'_>) -> Option<Tree> {
    let u = c.urdf;
    let mut link_index = BTreeMap::new();
    for (k, l) in u.links.iter().enumerate() {
        if link_index.insert(l.name.clone(), k).is_some() {
            let loc = l.loc.clone();
            c.error(
                &loc,
                format!("a second link named `{}`", clip(&l.name)),
                Some("link names must be unique".into()),
            );
        }
    }
    let mut joint_names = BTreeMap::new();
    for j in &u.joints {
        if joint_names.insert(j.name.clone(), ()).is_some() {
            c.error(
                &j.loc,
                format!("a second joint named `{}`", clip(&j.name)),
                Some("joint names must be unique".into()),
            );
        }
    }
    let names: Vec<&str> = u.links.iter().map(|l| l.name.as_str()).collect();
    let mut parent_joint = vec![None; u.links.len()];
    let mut child_joints = vec![Vec::new(); u.links.len()];
    for (k, j) in u.joints.iter().enumerate() {
        let find = |c: &mut Converter<'_>, name: &str, loc: &Loc| -> Option<usize> {
            let found = link_index.get(name).copied();
            if found.is_none() {
                c.error(
                    loc,
                    format!("no link named `{}`", clip(name)),
                    Some(crate::error::suggestion(name, &names, "links")),
                );
            }
            found
        };
        let p = find(c, &j.parent, &j.parent_loc);
        let ch = find(c, &j.child, &j.child_loc);
        let (Some(p), Some(ch)) = (p, ch) else {
            continue;
        };
        if let Some(other) = parent_joint[ch] {
            let other: &RawJoint = &u.joints[other];
            c.error(
                &j.child_loc,
                format!(
                    "link `{}` is already the child of joint `{}`",
                    clip(&j.child),
                    clip(&other.name)
                ),
                Some("a URDF is a tree: every link has at most one parent joint".into()),
            );
            continue;
        }
        parent_joint[ch] = Some(k);
        child_joints[p].push(k);
    }
    if !c.errors.is_empty() {
        return None;
    }
    Some(Tree {
        link_index,
        parent_joint,
        child_joints,
    })
}

/// Movable joints on the path from the root to `link`, and the last one.
fn movable_on_path(u: &RawUrdf, t: &Tree, link: usize) -> (usize, Option<usize>) {
    let mut count = 0;
    let mut last = None;
    let mut l = link;
    let mut guard = 0;
    while let Some(j) = t.parent_joint[l] {
        if u.joints[j].kind != JointType::Fixed {
            count += 1;
            last.get_or_insert(j);
        }
        l = t.link_index[&u.joints[j].parent];
        guard += 1;
        if guard > u.joints.len() {
            break;
        }
    }
    (count, last)
}

/// Converts `urdf` (read from `source`) to a robot and the chain report.
pub(crate) fn convert(
    urdf: &RawUrdf,
    source: Source<'_>,
    options: &UrdfOptions,
) -> Result<(Robot, UrdfChain), Vec<SpecError>> {
    let mut c = Converter {
        urdf,
        source,
        errors: Vec::new(),
    };
    let Some(t) = tree(&mut c) else {
        return Err(c.errors);
    };
    let u = urdf;
    // Roots; a cycle leaves none (every link a child).
    let roots: Vec<usize> = (0..u.links.len())
        .filter(|&k| t.parent_joint[k].is_none())
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            c.general(
                "the links form a cycle: every link is some joint's child".into(),
                Some("a URDF is a tree with one root link (the base)".into()),
            );
            return Err(c.errors);
        }
        many => {
            let list: Vec<String> = many
                .iter()
                .map(|&k| format!("`{}`", clip(&u.links[k].name)))
                .collect();
            let loc = u.links[many[1]].loc.clone();
            c.error(
                &loc,
                format!(
                    "{} links have no parent joint ({}): the URDF is not one tree",
                    many.len(),
                    list.join(", ")
                ),
                Some("connect every link to the base by a joint (a fixed joint for a rigidly attached part)".into()),
            );
            return Err(c.errors);
        }
    };
    // A cycle below the root: some link not reachable from it.
    {
        let mut seen = vec![false; u.links.len()];
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            if std::mem::replace(&mut seen[l], true) {
                continue;
            }
            for &j in &t.child_joints[l] {
                stack.push(t.link_index[&u.joints[j].child]);
            }
        }
        if let Some(k) = seen.iter().position(|s| !s) {
            let loc = u.links[k].loc.clone();
            c.error(
                &loc,
                format!("link `{}` is on a cycle of joints", clip(&u.links[k].name)),
                Some("a URDF is a tree: follow its parent joints and break the loop".into()),
            );
            return Err(c.errors);
        }
    }
    let link_names: Vec<&str> = u.links.iter().map(|l| l.name.as_str()).collect();
    // The tip: given, the single leaf, or the end of the one longest movable path.
    let tip = match &options.tip {
        Some(name) => match t.link_index.get(name) {
            Some(&k) => k,
            None => {
                c.general(
                    format!("tip `{}`: no link of that name", clip(name)),
                    Some(crate::error::suggestion(name, &link_names, "links")),
                );
                return Err(c.errors);
            }
        },
        None => {
            let leaves: Vec<usize> = (0..u.links.len())
                .filter(|&k| t.child_joints[k].is_empty())
                .collect();
            let best = leaves
                .iter()
                .map(|&k| movable_on_path(u, &t, k).0)
                .max()
                .unwrap_or(0);
            let ends: Vec<usize> = leaves
                .iter()
                .copied()
                .filter(|&k| movable_on_path(u, &t, k).0 == best)
                .collect();
            let lasts: Vec<Option<usize>> =
                ends.iter().map(|&k| movable_on_path(u, &t, k).1).collect();
            if ends.len() == 1 {
                ends[0]
            } else if lasts.windows(2).all(|w| w[0] == w[1])
                && let Some(Some(j)) = lasts.first()
            {
                // Several fixed frames after one last joint (`ee_link`, `tool0`): the chain
                // ends at that joint's child, and they are merged as fixed bodies.
                t.link_index[&u.joints[*j].child]
            } else {
                let list: Vec<String> = ends
                    .iter()
                    .map(|&k| format!("`{}`", clip(&u.links[k].name)))
                    .collect();
                c.general(
                    format!(
                        "the tree has several ends with {best} movable joints each ({}): which is the tool?",
                        list.join(", ")
                    ),
                    Some("name the tip link: `--tip LINK` on the command line, or `tip: LINK` in a robot YAML".into()),
                );
                return Err(c.errors);
            }
        }
    };
    // The path root -> tip, as joints.
    let mut path = Vec::new();
    {
        let mut l = tip;
        while let Some(j) = t.parent_joint[l] {
            path.push(j);
            l = t.link_index[&u.joints[j].parent];
        }
        path.reverse();
    }
    let on_path: Vec<bool> = {
        let mut v = vec![false; u.joints.len()];
        for &j in &path {
            v[j] = true;
        }
        v
    };

    // Walk the path. `acc`: the current link's frame in the current body's frame (the last
    // movable joint's child, or the base).
    struct Seg {
        joint: usize,
        origin: Pose3,
        body: Body,
    }
    let mut segs: Vec<Seg> = Vec::new();
    let mut base_body = Body::NONE;
    let mut acc = Pose3::IDENTITY;
    let mut merged = Vec::new();
    let mut chain_links: Vec<(usize, Pose3)> = vec![(root, Pose3::IDENTITY)];
    let into_name = |segs: &Vec<Seg>| -> String {
        segs.last().map_or_else(
            || format!("{} (base)", u.links[root].name),
            |s| u.joints[s.joint].child.clone(),
        )
    };
    if let Some(b) = link_body(&mut c, root) {
        base_body = b;
    }
    for &j in &path {
        let joint = &u.joints[j];
        let child = t.link_index[&joint.child];
        let o = origin_pose(&joint.origin);
        match joint.kind {
            JointType::Fixed => {
                acc = acc.compose(&o);
                let b = link_body(&mut c, child).unwrap_or(Body::NONE).moved(&acc);
                merged.push(MergedLink {
                    link: joint.child.clone(),
                    joint: joint.name.clone(),
                    into: into_name(&segs),
                    locked: false,
                });
                match segs.last_mut() {
                    Some(s) => s.body = s.body.merge(&b),
                    None => base_body = base_body.merge(&b),
                }
            }
            JointType::Revolute | JointType::Continuous | JointType::Prismatic => {
                let b = link_body(&mut c, child).unwrap_or(Body::NONE);
                segs.push(Seg {
                    joint: j,
                    origin: acc.compose(&o),
                    body: b,
                });
                acc = Pose3::IDENTITY;
            }
        }
        chain_links.push((child, acc));
    }
    // Off-chain subtrees of every chain link: fixed ones are part of the body they hang from;
    // movable ones are locked at 0 or refused.
    for (ci, &(link, frame_in_body)) in chain_links.iter().enumerate() {
        // Which body does this chain link belong to: the number of movable joints before it.
        let seg_of = path[..ci]
            .iter()
            .filter(|&&j| u.joints[j].kind != JointType::Fixed)
            .count();
        let mut stack: Vec<(usize, Pose3)> = t.child_joints[link]
            .iter()
            .filter(|&&j| !on_path[j])
            .map(|&j| (j, frame_in_body))
            .collect();
        while let Some((j, parent_frame)) = stack.pop() {
            let joint = &u.joints[j];
            let locked = joint.kind != JointType::Fixed;
            if locked && options.off_chain == OffChain::Refuse {
                c.error(
                    &joint.kind_loc,
                    format!(
                        "joint `{}` ({}) is off the chain from `{}` to `{}`",
                        clip(&joint.name),
                        joint.kind.name(),
                        clip(&u.links[root].name),
                        clip(&u.links[tip].name)
                    ),
                    Some(format!(
                        "lock it at 0 and merge `{}` and what follows as fixed bodies with \
                         `--off-chain merge` (YAML: `off_chain: merge`), or choose another tip",
                        clip(&joint.child)
                    )),
                );
                continue;
            }
            let frame = parent_frame.compose(&origin_pose(&joint.origin));
            let child = t.link_index[&joint.child];
            let b = link_body(&mut c, child).unwrap_or(Body::NONE).moved(&frame);
            merged.push(MergedLink {
                link: joint.child.clone(),
                joint: joint.name.clone(),
                into: if seg_of == 0 {
                    format!("{} (base)", u.links[root].name)
                } else {
                    u.joints[segs[seg_of - 1].joint].child.clone()
                },
                locked,
            });
            if seg_of == 0 {
                base_body = base_body.merge(&b);
            } else {
                let s = &mut segs[seg_of - 1];
                s.body = s.body.merge(&b);
            }
            for &k in &t.child_joints[child] {
                stack.push((k, frame));
            }
        }
    }
    let _ = base_body;
    if !c.errors.is_empty() {
        return Err(c.errors);
    }
    let n = segs.len();
    if n == 0 {
        c.general(
            format!(
                "no movable joint between `{}` and `{}`",
                clip(&u.links[root].name),
                clip(&u.links[tip].name)
            ),
            Some("the chain needs at least one revolute, continuous or prismatic joint; check `--tip`".into()),
        );
        return Err(c.errors);
    }
    if n > MAX_JOINTS {
        c.general(
            format!("the chain has {n} movable joints, at most {MAX_JOINTS} are supported"),
            None,
        );
        return Err(c.errors);
    }
    // The tool frame: the tip link's frame in the last body's frame.
    let tool = acc;
    let mut joints = Vec::with_capacity(n);
    let mut report = Vec::with_capacity(n);
    let mut prev_link = Pose3::IDENTITY;
    for (i, s) in segs.iter().enumerate() {
        let joint = &u.joints[s.joint];
        if let Some((message, help)) = name_problem(&joint.name, "joint") {
            c.error(&joint.loc, message, Some(help));
        }
        let norm = joint.axis.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm > 1e-9) {
            c.error(
                &joint.axis_loc,
                "the joint axis is the zero vector".into(),
                Some(
                    "give the axis as a unit vector in the joint frame, e.g. xyz=\"0 0 1\"".into(),
                ),
            );
            continue;
        }
        let axis = if norm == 1.0 {
            joint.axis
        } else {
            joint.axis.map(|x| x / norm)
        };
        let align = Pose3 {
            rot: axis_alignment(axis),
            trans: [0.0; 3],
        };
        let last = i + 1 == n;
        let link = if last {
            align.inverse().compose(&tool)
        } else {
            align.inverse()
        };
        let pre = prev_link.compose(&s.origin).compose(&align);
        // The body in its link frame (the tip's frame for the last joint).
        let body = if last {
            s.body.moved(&tool.inverse())
        } else {
            s.body
        };
        let limits = limits(&mut c, joint);
        let m = body.inertia;
        joints.push(Joint {
            name: joint.name.clone(),
            a: 0.0,
            alpha: 0.0,
            d: 0.0,
            theta_offset: 0.0,
            limits,
            link: Link {
                mass: body.mass,
                com: body.com.into(),
                inertia: Inertia {
                    xx: m[(0, 0)],
                    yy: m[(1, 1)],
                    zz: m[(2, 2)],
                    xy: 0.5 * (m[(0, 1)] + m[(1, 0)]),
                    xz: 0.5 * (m[(0, 2)] + m[(2, 0)]),
                    yz: 0.5 * (m[(1, 2)] + m[(2, 1)]),
                },
            },
            drive: None,
            friction: JointFriction::ZERO,
            frame: Some(JointFrame {
                pre,
                link,
                kind: if joint.kind == JointType::Prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
            }),
        });
        report.push(ChainJoint {
            name: joint.name.clone(),
            kind: joint.kind.name(),
            parent: joint.parent.clone(),
            child: joint.child.clone(),
            axis,
        });
        prev_link = align.inverse();
    }
    if !c.errors.is_empty() {
        return Err(c.errors);
    }
    let robot = Robot {
        name: robot_name(&u.name),
        convention: DhConvention::Modified,
        gravity: DEFAULT_GRAVITY,
        joints,
        cabinet: Cabinet::default(),
        payload: Payload::NONE,
        tcp: [0.0; 3],
        poses: Vec::new(),
    };
    let chain = UrdfChain {
        urdf_name: u.name.clone(),
        root: u.links[root].name.clone(),
        tip: u.links[tip].name.clone(),
        joints: report,
        merged,
    };
    if let Err(e) = self_check(u, &t, &path, &robot) {
        c.general(
            format!("internal error: the converted chain does not reproduce the URDF ({e})"),
            Some("please report this file; nothing approximate is returned".into()),
        );
        return Err(c.errors);
    }
    Ok((robot, chain))
}

fn limits(c: &mut Converter<'_>, j: &RawJoint) -> JointLimits {
    let Some(l) = &j.limit else {
        return JointLimits::default();
    };
    let q = match (j.kind, l.lower, l.upper) {
        (JointType::Continuous, ..) => None,
        (_, Some(lo), Some(hi)) if lo < hi => Some([lo, hi]),
        // URDF's defaults are 0 and 0: no position limit given.
        (_, lo, hi) if lo.unwrap_or(0.0) == 0.0 && hi.unwrap_or(0.0) == 0.0 => None,
        (_, lo, hi) => {
            c.error(
                &l.loc,
                format!(
                    "limits must be ordered with lower < upper, found lower {} and upper {}",
                    lo.unwrap_or(0.0),
                    hi.unwrap_or(0.0)
                ),
                Some("write the lower limit in `lower`, the upper in `upper`, in rad".into()),
            );
            None
        }
    };
    let qd_max = match l.velocity {
        Some(v) if v > 0.0 => Some(v),
        Some(v) if v < 0.0 => {
            c.error(
                &l.loc,
                format!("velocity limit must not be negative, found {v}"),
                Some("the joint speed limit is a magnitude in rad/s".into()),
            );
            None
        }
        _ => None,
    };
    let _ = l.effort;
    JointLimits {
        q,
        qd_max,
        qdd_max: None,
    }
}

/// Rotation by `angle` about the unit `axis` (Rodrigues), independent of the alignment used
/// by the conversion.
fn axis_angle(axis: [f64; 3], angle: f64) -> Pose3 {
    let a = Vector3::from(axis).normalize();
    let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(a), angle);
    let m = r.matrix();
    Pose3 {
        rot: [0, 1, 2].map(|i| [0, 1, 2].map(|k| m[(i, k)])),
        trans: [0.0; 3],
    }
}

/// The tip frame of `robot` against the URDF's own composition along `path`, at a few
/// configurations.
fn self_check(u: &RawUrdf, t: &Tree, path: &[usize], robot: &Robot) -> Result<(), String> {
    let _ = t;
    let n = robot.dof();
    let configs: Vec<Vec<f64>> = (0..3)
        .map(|c| {
            (0..n)
                .map(|i| match c {
                    0 => 0.0,
                    1 => 0.3 + 0.7 * i as f64,
                    _ => -1.1 + 0.45 * i as f64,
                })
                .collect()
        })
        .collect();
    for q in &configs {
        let mut direct = Pose3::IDENTITY;
        let mut k = 0;
        for &j in path {
            let joint = &u.joints[j];
            direct = direct.compose(&origin_pose(&joint.origin));
            match joint.kind {
                JointType::Fixed => {}
                JointType::Prismatic => {
                    let a = Vector3::from(joint.axis).normalize() * q[k];
                    direct = direct.compose(&Pose3 {
                        rot: Pose3::IDENTITY.rot,
                        trans: a.into(),
                    });
                    k += 1;
                }
                _ => {
                    direct = direct.compose(&axis_angle(joint.axis, q[k]));
                    k += 1;
                }
            }
        }
        let mut jf = Pose3::IDENTITY;
        let mut tip = Pose3::IDENTITY;
        for (joint, &qi) in robot.joints.iter().zip(q) {
            let f = joint.frame.ok_or("a joint without frame")?;
            let (s, c) = qi.sin_cos();
            let turn = match f.kind {
                JointKind::Prismatic => Pose3 {
                    rot: Pose3::IDENTITY.rot,
                    trans: [0.0, 0.0, qi],
                },
                JointKind::Revolute => Pose3 {
                    rot: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
                    trans: [0.0; 3],
                },
            };
            jf = jf.compose(&f.pre).compose(&turn);
            tip = jf.compose(&f.link);
        }
        let scale = 1.0 + direct.trans.iter().map(|x| x.abs()).sum::<f64>();
        for r in 0..3 {
            let dt = (direct.trans[r] - tip.trans[r]).abs();
            if dt > 1e-12 * scale {
                return Err(format!("tip position differs by {dt:e} m at q = {q:?}"));
            }
            for k in 0..3 {
                let dr = (direct.rot[r][k] - tip.rot[r][k]).abs();
                if dr > 1e-12 {
                    return Err(format!("tip rotation differs by {dr:e} at q = {q:?}"));
                }
            }
        }
    }
    Ok(())
}
