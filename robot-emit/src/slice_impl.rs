//! `impl RobotDynamics` for the generated type: the slice interface over the inherent
//! functions, every length checked (a `DimensionError`, never a panic).

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::Ctx;

/// The trait implementation. Its bodies only check lengths and call the inherent functions,
/// so the same tokens serve the real type and the skeleton.
pub(crate) fn tokens(ctx: &Ctx) -> TokenStream {
    let (core, ty, nn) = (&ctx.core, &ctx.ty, &ctx.nn);
    let nsq = Literal::usize_unsuffixed(ctx.n * ctx.n);
    // An input slice becomes a reference to a fixed-size array of the same name.
    let input = |name: &str| {
        let ident = format_ident!("{}", name);
        quote!(
            let #ident: &[f64; #nn] = match <&[f64; #nn]>::try_from(#ident) {
                ::core::result::Result::Ok(x) => x,
                ::core::result::Result::Err(_) => {
                    return ::core::result::Result::Err(#core::DimensionError {
                        argument: #name, expected: #nn, got: #ident.len(),
                    })
                }
            };
        )
    };
    let output = |name: &str, len: &Literal| {
        let ident: Ident = format_ident!("{}", name);
        quote!(#core::check_len(#name, #ident.len(), #len)?;)
    };
    let (cq, cqd, cqdd) = (input("q"), input("qd"), input("qdd"));
    let (cb, cc) = (output("b", &nsq), output("c", &nsq));
    let (cg, ct) = (output("g", nn), output("tau", nn));
    let (cdq, cdqd) = (output("dtau_dq", &nsq), output("dtau_dqd", &nsq));
    quote! {
        #[automatically_derived]
        impl #core::RobotDynamics for #ty {
            fn name(&self) -> &str {
                Self::NAME
            }
            fn dof(&self) -> usize {
                Self::DOF
            }
            fn joint_name(&self, i: usize) -> ::core::option::Option<&str> {
                Self::JOINT_NAMES.get(i).copied()
            }
            fn joint_limits(&self, i: usize) -> ::core::option::Option<#core::JointLimits> {
                Self::JOINT_LIMITS.get(i).copied()
            }
            fn drive(&self, i: usize) -> ::core::option::Option<#core::Drive> {
                Self::DRIVES.get(i).copied().flatten()
            }
            fn joint_friction(&self, i: usize) -> #core::JointFriction {
                match Self::JOINT_FRICTION.get(i) {
                    ::core::option::Option::Some(f) => *f,
                    ::core::option::Option::None => #core::JointFriction::ZERO,
                }
            }
            fn cabinet(&self) -> #core::Cabinet {
                Self::CABINET
            }
            fn gravity_vector(&self) -> [f64; 3] {
                Self::GRAVITY
            }
            fn tcp(&self) -> [f64; 3] {
                Self::TCP
            }
            fn default_payload(&self) -> #core::Payload {
                Self::DEFAULT_PAYLOAD
            }
            fn mass_matrix(&self, q: &[f64], payload: &#core::Payload, b: &mut [f64]) -> ::core::result::Result<(), #core::DimensionError> {
                #cq
                #cb
                let m = #ty::mass_matrix(self, q, payload);
                for (dst, src) in b.iter_mut().zip(m.iter().flatten()) {
                    *dst = *src;
                }
                ::core::result::Result::Ok(())
            }
            fn coriolis_matrix(&self, q: &[f64], qd: &[f64], payload: &#core::Payload, c: &mut [f64]) -> ::core::result::Result<(), #core::DimensionError> {
                #cq
                #cqd
                #cc
                let m = #ty::coriolis_matrix(self, q, qd, payload);
                for (dst, src) in c.iter_mut().zip(m.iter().flatten()) {
                    *dst = *src;
                }
                ::core::result::Result::Ok(())
            }
            fn gravity(&self, q: &[f64], payload: &#core::Payload, g: &mut [f64]) -> ::core::result::Result<(), #core::DimensionError> {
                #cq
                #cg
                let v = #ty::gravity(self, q, payload);
                for (dst, src) in g.iter_mut().zip(v.iter()) {
                    *dst = *src;
                }
                ::core::result::Result::Ok(())
            }
            fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], payload: &#core::Payload, tau: &mut [f64]) -> ::core::result::Result<(), #core::DimensionError> {
                #cq
                #cqd
                #cqdd
                #ct
                let v = #ty::inverse_dynamics(self, q, qd, qdd, payload);
                for (dst, src) in tau.iter_mut().zip(v.iter()) {
                    *dst = *src;
                }
                ::core::result::Result::Ok(())
            }
            fn forward_kinematics(&self, q: &[f64], t: &mut [[f64; 4]; 4]) -> ::core::result::Result<(), #core::DimensionError> {
                #cq
                *t = #ty::forward_kinematics(self, q);
                ::core::result::Result::Ok(())
            }
            fn tcp_velocity(&self, q: &[f64], qd: &[f64], v: &mut [f64; 3]) -> ::core::result::Result<(), #core::DimensionError> {
                #cq
                #cqd
                *v = #ty::tcp_velocity(self, q, qd);
                ::core::result::Result::Ok(())
            }
            fn inverse_dynamics_and_tcp_velocity(&self, q: &[f64], qd: &[f64], qdd: &[f64], payload: &#core::Payload, tau: &mut [f64], v: &mut [f64; 3]) -> ::core::result::Result<(), #core::DimensionError> {
                #cq
                #cqd
                #cqdd
                #ct
                let (t, w) = #ty::inverse_dynamics_and_tcp_velocity(self, q, qd, qdd, payload);
                for (dst, src) in tau.iter_mut().zip(t.iter()) {
                    *dst = *src;
                }
                *v = w;
                ::core::result::Result::Ok(())
            }
            fn mass_matrix_and_inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], payload: &#core::Payload, b: &mut [f64], tau: &mut [f64]) -> ::core::result::Result<(), #core::DimensionError> {
                #cq
                #cqd
                #cqdd
                #cb
                #ct
                let (m, t) = #ty::mass_matrix_and_inverse_dynamics(self, q, qd, qdd, payload);
                for (dst, src) in b.iter_mut().zip(m.iter().flatten()) {
                    *dst = *src;
                }
                for (dst, src) in tau.iter_mut().zip(t.iter()) {
                    *dst = *src;
                }
                ::core::result::Result::Ok(())
            }
            fn inverse_dynamics_derivatives(&self, q: &[f64], qd: &[f64], qdd: &[f64], payload: &#core::Payload, tau: &mut [f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]) -> ::core::result::Result<(), #core::DerivativesError> {
                // The slice checks return a `DimensionError`; here it becomes a `DerivativesError`.
                let checked = |tau: &mut [f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]| -> ::core::result::Result<(), #core::DimensionError> {
                    #cq
                    #cqd
                    #cqdd
                    #ct
                    #cdq
                    #cdqd
                    let (t, dq, dqd) = #ty::inverse_dynamics_derivatives(self, q, qd, qdd, payload);
                    for (dst, src) in tau.iter_mut().zip(t.iter()) {
                        *dst = *src;
                    }
                    for (dst, src) in dtau_dq.iter_mut().zip(dq.iter().flatten()) {
                        *dst = *src;
                    }
                    for (dst, src) in dtau_dqd.iter_mut().zip(dqd.iter().flatten()) {
                        *dst = *src;
                    }
                    ::core::result::Result::Ok(())
                };
                checked(tau, dtau_dq, dtau_dqd).map_err(#core::DerivativesError::from)
            }
            fn pmsm_derivatives(&self, i: usize, state: #core::PmsmState, u_d: f64, u_q: f64, w_m: f64) -> ::core::option::Option<#core::PmsmDerivatives> {
                #ty::pmsm_derivatives(self, i, state, u_d, u_q, w_m)
            }
            fn regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64]) -> ::core::result::Result<(), #core::RegressorError> {
                // The slice checks return a `DimensionError`; here it becomes a `RegressorError`.
                let checked = |q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64]| -> ::core::result::Result<(), #core::DimensionError> {
                    #cq
                    #cqd
                    #cqdd
                    #ty::regressor(self, q, qd, qdd, y)
                };
                checked(q, qd, qdd, y).map_err(#core::RegressorError::from)
            }
        }
    }
}
