//! The body of one generated function: `let` bindings for its shared nodes, then its outputs.

use std::collections::{BTreeSet, HashSet};

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use robot_spec::derive::{Dynamics, Input, PmsmInput};
use robot_spec::sym::{Id, Node};

use crate::literal::lit;

/// Precedence of an emitted expression: 1 sum, 2 product, 3 unary, 4 atom.
type Prec = u8;

/// One function's emission state. A node used more than once is bound to a `let`, named as
/// the derivation named it (`w3_x`, `f3_z`, ...: see `robot_spec::derive`) or, if unnamed,
/// `x1, x2, ...` numbered in order within this function, so that a change to one function
/// renumbers nothing elsewhere. Nodes used once are inlined.
pub(crate) struct FunctionBody<'a> {
    dy: &'a Dynamics,
    uses: Vec<u32>,
    bound: Vec<Option<Ident>>,
}

impl<'a> FunctionBody<'a> {
    pub(crate) fn new(dy: &'a Dynamics, outputs: &[Id]) -> FunctionBody<'a> {
        let uses = dy.arena.emission_uses(outputs);
        FunctionBody {
            dy,
            bound: vec![None; uses.len()],
            uses,
        }
    }

    /// `(tokens, precedence)` of node `id`.
    fn expr(&self, id: Id) -> (TokenStream, Prec) {
        let a = &self.dy.arena;
        if let Some(x) = &self.bound[id.index()] {
            return (quote!(#x), 4);
        }
        match a.node(id) {
            Node::Const(_) => {
                let v = a.const_value(id).unwrap_or(0.0);
                (lit(v), if v < 0.0 { 3 } else { 4 })
            }
            Node::Var(k) => (var_tokens(k, self.dy.dof), 4),
            Node::Sin(j) => {
                let s = format_ident!("s{}", j);
                (quote!(#s), 4)
            }
            Node::Cos(j) => {
                let c = format_ident!("c{}", j);
                (quote!(#c), 4)
            }
            Node::Travel(j) => {
                let idx = Literal::usize_unsuffixed(j as usize);
                match self.dy.offsets.get(j as usize).copied().unwrap_or(0.0) {
                    0.0 => (quote!(q[#idx]), 4),
                    off => {
                        let o = lit(off);
                        (quote!((q[#idx] + #o)), 4)
                    }
                }
            }
            Node::Neg(x) => {
                let x = self.operand(x, 3, false);
                (quote!(-#x), 3)
            }
            Node::Add(x, y) => {
                // `x + (-z)` is emitted `x - z`; a term with a negative constant factor is
                // `x - c z` rather than `x + -c z`. Both are exact rewrites in IEEE 754 (negation
                // is exact and `a + (-b)` is `a - b`), so the value is the graph's.
                if let Some(z) = self.negated(y) {
                    self.subtraction(x, z)
                } else if let Some(z) = self.negated(x) {
                    self.subtraction(y, z)
                } else {
                    self.binary(x, quote!(+), y, 1)
                }
            }
            Node::Mul(x, y) => self.binary(x, quote!(*), y, 2),
            Node::Div(x, y) => self.binary(x, quote!(/), y, 2),
        }
    }

    /// If `id` is emitted inline as the negation of something, that something: `Neg(z)`,
    /// a negative constant, or a product with a negative constant factor.
    fn negated(&self, id: Id) -> Option<Negated> {
        let a = &self.dy.arena;
        // A negation under a sum is never computed on its own (see `Arena::emission_uses`),
        // bound or not; the other forms only when they are inlined here.
        if let Node::Neg(z) = a.node(id) {
            return Some(Negated::Node(z));
        }
        if self.bound[id.index()].is_some() {
            return None;
        }
        match a.node(id) {
            Node::Const(_) => {
                let v = a.const_value(id)?;
                (v < 0.0).then_some(Negated::Const(-v))
            }
            Node::Mul(c, z) => {
                let v = a.const_value(c)?;
                (v < 0.0).then_some(Negated::Scaled(-v, z))
            }
            _ => None,
        }
    }

    /// `x - z` for the negated term `z`.
    fn subtraction(&self, x: Id, z: Negated) -> (TokenStream, Prec) {
        let l = self.operand(x, 1, false);
        let r = match z {
            Negated::Node(z) => self.operand(z, 1, true),
            Negated::Const(v) => lit(v),
            Negated::Scaled(v, z) => {
                let c = lit(v);
                let z = self.operand(z, 2, true);
                quote!(#c * #z)
            }
        };
        (quote!(#l - #r), 1)
    }

    /// An operand of an operator of precedence `p`: parenthesised when it binds less
    /// tightly, and on the right also when it binds equally, so the evaluation order of the
    /// emitted code is exactly the expression graph's (floating point is not associative).
    fn operand(&self, id: Id, p: Prec, right: bool) -> TokenStream {
        let (t, q) = self.expr(id);
        if q < p || (right && q == p) {
            quote!((#t))
        } else {
            t
        }
    }

    fn binary(&self, x: Id, op: TokenStream, y: Id, p: Prec) -> (TokenStream, Prec) {
        let l = self.operand(x, p, false);
        let r = self.operand(y, p, true);
        (quote!(#l #op #r), p)
    }

    /// The `let` bindings of the function: `sin_cos` of each joint angle used, then one `let`
    /// per node used more than once (in evaluation order), with a doc comment wherever the
    /// derivation's note for the named nodes changes (`joint 3 (a4): outward pass`).
    pub(crate) fn lets(&mut self, core: &TokenStream) -> TokenStream {
        let a = &self.dy.arena;
        let mut angles = BTreeSet::new();
        for (i, &u) in self.uses.iter().enumerate() {
            if u > 0
                && let Node::Sin(j) | Node::Cos(j) = a.node(Id(i as u32))
            {
                angles.insert(j);
            }
        }
        let mut out = TokenStream::new();
        for j in angles {
            let (s, c) = (format_ident!("s{}", j), format_ident!("c{}", j));
            let idx = Literal::usize_unsuffixed(j as usize);
            let off = self.dy.offsets.get(j as usize).copied().unwrap_or(0.0);
            let angle = if off == 0.0 {
                quote!(q[#idx])
            } else if off < 0.0 {
                let o = lit(-off);
                quote!(q[#idx] - #o)
            } else {
                let o = lit(off);
                quote!(q[#idx] + #o)
            };
            out.extend(quote!(let (#s, #c) = #core::__private::sin_cos(#angle);));
        }
        let mut taken = HashSet::new();
        let mut next = 1usize;
        let mut note: Option<&str> = None;
        for i in 0..self.uses.len() {
            let id = Id(i as u32);
            let compound = !matches!(
                a.node(id),
                Node::Const(_) | Node::Var(_) | Node::Sin(_) | Node::Cos(_) | Node::Travel(_)
            );
            if !compound || self.uses[i] <= 1 {
                continue;
            }
            let (t, _) = self.expr(id);
            let named = a.name(id).filter(|n| !taken.contains(&*n.ident));
            let x = match named {
                Some(n) => {
                    if note != Some(&*n.note) {
                        let doc = format!(" {}", n.note);
                        out.extend(quote!(#[doc = #doc]));
                        note = Some(&*n.note);
                    }
                    taken.insert(n.ident.to_string());
                    Ident::new(&n.ident, Span::call_site())
                }
                None => {
                    let x = format_ident!("x{}", next);
                    next += 1;
                    x
                }
            };
            out.extend(quote!(let #x = #t;));
            self.bound[i] = Some(x);
        }
        out
    }

    /// The tokens of output `id` (after [`FunctionBody::lets`]).
    pub(crate) fn output(&self, id: Id) -> TokenStream {
        self.expr(id).0
    }
}

/// A term emitted as the negation of something (see [`FunctionBody::negated`]).
#[derive(Clone, Copy)]
enum Negated {
    Node(Id),
    Const(f64),
    Scaled(f64, Id),
}

/// How a variable of the derived expressions is spelled in the generated function.
fn var_tokens(k: u32, n: usize) -> TokenStream {
    match Input::from_var(k, n) {
        Some(Input::Qd(i)) => {
            let i = Literal::usize_unsuffixed(i);
            quote!(qd[#i])
        }
        Some(Input::Qdd(i)) => {
            let i = Literal::usize_unsuffixed(i);
            quote!(qdd[#i])
        }
        Some(Input::PayloadMass) => quote!(payload.mass),
        Some(Input::PayloadCom(i)) => {
            let i = Literal::usize_unsuffixed(i);
            quote!(payload.com[#i])
        }
        Some(Input::PayloadInertia(i)) => {
            let f = format_ident!("{}", ["xx", "yy", "zz", "xy", "xz", "yz"][i]);
            quote!(payload.inertia.#f)
        }
        Some(Input::Pmsm(p)) => match p {
            PmsmInput::Id => quote!(state.i_d),
            PmsmInput::Iq => quote!(state.i_q),
            PmsmInput::Ud => quote!(u_d),
            PmsmInput::Uq => quote!(u_q),
            PmsmInput::Wm => quote!(w_m),
            PmsmInput::DId => quote!(di_d),
            PmsmInput::DIq => quote!(di_q),
        },
        // Not produced by `derive`; spelled so that it cannot compile silently.
        None => quote!(::core::compile_error!("internal: unknown input")),
    }
}

/// Lets and the output expressions of one function.
pub(crate) fn function(
    dy: &Dynamics,
    outputs: &[Id],
    core: &TokenStream,
) -> (TokenStream, Vec<TokenStream>) {
    let mut body = FunctionBody::new(dy, outputs);
    let lets = body.lets(core);
    let outs = outputs.iter().map(|&o| body.output(o)).collect();
    (lets, outs)
}

/// Row-major outputs as a `rows x cols` nested array literal.
pub(crate) fn matrix(outs: &[TokenStream], rows: usize, cols: usize) -> TokenStream {
    let rows = (0..rows).map(|r| {
        let row = &outs[r * cols..(r + 1) * cols];
        quote!([#(#row),*])
    });
    quote!([#(#rows),*])
}
