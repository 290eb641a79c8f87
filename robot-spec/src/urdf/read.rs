//! URDF text to a raw description: the elements robot-energy uses, each with its position.
//!
//! Read with `roxmltree`: maintained, read-only (nothing here writes XML), no `unsafe`, no
//! DTD or external entities unless asked for (they stay off), and it keeps the byte range of
//! every element and attribute, which is what turns an error into `file:line:column` and a
//! caret under the offending value.

use roxmltree::{Document, Node};

use crate::error::{Source, Span, SpecError, clip, suggestion};

/// A position in the file and the element path that names it
/// (`/robot/joint[@name='j2']/origin@rpy`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Loc {
    pub span: Span,
    pub path: String,
}

/// `<origin xyz rpy>`: a frame in its parent's coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Origin {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

impl Origin {
    pub const ZERO: Origin = Origin {
        xyz: [0.0; 3],
        rpy: [0.0; 3],
    };
}

/// `<inertial>` of a link, as written (inertia about the centre of mass, in the axes of the
/// inertial's `origin`).
#[derive(Clone, Debug)]
pub(crate) struct RawInertial {
    pub origin: Origin,
    pub mass: f64,
    /// `ixx, iyy, izz, ixy, ixz, iyz`.
    pub inertia: [f64; 6],
    pub mass_loc: Loc,
    pub inertia_loc: Loc,
}

#[derive(Clone, Debug)]
pub(crate) struct RawLink {
    pub name: String,
    pub loc: Loc,
    pub inertial: Option<RawInertial>,
}

/// The joint types of URDF this reader understands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

impl JointType {
    pub fn name(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Fixed => "fixed",
        }
    }
}

#[derive(Clone, Debug)]
pub(crate) struct RawLimit {
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub velocity: Option<f64>,
    pub effort: Option<f64>,
    pub loc: Loc,
}

#[derive(Clone, Debug)]
pub(crate) struct RawJoint {
    pub name: String,
    pub loc: Loc,
    pub kind: JointType,
    pub kind_loc: Loc,
    pub parent: String,
    pub parent_loc: Loc,
    pub child: String,
    pub child_loc: Loc,
    pub origin: Origin,
    /// Unit axis (normalised here; URDF's default `1 0 0`).
    pub axis: [f64; 3],
    pub axis_loc: Loc,
    pub limit: Option<RawLimit>,
}

#[derive(Clone, Debug)]
pub(crate) struct RawUrdf {
    pub name: String,
    pub links: Vec<RawLink>,
    pub joints: Vec<RawJoint>,
}

/// The elements `<link>` and `<joint>` may hold. Geometry (`visual`, `collision`) and
/// calibration, damping and safety-controller data carry nothing robot-energy uses and are
/// skipped.
const LINK_CHILDREN: &[&str] = &["inertial", "visual", "collision"];
const JOINT_CHILDREN: &[&str] = &[
    "parent",
    "child",
    "origin",
    "axis",
    "limit",
    "calibration",
    "dynamics",
    "safety_controller",
    "mimic",
];
const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
];

struct Reader<'a> {
    doc: &'a Document<'a>,
    source: Source<'a>,
    errors: Vec<SpecError>,
}

impl<'a> Reader<'a> {
    fn span(&self, range: std::ops::Range<usize>) -> Span {
        let p = self.doc.text_pos_at(range.start);
        let width = self.source.text[range.clone()]
            .lines()
            .next()
            .map_or(1, |l| l.chars().count().max(1));
        Span::new(p.row as usize, p.col as usize, width)
    }

    /// The element's position (its start tag's name) and path.
    fn node_loc(&self, node: Node<'_, '_>, path: &str) -> Loc {
        let r = node.range();
        let name_len = node.tag_name().name().len() + 1;
        let p = self.doc.text_pos_at(r.start);
        Loc {
            span: Span::new(p.row as usize, p.col as usize, name_len),
            path: path.to_owned(),
        }
    }

    /// The attribute's value position, or the element's when it lacks the attribute.
    fn attr_loc(&self, node: Node<'_, '_>, path: &str, attr: &str) -> Loc {
        match node.attribute_node(attr) {
            Some(a) => Loc {
                span: self.span(a.range_value()),
                path: format!("{path}@{attr}"),
            },
            None => self.node_loc(node, &format!("{path}@{attr}")),
        }
    }

    fn error(&mut self, loc: &Loc, message: String, help: Option<String>) {
        self.errors.push(SpecError::at(
            &self.source,
            loc.span,
            loc.path.clone(),
            message,
            help,
        ));
    }

    fn required_attr(&mut self, node: Node<'_, '_>, path: &str, attr: &str) -> Option<String> {
        match node.attribute(attr) {
            Some(v) => Some(v.to_owned()),
            None => {
                let loc = self.node_loc(node, path);
                let tag = node.tag_name().name();
                self.error(
                    &loc,
                    format!("<{tag}> has no `{attr}` attribute"),
                    Some(format!("write <{tag} {attr}=\"...\">")),
                );
                None
            }
        }
    }

    /// A number attribute, finite; `None` (reported) when it is not one, `Some(None)` when
    /// absent.
    fn number(&mut self, node: Node<'_, '_>, path: &str, attr: &str) -> Option<Option<f64>> {
        let Some(text) = node.attribute(attr) else {
            return Some(None);
        };
        match parse_number(text) {
            Some(x) => Some(Some(x)),
            None => {
                let loc = self.attr_loc(node, path, attr);
                self.error(
                    &loc,
                    format!("`{}` is not a finite number", clip(text)),
                    Some("write a decimal number such as `0.425` or `-1.5e-3`, in SI units".into()),
                );
                None
            }
        }
    }

    /// A three-number attribute (`xyz`, `rpy`), `default` when absent.
    fn vec3(
        &mut self,
        node: Node<'_, '_>,
        path: &str,
        attr: &str,
        default: [f64; 3],
    ) -> Option<[f64; 3]> {
        let Some(text) = node.attribute(attr) else {
            return Some(default);
        };
        let parts: Vec<&str> = text.split_whitespace().collect();
        let values: Vec<Option<f64>> = parts.iter().map(|p| parse_number(p)).collect();
        if parts.len() == 3 && values.iter().all(Option::is_some) {
            return Some([0, 1, 2].map(|k| values[k].unwrap_or(0.0)));
        }
        let loc = self.attr_loc(node, path, attr);
        let message = if parts.len() != 3 {
            format!(
                "`{attr}` needs three numbers separated by spaces, found {} in `{}`",
                parts.len(),
                clip(text)
            )
        } else {
            format!("`{}` is not three finite numbers", clip(text))
        };
        let example = match attr {
            "rpy" => "rpy=\"0 1.5707963267948966 0\" (roll, pitch, yaw in rad)",
            "xyz" if path.ends_with("/axis") => "xyz=\"0 0 1\" (a unit vector)",
            _ => "xyz=\"0 0 0.089159\" (in m)",
        };
        self.error(&loc, message, Some(format!("write e.g. {example}")));
        None
    }

    fn origin(&mut self, parent: Node<'_, '_>, path: &str) -> Option<Origin> {
        let Some(o) = child(parent, "origin") else {
            return Some(Origin::ZERO);
        };
        let p = format!("{path}/origin");
        let xyz = self.vec3(o, &p, "xyz", [0.0; 3]);
        let rpy = self.vec3(o, &p, "rpy", [0.0; 3]);
        Some(Origin {
            xyz: xyz?,
            rpy: rpy?,
        })
    }

    /// An element of `node` that is not one of `known` but close to one (`<inertail>`) is
    /// reported: skipping it would drop a link's mass without a word. Others are extensions
    /// (URDF readers ignore them) and are skipped.
    fn unknown_children(&mut self, node: Node<'_, '_>, path: &str, known: &[&str]) {
        for c in node.children().filter(Node::is_element) {
            let name = c.tag_name().name();
            if !known.contains(&name) && crate::error::nearest(name, known).is_some() {
                let loc = self.node_loc(c, &format!("{path}/{name}"));
                let tag = node.tag_name().name();
                self.error(
                    &loc,
                    format!("unknown element <{}> in <{tag}>", clip(name)),
                    Some(suggestion(name, known, "elements")),
                );
            }
        }
    }

    fn link(&mut self, node: Node<'_, '_>) -> Option<RawLink> {
        let name = self.required_attr(node, "/robot/link", "name")?;
        let path = format!("/robot/link[@name='{}']", clip(&name));
        let loc = self.node_loc(node, &path);
        self.unknown_children(node, &path, LINK_CHILDREN);
        let inertial = match child(node, "inertial") {
            None => None,
            Some(i) => Some(self.inertial(i, &format!("{path}/inertial"))?),
        };
        Some(RawLink {
            name,
            loc,
            inertial,
        })
    }

    fn inertial(&mut self, node: Node<'_, '_>, path: &str) -> Option<RawInertial> {
        self.unknown_children(node, path, &["origin", "mass", "inertia"]);
        let origin = self.origin(node, path);
        let mass = match child(node, "mass") {
            None => {
                let loc = self.node_loc(node, &format!("{path}/mass"));
                self.error(
                    &loc,
                    "<inertial> has no <mass>".into(),
                    Some("write <mass value=\"...\"/> in kg".into()),
                );
                None
            }
            Some(m) => {
                let mp = format!("{path}/mass");
                match self.number(m, &mp, "value") {
                    Some(Some(v)) => Some((v, self.attr_loc(m, &mp, "value"))),
                    Some(None) => {
                        self.required_attr(m, &mp, "value");
                        None
                    }
                    None => None,
                }
            }
        };
        let inertia = match child(node, "inertia") {
            None => {
                let loc = self.node_loc(node, &format!("{path}/inertia"));
                self.error(
                    &loc,
                    "<inertial> has no <inertia>".into(),
                    Some(
                        "write <inertia ixx=\"..\" ixy=\"..\" ixz=\"..\" iyy=\"..\" iyz=\"..\" \
                         izz=\"..\"/> in kg m^2 about the centre of mass"
                            .into(),
                    ),
                );
                None
            }
            Some(i) => {
                let ip = format!("{path}/inertia");
                let mut v = [0.0; 6];
                let mut ok = true;
                for (k, a) in ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"]
                    .iter()
                    .enumerate()
                {
                    match self.number(i, &ip, a) {
                        Some(Some(x)) => v[k] = x,
                        Some(None) => {
                            self.required_attr(i, &ip, a);
                            ok = false;
                        }
                        None => ok = false,
                    }
                }
                ok.then(|| (v, self.node_loc(i, &ip)))
            }
        };
        let ((mass, mass_loc), (inertia, inertia_loc)) = (mass?, inertia?);
        Some(RawInertial {
            origin: origin?,
            mass,
            inertia,
            mass_loc,
            inertia_loc,
        })
    }

    fn joint(&mut self, node: Node<'_, '_>) -> Option<RawJoint> {
        let name = self.required_attr(node, "/robot/joint", "name")?;
        let path = format!("/robot/joint[@name='{}']", clip(&name));
        let loc = self.node_loc(node, &path);
        self.unknown_children(node, &path, JOINT_CHILDREN);
        let kind_loc = self.attr_loc(node, &path, "type");
        let kind = match self.required_attr(node, &path, "type")?.as_str() {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            t @ ("floating" | "planar") => {
                self.error(
                    &kind_loc,
                    format!("joint type `{t}` is not supported"),
                    Some(
                        "robot-energy models serial arms: every joint is revolute, continuous, \
                         prismatic or fixed (a mobile base is not part of the arm)"
                            .into(),
                    ),
                );
                return None;
            }
            t => {
                self.error(
                    &kind_loc,
                    format!("unknown joint type `{}`", clip(t)),
                    Some(suggestion(t, JOINT_TYPES, "joint types")),
                );
                return None;
            }
        };
        if let Some(m) = child(node, "mimic") {
            let l = self.node_loc(m, &format!("{path}/mimic"));
            self.error(
                &l,
                "mimic joints are not supported".into(),
                Some(
                    "a joint that follows another is not an independent degree of freedom; \
                     make it fixed (e.g. a gripper finger) or remove the <mimic>"
                        .into(),
                ),
            );
            return None;
        }
        let link_ref = |r: &mut Self, tag: &str| -> Option<(String, Loc)> {
            let p = format!("{path}/{tag}");
            match child(node, tag) {
                None => {
                    r.error(
                        &loc,
                        format!("<joint> has no <{tag}>"),
                        Some(format!("write <{tag} link=\"...\"/>")),
                    );
                    None
                }
                Some(c) => {
                    let l = r.attr_loc(c, &p, "link");
                    r.required_attr(c, &p, "link").map(|n| (n, l))
                }
            }
        };
        let parent = link_ref(self, "parent");
        let child_ = link_ref(self, "child");
        let origin = self.origin(node, &path);
        let (axis, axis_loc) = match child(node, "axis") {
            None => ([1.0, 0.0, 0.0], loc.clone()),
            Some(a) => {
                let ap = format!("{path}/axis");
                let l = self.attr_loc(a, &ap, "xyz");
                let v = self.vec3(a, &ap, "xyz", [1.0, 0.0, 0.0]);
                (v.unwrap_or([1.0, 0.0, 0.0]), l)
            }
        };
        let limit = match child(node, "limit") {
            None => None,
            Some(l) => {
                let lp = format!("{path}/limit");
                let lower = self.number(l, &lp, "lower");
                let upper = self.number(l, &lp, "upper");
                let velocity = self.number(l, &lp, "velocity");
                let effort = self.number(l, &lp, "effort");
                Some(RawLimit {
                    lower: lower?,
                    upper: upper?,
                    velocity: velocity?,
                    effort: effort?,
                    loc: self.node_loc(l, &lp),
                })
            }
        };
        let ((parent, parent_loc), (child, child_loc)) = (parent?, child_?);
        Some(RawJoint {
            name,
            loc,
            kind,
            kind_loc,
            parent,
            parent_loc,
            child,
            child_loc,
            origin: origin?,
            axis,
            axis_loc,
            limit,
        })
    }
}

/// The first child element named `tag`.
fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag)
}

/// A finite decimal number (`inf`, `nan` and hexadecimal are refused).
pub(crate) fn parse_number(s: &str) -> Option<f64> {
    let t = s.trim();
    let plain = !t.is_empty()
        && t.chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | 'e' | 'E'));
    t.parse::<f64>().ok().filter(|x| plain && x.is_finite())
}

/// Reads the URDF `text` of `file`. Returns every problem found, in file order.
pub(crate) fn read(text: &str, file: &str) -> Result<RawUrdf, Vec<SpecError>> {
    let source = Source { file, text };
    let doc = match Document::parse(text) {
        Ok(d) => d,
        Err(e) => {
            let p = e.pos();
            return Err(vec![SpecError::at(
                &source,
                Span::new(p.row as usize, p.col as usize, 1),
                "",
                format!("URDF is not well-formed XML: {e}"),
                Some("a URDF file is XML with a <robot> root element".into()),
            )]);
        }
    };
    let mut r = Reader {
        doc: &doc,
        source,
        errors: Vec::new(),
    };
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        let loc = r.node_loc(root, &format!("/{}", root.tag_name().name()));
        r.error(
            &loc,
            format!(
                "the root element is <{}>, not <robot>",
                clip(root.tag_name().name())
            ),
            Some(
                "a URDF file has one <robot name=\"...\"> element holding its links and joints"
                    .into(),
            ),
        );
        return Err(r.errors);
    }
    let name = r.required_attr(root, "/robot", "name").unwrap_or_default();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for c in root.children().filter(Node::is_element) {
        match c.tag_name().name() {
            "link" => links.extend(r.link(c)),
            "joint" => joints.extend(r.joint(c)),
            // Materials, transmissions, simulator and other extension elements describe
            // nothing robot-energy uses.
            _ => {}
        }
    }
    if r.errors.is_empty() {
        Ok(RawUrdf {
            name,
            links,
            joints,
        })
    } else {
        r.errors.sort_by_key(|e| (e.line, e.column));
        Err(r.errors)
    }
}
