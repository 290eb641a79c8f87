//! Exact forward-mode differentiation on the arena.

use super::{Arena, Id, Node};

impl Arena {
    /// `d outputs / d q_j`: the exact partial derivatives with respect to joint `j`'s
    /// coordinate (only `Sin(j)`, `Cos(j)` and `Travel(j)` depend on it; variables are
    /// independent of it).
    pub fn diff(&mut self, outputs: &[Id], j: u32) -> Vec<Id> {
        let mut tangent = |arena: &mut Arena, node: Node| -> Option<Id> {
            match node {
                Node::Sin(k) if k == j => Some(arena.cos(k)),
                Node::Cos(k) if k == j => {
                    let s = arena.sin(k);
                    Some(arena.neg(s))
                }
                Node::Travel(k) if k == j => Some(arena.constant(1.0)),
                _ => None,
            }
        };
        self.forward(outputs, &mut tangent)
    }

    /// `d outputs / d Var(k)`: the exact partial derivatives with respect to input variable
    /// `k` (for example a joint speed); the joint coordinates are independent of it.
    pub fn diff_var(&mut self, outputs: &[Id], k: u32) -> Vec<Id> {
        let mut tangent = |arena: &mut Arena, node: Node| -> Option<Id> {
            match node {
                Node::Var(v) if v == k => Some(arena.constant(1.0)),
                _ => None,
            }
        };
        self.forward(outputs, &mut tangent)
    }

    /// The directional derivative `sum_j d outputs / d q_j * rate[j]` (for example the
    /// time derivative along joint speeds `rate = qd`). `rate[j] = None` means joint `j` does
    /// not move.
    pub fn diff_dir(&mut self, outputs: &[Id], rate: &[Option<Id>]) -> Vec<Id> {
        let rate = rate.to_vec();
        let mut tangent = |arena: &mut Arena, node: Node| -> Option<Id> {
            match node {
                Node::Sin(k) => {
                    let r = (*rate.get(k as usize)?)?;
                    let c = arena.cos(k);
                    Some(arena.mul(c, r))
                }
                Node::Cos(k) => {
                    let r = (*rate.get(k as usize)?)?;
                    let s = arena.sin(k);
                    let m = arena.mul(s, r);
                    Some(arena.neg(m))
                }
                Node::Travel(k) => *rate.get(k as usize)?,
                _ => None,
            }
        };
        self.forward(outputs, &mut tangent)
    }

    /// Forward-mode differentiation over the cone of `outputs`, in evaluation order. `leaf`
    /// gives the tangent of a leaf (`None` for zero).
    fn forward(
        &mut self,
        outputs: &[Id],
        leaf: &mut dyn FnMut(&mut Arena, Node) -> Option<Id>,
    ) -> Vec<Id> {
        let end = outputs.iter().map(|o| o.index() + 1).max().unwrap_or(0);
        let mark = self.reachable(outputs);
        // `None` is a zero tangent; keeping it out of the arena avoids touching dead branches.
        let mut d: Vec<Option<Id>> = vec![None; end];
        for i in 0..end {
            if !mark[i] {
                continue;
            }
            let node = self.nodes[i];
            d[i] = match node {
                Node::Const(_) | Node::Var(_) | Node::Sin(_) | Node::Cos(_) | Node::Travel(_) => {
                    leaf(self, node)
                }
                Node::Neg(a) => d[a.index()].map(|da| self.neg(da)),
                Node::Add(a, b) => match (d[a.index()], d[b.index()]) {
                    (None, None) => None,
                    (Some(x), None) | (None, Some(x)) => Some(x),
                    (Some(x), Some(y)) => Some(self.sum(x, y)),
                },
                Node::Mul(a, b) => {
                    let l = d[a.index()].map(|da| self.mul(da, b));
                    let r = d[b.index()].map(|db| self.mul(a, db));
                    match (l, r) {
                        (None, None) => None,
                        (Some(x), None) | (None, Some(x)) => Some(x),
                        (Some(x), Some(y)) => Some(self.sum(x, y)),
                    }
                }
                Node::Div(a, b) => {
                    // (a/b)' = a'/b - (a/b) b'/b
                    let q = Id(i as u32);
                    let l = d[a.index()].map(|da| self.div(da, b));
                    let r = d[b.index()].map(|db| {
                        let t = self.mul(q, db);
                        let t = self.div(t, b);
                        self.neg(t)
                    });
                    match (l, r) {
                        (None, None) => None,
                        (Some(x), None) | (None, Some(x)) => Some(x),
                        (Some(x), Some(y)) => Some(self.sum(x, y)),
                    }
                }
            };
            if let Some(t) = d[i]
                && self.is_const(t, 0.0)
            {
                d[i] = None;
            }
        }
        outputs
            .iter()
            .map(|o| d[o.index()].unwrap_or_else(|| self.constant(0.0)))
            .collect()
    }
}
