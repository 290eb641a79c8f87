//! The symbolic engine: a hash-consed expression arena.
//!
//! Every expression lives in one [`Arena`] as a node of a directed acyclic graph. Nodes are
//! stored children before parents, so the node vector is itself an evaluation order, and
//! [`Arena::add`] looks every new node up in a memo first: structurally equal subterms are one
//! node, which makes common-subexpression elimination across all outputs of a function a
//! by-product of construction. `add` also folds constants, puts the operands of commutative
//! operations in a canonical order, and applies the rewrites that matter for rigid-body
//! dynamics (`0 x`, `1 x`, `x + 0`, `x - x`, `--x`, products of constants, like terms
//! `a x + b x`, and `sin^2 + cos^2 = 1` of one joint angle).
//!
//! Leaves are constants, input variables ([`Node::Var`], whose meaning the caller keeps in
//! its own table), the sine and cosine of each revolute joint's angle ([`Node::Sin`],
//! [`Node::Cos`]) and the travel of each prismatic joint ([`Node::Travel`]): a joint's
//! `sin`/`cos` pair is one shared leaf pair, so all outputs share one `sin_cos` call per
//! joint. Differentiation with respect to joint coordinates is exact ([`Arena::diff`],
//! [`Arena::diff_dir`]).

mod diff;
mod ops;

pub use ops::OpCount;

use std::collections::HashMap;
use std::fmt::Write as _;

/// Index of a node in an [`Arena`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

impl Id {
    /// The node's position in the arena's evaluation order.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One node of the expression graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant, stored as its bit pattern (never NaN, never `-0.0`).
    Const(u64),
    /// Input variable number `k`; the caller gives it a meaning.
    Var(u32),
    /// `sin(theta_j)` of joint `j`'s angle.
    Sin(u32),
    /// `cos(theta_j)` of joint `j`'s angle.
    Cos(u32),
    /// The coordinate `q_j` itself (plus its offset) of joint `j`: a prismatic joint's
    /// travel, m.
    Travel(u32),
    /// `a + b`.
    Add(Id, Id),
    /// `a * b`.
    Mul(Id, Id),
    /// `a / b`.
    Div(Id, Id),
    /// `-a`.
    Neg(Id),
}

impl Node {
    /// The constant's value, if this is a constant.
    pub fn as_const(&self) -> Option<f64> {
        match *self {
            Node::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }

    /// The node's operands.
    pub fn children(&self) -> impl Iterator<Item = Id> {
        let (a, b) = match *self {
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => (Some(a), Some(b)),
            Node::Neg(a) => (Some(a), None),
            _ => (None, None),
        };
        a.into_iter().chain(b)
    }
}

/// The name a derivation gives a node it builds, for the code generator: an identifier
/// (`w3_x`: the x component of joint frame 3's angular velocity) and a note for the group
/// of names it belongs to (`joint 3 (a4): outward pass`), emitted as a comment.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Name {
    /// A Rust identifier, unique within one pass of the derivation.
    pub ident: Box<str>,
    /// What the group of names this one belongs to computes.
    pub note: std::sync::Arc<str>,
}

/// The hash-consed expression arena (see the module documentation).
#[derive(Clone, Debug, Default)]
pub struct Arena {
    nodes: Vec<Node>,
    memo: HashMap<Node, Id>,
    names: HashMap<Id, Name>,
}

impl Arena {
    /// An empty arena.
    pub fn new() -> Arena {
        Arena::default()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the arena has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node `id`.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    /// Names node `id` (see [`Name`]) unless it already has a name (the first derivation to
    /// build a node names it) or is a leaf (constants, inputs and joint sines and cosines
    /// have fixed spellings).
    pub fn set_name(&mut self, id: Id, ident: &str, note: &std::sync::Arc<str>) {
        if matches!(
            self.node(id),
            Node::Const(_) | Node::Var(_) | Node::Sin(_) | Node::Cos(_) | Node::Travel(_)
        ) {
            return;
        }
        self.names.entry(id).or_insert_with(|| Name {
            ident: ident.into(),
            note: note.clone(),
        });
    }

    /// The name of node `id`, if the derivation gave it one.
    pub fn name(&self, id: Id) -> Option<&Name> {
        self.names.get(&id)
    }

    /// The constant value of `id`, if it is a constant.
    pub fn const_value(&self, id: Id) -> Option<f64> {
        self.node(id).as_const()
    }

    /// True when `id` is the constant `v`.
    pub fn is_const(&self, id: Id, v: f64) -> bool {
        self.const_value(id) == Some(v)
    }

    /// Inserts `node` as it is (no rewriting), or returns the equal node already present.
    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("expression arena overflow"));
        self.nodes.push(node);
        self.memo.insert(node, id);
        id
    }

    /// Adds `node` with constant folding, canonical operand order and the rewrites of the
    /// module documentation; returns the (possibly pre-existing, possibly simpler) node.
    pub fn add(&mut self, node: Node) -> Id {
        match node {
            Node::Const(bits) => self.constant(f64::from_bits(bits)),
            Node::Add(a, b) => self.sum(a, b),
            Node::Mul(a, b) => self.mul(a, b),
            Node::Div(a, b) => self.div(a, b),
            Node::Neg(a) => self.neg(a),
            leaf => self.intern(leaf),
        }
    }

    /// The constant `v` (`-0.0` is stored as `0.0`; `v` must not be NaN).
    pub fn constant(&mut self, v: f64) -> Id {
        debug_assert!(!v.is_nan(), "NaN constant in an expression");
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// Input variable `k`.
    pub fn var(&mut self, k: u32) -> Id {
        self.intern(Node::Var(k))
    }

    /// `sin(theta_j)`.
    pub fn sin(&mut self, j: u32) -> Id {
        self.intern(Node::Sin(j))
    }

    /// `cos(theta_j)`.
    pub fn cos(&mut self, j: u32) -> Id {
        self.intern(Node::Cos(j))
    }

    /// The coordinate `q_j` of joint `j` (a prismatic joint's travel).
    pub fn travel(&mut self, j: u32) -> Id {
        self.intern(Node::Travel(j))
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(_) => {
                let v = -self.const_value(a).unwrap();
                self.constant(v)
            }
            Node::Neg(x) => x,
            // Keep signs in the constant factor so that `-(c x)` and `(-c) x` are one node.
            Node::Mul(c, x) if self.const_value(c).is_some() => {
                let v = -self.const_value(c).unwrap();
                let c = self.constant(v);
                self.mul(c, x)
            }
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// Splits `a` into a constant factor and the rest: `a = c * rest`.
    fn split_coeff(&self, a: Id) -> (f64, Option<Id>) {
        match self.node(a) {
            Node::Const(b) => (f64::from_bits(b), None),
            Node::Mul(c, x) if self.const_value(c).is_some() => {
                (self.const_value(c).unwrap(), Some(x))
            }
            Node::Neg(x) => (-1.0, Some(x)),
            _ => (1.0, Some(a)),
        }
    }

    /// `c * x` for a constant `c` (folded).
    fn scale(&mut self, c: f64, x: Id) -> Id {
        let c = self.constant(c);
        self.mul(c, x)
    }

    /// If `a` is `k * sin_j^2` (or `cos_j^2`), returns `(k, j, is_sin)` with `k` an expression.
    fn trig_square(&mut self, a: Id) -> Option<(Id, u32, bool)> {
        let square = |arena: &Arena, x: Id| match arena.node(x) {
            Node::Mul(p, q) if p == q => match arena.node(p) {
                Node::Sin(j) => Some((j, true)),
                Node::Cos(j) => Some((j, false)),
                _ => None,
            },
            _ => None,
        };
        if let Some((j, s)) = square(self, a) {
            let one = self.constant(1.0);
            return Some((one, j, s));
        }
        if let Node::Mul(k, x) = self.node(a) {
            if let Some((j, s)) = square(self, x) {
                return Some((k, j, s));
            }
            if let Some((j, s)) = square(self, k) {
                return Some((x, j, s));
            }
        }
        None
    }

    /// `a + b`.
    pub fn sum(&mut self, a: Id, b: Id) -> Id {
        if self.is_const(a, 0.0) {
            return b;
        }
        if self.is_const(b, 0.0) {
            return a;
        }
        if let (Some(x), Some(y)) = (self.const_value(a), self.const_value(b)) {
            return self.constant(x + y);
        }
        // Like terms: c1 x + c2 x = (c1 + c2) x (covers x - x and x + x).
        let (ca, ra) = self.split_coeff(a);
        let (cb, rb) = self.split_coeff(b);
        if let Some(r) = ra
            && ra == rb
        {
            return self.scale(ca + cb, r);
        }
        if let (Node::Neg(x), Node::Neg(y)) = (self.node(a), self.node(b)) {
            let s = self.sum(x, y);
            return self.neg(s);
        }
        // k sin^2 + k cos^2 = k, for one joint angle.
        if let (Some((ka, ja, sa)), Some((kb, jb, sb))) = (self.trig_square(a), self.trig_square(b))
            && ja == jb
            && sa != sb
            && ka == kb
        {
            return ka;
        }
        let (a, b) = self.order(a, b);
        self.intern(Node::Add(a, b))
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.sum(a, nb)
    }

    /// `a * b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        let (a, b) = self.order(a, b);
        if let Some(x) = self.const_value(a) {
            if x == 0.0 {
                return a;
            }
            if x == 1.0 {
                return b;
            }
            if let Some(y) = self.const_value(b) {
                return self.constant(x * y);
            }
            if x == -1.0 {
                return self.neg(b);
            }
            match self.node(b) {
                // c1 (c2 y) = (c1 c2) y
                Node::Mul(c, y) if self.const_value(c).is_some() => {
                    let v = x * self.const_value(c).unwrap();
                    return self.scale(v, y);
                }
                Node::Neg(y) => return self.scale(-x, y),
                _ => {}
            }
            return self.intern(Node::Mul(a, b));
        }
        // Pull constant factors and signs out so that equal products meet in the memo.
        let (ca, ra) = self.split_coeff(a);
        let (cb, rb) = self.split_coeff(b);
        if ca != 1.0 || cb != 1.0 {
            let (ra, rb) = (ra.unwrap(), rb.unwrap());
            let p = self.mul(ra, rb);
            return self.scale(ca * cb, p);
        }
        self.intern(Node::Mul(a, b))
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if self.is_const(b, 1.0) {
            return a;
        }
        if self.is_const(a, 0.0) {
            return a;
        }
        if let (Some(x), Some(y)) = (self.const_value(a), self.const_value(b))
            && y != 0.0
        {
            return self.constant(x / y);
        }
        self.intern(Node::Div(a, b))
    }

    /// Canonical order of commutative operands: constants first, then by node index.
    fn order(&self, a: Id, b: Id) -> (Id, Id) {
        let ka = (self.const_value(a).is_none(), a);
        let kb = (self.const_value(b).is_none(), b);
        if ka <= kb { (a, b) } else { (b, a) }
    }

    /// The sum of `terms` (zero when empty), as a balanced tree so that equal prefixes are
    /// not required for sharing and the expression depth stays logarithmic.
    pub fn sum_all(&mut self, terms: &[Id]) -> Id {
        match terms.len() {
            0 => self.constant(0.0),
            1 => terms[0],
            n => {
                let (l, r) = terms.split_at(n / 2);
                let l = self.sum_all(l);
                let r = self.sum_all(r);
                self.sum(l, r)
            }
        }
    }

    /// Which nodes the `outputs` reach, as a mask over the arena.
    pub fn reachable(&self, outputs: &[Id]) -> Vec<bool> {
        let mut mark = vec![false; self.nodes.len()];
        for o in outputs {
            mark[o.index()] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if mark[i] {
                for c in self.nodes[i].children() {
                    mark[c.index()] = true;
                }
            }
        }
        mark
    }

    /// How often each node is used by the reachable part of `outputs`: once per parent
    /// operand and once per appearance in `outputs`.
    pub fn use_counts(&self, outputs: &[Id]) -> Vec<u32> {
        let mark = self.reachable(outputs);
        let mut uses = vec![0u32; self.nodes.len()];
        for (i, node) in self.nodes.iter().enumerate() {
            if mark[i] {
                for c in node.children() {
                    uses[c.index()] += 1;
                }
            }
        }
        for o in outputs {
            uses[o.index()] += 1;
        }
        uses
    }

    /// Evaluates `outputs`. `var(k)` gives input `k`, `angle(j)` joint `j`'s coordinate with
    /// its offset (the angle `theta_j`, or the travel of a prismatic joint).
    pub fn eval(
        &self,
        outputs: &[Id],
        var: &dyn Fn(u32) -> f64,
        angle: &dyn Fn(u32) -> f64,
    ) -> Vec<f64> {
        let end = outputs.iter().map(|o| o.index() + 1).max().unwrap_or(0);
        let mark = self.reachable(outputs);
        let mut val = vec![0.0; end];
        for i in 0..end {
            if !mark[i] {
                continue;
            }
            val[i] = match self.nodes[i] {
                Node::Const(b) => f64::from_bits(b),
                Node::Var(k) => var(k),
                Node::Sin(j) => angle(j).sin(),
                Node::Cos(j) => angle(j).cos(),
                Node::Travel(j) => angle(j),
                Node::Add(a, b) => val[a.index()] + val[b.index()],
                Node::Mul(a, b) => val[a.index()] * val[b.index()],
                Node::Div(a, b) => val[a.index()] / val[b.index()],
                Node::Neg(a) => -val[a.index()],
            };
        }
        outputs.iter().map(|o| val[o.index()]).collect()
    }

    /// The canonical printed form of `id` as a fully parenthesised tree (`v3` for a
    /// variable, `s1`/`c1` for the sine/cosine of joint 1, `q1` for its travel). Exponential in the worst case:
    /// meant for tests and small expressions.
    pub fn print(&self, id: Id) -> String {
        let mut s = String::new();
        self.print_into(id, &mut s);
        s
    }

    fn print_into(&self, id: Id, s: &mut String) {
        match self.node(id) {
            Node::Const(b) => {
                let _ = write!(s, "{:?}", f64::from_bits(b));
            }
            Node::Var(k) => {
                let _ = write!(s, "v{k}");
            }
            Node::Sin(j) => {
                let _ = write!(s, "s{j}");
            }
            Node::Cos(j) => {
                let _ = write!(s, "c{j}");
            }
            Node::Travel(j) => {
                let _ = write!(s, "q{j}");
            }
            Node::Add(a, b) => self.print_bin(a, "+", b, s),
            Node::Mul(a, b) => self.print_bin(a, "*", b, s),
            Node::Div(a, b) => self.print_bin(a, "/", b, s),
            Node::Neg(a) => {
                s.push_str("-(");
                self.print_into(a, s);
                s.push(')');
            }
        }
    }

    fn print_bin(&self, a: Id, op: &str, b: Id, s: &mut String) {
        s.push('(');
        self.print_into(a, s);
        let _ = write!(s, " {op} ");
        self.print_into(b, s);
        s.push(')');
    }
}

#[cfg(test)]
mod tests;
