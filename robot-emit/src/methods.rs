//! The inherent functions of the generated type: one [`Method`] per function, so that the
//! real type and the skeleton emitted after an error ([`crate::skeleton`]) have the same
//! signatures.

use proc_macro2::{Literal, TokenStream};
use quote::quote;
use robot_spec::derive::Dynamics;

use crate::Ctx;
use crate::body::{function, matrix};

/// The inherent functions of a generated robot type, in emission order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Function {
    MassMatrix,
    MassMatrixWithRotors,
    CoriolisMatrix,
    Gravity,
    InverseDynamics,
    ForwardKinematics,
    TcpPosition,
    TcpVelocity,
    InverseDynamicsAndTcpVelocity,
    MassMatrixAndInverseDynamics,
    InverseDynamicsDerivatives,
    PmsmDerivatives,
    PmsmVoltages,
    Regressor,
}

/// One inherent function: its doc and signature (`pub fn ... -> ...`), and the zero value
/// of its return type (the skeleton's body).
pub(crate) struct Method {
    pub(crate) function: Function,
    sig: TokenStream,
    zero: TokenStream,
}

impl Method {
    /// A function from its signature and the skeleton's body.
    pub(crate) fn new(function: Function, sig: TokenStream, zero: TokenStream) -> Method {
        Method {
            function,
            sig,
            zero,
        }
    }

    /// The function with `body`.
    pub(crate) fn with_body(&self, body: TokenStream) -> TokenStream {
        let sig = &self.sig;
        quote!(#sig { #body })
    }

    /// The function returning zeros (or `None`): the skeleton's body.
    pub(crate) fn zero(&self) -> TokenStream {
        self.with_body(self.zero.clone())
    }
}

/// The signatures of every inherent function, in emission order, for `len` joints (a
/// literal, or `N` in a skeleton generic over the joint count, whose functions then declare
/// `<const N: usize>`).
pub(crate) fn signatures(ctx: &Ctx, generic: bool) -> Vec<Method> {
    let core = &ctx.core;
    let nn = if generic {
        quote!(N)
    } else {
        let l = &ctx.nn;
        quote!(#l)
    };
    let g = if generic {
        quote!(<const N: usize>)
    } else {
        TokenStream::new()
    };
    let square = quote!([[0.0; #nn]; #nn]);
    let vector = quote!([0.0; #nn]);
    let none = quote!(::core::option::Option::None);
    let m = |function, sig: TokenStream, zero: &TokenStream| Method {
        function,
        sig,
        zero: zero.clone(),
    };
    vec![
        m(
            Function::MassMatrix,
            quote!(
                /// Inertia matrix `B(q)` of the arm with `payload` on the last frame, kg m^2 (rotor
                /// inertia not included: see [`Self::mass_matrix_with_rotors`]).
                #[inline]
                pub fn mass_matrix #g (&self, q: &[f64; #nn], payload: &#core::Payload) -> [[f64; #nn]; #nn]
            ),
            &square,
        ),
        m(
            Function::MassMatrixWithRotors,
            quote!(
                /// `B(q) + diag(N^2 Jm)`: the inertia seen from the joints with the rotors (see
                /// [`Self::ROTOR_INERTIA`]).
                #[inline]
                pub fn mass_matrix_with_rotors #g (&self, q: &[f64; #nn], payload: &#core::Payload) -> [[f64; #nn]; #nn]
            ),
            &square,
        ),
        m(
            Function::CoriolisMatrix,
            quote!(
                /// Christoffel-form Coriolis/centrifugal matrix `C(q, qd)`,
                /// `C_ij = sum_k 1/2 (dB_ij/dq_k + dB_ik/dq_j - dB_jk/dq_i) qd_k`, N m s.
                #[inline]
                pub fn coriolis_matrix #g (&self, q: &[f64; #nn], qd: &[f64; #nn], payload: &#core::Payload) -> [[f64; #nn]; #nn]
            ),
            &square,
        ),
        m(
            Function::Gravity,
            quote!(
                /// Gravity torques `g(q) = dE_p/dq`, N m.
                #[inline]
                pub fn gravity #g (&self, q: &[f64; #nn], payload: &#core::Payload) -> [f64; #nn]
            ),
            &vector,
        ),
        m(
            Function::InverseDynamics,
            quote!(
                /// Inverse dynamics `tau = B(q) qdd + C(q, qd) qd + g(q)` of the arm, N m
                /// (recursive Newton-Euler, unrolled).
                #[inline]
                pub fn inverse_dynamics #g (&self, q: &[f64; #nn], qd: &[f64; #nn], qdd: &[f64; #nn], payload: &#core::Payload) -> [f64; #nn]
            ),
            &vector,
        ),
        m(
            Function::ForwardKinematics,
            quote!(
                /// `T_0n(q)`: the last DH frame in the base frame, homogeneous, row-major, m.
                #[inline]
                pub fn forward_kinematics #g (&self, q: &[f64; #nn]) -> [[f64; 4]; 4]
            ),
            &quote!([[0.0; 4]; 4]),
        ),
        m(
            Function::TcpPosition,
            quote!(
                /// Tool centre point position in the base frame, m.
                #[inline]
                pub fn tcp_position #g (&self, q: &[f64; #nn]) -> [f64; 3]
            ),
            &quote!([0.0; 3]),
        ),
        m(
            Function::TcpVelocity,
            quote!(
                /// Tool centre point linear velocity in the base frame, m/s.
                #[inline]
                pub fn tcp_velocity #g (&self, q: &[f64; #nn], qd: &[f64; #nn]) -> [f64; 3]
            ),
            &quote!([0.0; 3]),
        ),
        m(
            Function::InverseDynamicsAndTcpVelocity,
            quote!(
                /// [`Self::inverse_dynamics`] and [`Self::tcp_velocity`] in one function: the
                /// trigonometry and the kinematics they share computed once.
                #[inline]
                pub fn inverse_dynamics_and_tcp_velocity #g (&self, q: &[f64; #nn], qd: &[f64; #nn], qdd: &[f64; #nn], payload: &#core::Payload) -> ([f64; #nn], [f64; 3])
            ),
            &quote!(([0.0; #nn], [0.0; 3])),
        ),
        m(
            Function::MassMatrixAndInverseDynamics,
            quote!(
                /// [`Self::mass_matrix`] and [`Self::inverse_dynamics`] in one function (with
                /// `qdd = 0`, the inertia matrix and the bias `C qd + g` of forward dynamics).
                #[inline]
                pub fn mass_matrix_and_inverse_dynamics #g (&self, q: &[f64; #nn], qd: &[f64; #nn], qdd: &[f64; #nn], payload: &#core::Payload) -> ([[f64; #nn]; #nn], [f64; #nn])
            ),
            &quote!((#square, #vector)),
        ),
        m(
            Function::InverseDynamicsDerivatives,
            quote!(
                /// [`Self::inverse_dynamics`] and its exact partial derivatives
                /// `(tau, d tau / d q, d tau / d qd)`, entry `[i][j]` of a matrix the derivative
                /// of `tau_i` with respect to `q_j` or `qd_j` (`d tau / d qdd` is
                /// [`Self::mass_matrix`]), from one set of temporaries.
                #[inline]
                pub fn inverse_dynamics_derivatives #g (&self, q: &[f64; #nn], qd: &[f64; #nn], qdd: &[f64; #nn], payload: &#core::Payload) -> ([f64; #nn], [[f64; #nn]; #nn], [[f64; #nn]; #nn])
            ),
            &quote!((#vector, #square, #square)),
        ),
        m(
            Function::PmsmDerivatives,
            quote!(
                /// PMSM update of drive `joint` (paper Eqs. 10-12) with its constants folded:
                /// `di_d/dt`, `di_q/dt` (A/s) and `tau_e` (N m) for currents `state` (A), phase
                /// voltages `u_d`, `u_q` (V) and mechanical rotor speed `w_m` (rad/s). `None` for a
                /// joint without drive or past the last joint.
                #[inline]
                pub fn pmsm_derivatives(&self, joint: usize, state: #core::PmsmState, u_d: f64, u_q: f64, w_m: f64) -> ::core::option::Option<#core::PmsmDerivatives>
            ),
            &none,
        ),
        m(
            Function::PmsmVoltages,
            quote!(
                /// Phase voltages `(u_d, u_q)` (V) of drive `joint` that give the current
                /// derivatives `di_d`, `di_q` (A/s) at currents `state` and rotor speed `w_m`
                /// (paper Eqs. 7-8). `None` for a joint without drive or past the last joint.
                #[inline]
                pub fn pmsm_voltages(&self, joint: usize, state: #core::PmsmState, di_d: f64, di_q: f64, w_m: f64) -> ::core::option::Option<(f64, f64)>
            ),
            &none,
        ),
        crate::regressor::method(ctx, &nn, &g),
    ]
}

/// Every inherent function with its generated body.
pub(crate) fn tokens(ctx: &Ctx, dy: &Dynamics) -> TokenStream {
    signatures(ctx, false)
        .into_iter()
        .map(|m| m.with_body(body(ctx, dy, m.function)))
        .collect()
}

/// The generated body of `which`.
fn body(ctx: &Ctx, dy: &Dynamics, which: Function) -> TokenStream {
    let (n, core) = (dy.dof, &ctx.core);
    let straight = |outputs: &[robot_spec::sym::Id], shape: Option<(usize, usize)>| {
        let (lets, out) = function(dy, outputs, core);
        let value = match shape {
            Some((rows, cols)) => matrix(&out, rows, cols),
            None => quote!([#(#out),*]),
        };
        quote!(#lets #value)
    };
    match which {
        Function::MassMatrix => straight(&dy.mass_matrix, Some((n, n))),
        Function::MassMatrixWithRotors => {
            let adds = (0..n).map(|i| {
                let i = Literal::usize_unsuffixed(i);
                quote!(b[#i][#i] += Self::ROTOR_INERTIA[#i];)
            });
            quote!(
                let mut b = self.mass_matrix(q, payload);
                #(#adds)*
                b
            )
        }
        Function::CoriolisMatrix => straight(&dy.coriolis_matrix, Some((n, n))),
        Function::Gravity => straight(&dy.gravity, None),
        Function::InverseDynamics => straight(&dy.inverse_dynamics, None),
        Function::ForwardKinematics => straight(&dy.forward_kinematics, Some((4, 4))),
        Function::TcpPosition => straight(&dy.tcp_position, None),
        Function::TcpVelocity => straight(&dy.tcp_velocity, None),
        Function::InverseDynamicsAndTcpVelocity => fused(
            dy,
            core,
            &[(&dy.inverse_dynamics, None), (&dy.tcp_velocity, None)],
        ),
        Function::MassMatrixAndInverseDynamics => fused(
            dy,
            core,
            &[
                (&dy.mass_matrix, Some((n, n))),
                (&dy.inverse_dynamics, None),
            ],
        ),
        Function::InverseDynamicsDerivatives => fused(
            dy,
            core,
            &[
                (&dy.inverse_dynamics, None),
                (&dy.inverse_dynamics_dq, Some((n, n))),
                (&dy.inverse_dynamics_dqd, Some((n, n))),
            ],
        ),
        Function::PmsmDerivatives => pmsm_match(
            ctx,
            dy,
            |e| &e.derivatives[..],
            |out| {
                let (a0, a1, a2) = (&out[0], &out[1], &out[2]);
                quote!(#core::PmsmDerivatives { di_d: #a0, di_q: #a1, tau_e: #a2 })
            },
        ),
        Function::Regressor => crate::regressor::body(ctx, dy),
        Function::PmsmVoltages => pmsm_match(
            ctx,
            dy,
            |e| &e.voltages[..],
            |out| {
                let (a0, a1) = (&out[0], &out[1]);
                quote!((#a0, #a1))
            },
        ),
    }
}

/// One function returning the tuple of several outputs (each a vector, or a matrix of the
/// given shape) from one set of temporaries, so that what they share is computed once.
fn fused(
    dy: &Dynamics,
    core: &TokenStream,
    parts: &[(&[robot_spec::sym::Id], Option<(usize, usize)>)],
) -> TokenStream {
    let all: Vec<robot_spec::sym::Id> = parts
        .iter()
        .flat_map(|(ids, _)| ids.iter().copied())
        .collect();
    let (lets, out) = function(dy, &all, core);
    let mut rest = &out[..];
    let values = parts.iter().map(|(ids, shape)| {
        let (mine, tail) = rest.split_at(ids.len());
        rest = tail;
        match shape {
            Some((rows, cols)) => matrix(mine, *rows, *cols),
            None => quote!([#(#mine),*]),
        }
    });
    let values: Vec<TokenStream> = values.collect();
    quote!(#lets (#(#values),*))
}

/// `match joint { 0 => { lets; Some(value) } ... _ => None }` over the joints with a drive.
fn pmsm_match(
    ctx: &Ctx,
    dy: &Dynamics,
    outputs: impl Fn(&robot_spec::derive::PmsmExprs) -> &[robot_spec::sym::Id],
    value: impl Fn(&[TokenStream]) -> TokenStream,
) -> TokenStream {
    let arms = dy.pmsm.iter().enumerate().filter_map(|(i, e)| {
        let (lets, out) = function(dy, outputs(e.as_ref()?), &ctx.core);
        let v = value(&out);
        let i = Literal::usize_unsuffixed(i);
        Some(quote!(#i => {
            #lets
            ::core::option::Option::Some(#v)
        }))
    });
    quote!(match joint {
        #(#arms)*
        _ => ::core::option::Option::None,
    })
}
