//! The generated `regressor` function: `Y(q, qd, qdd)` (`robot_spec::derive::regressor`),
//! `n x 13 n` row-major into a caller's buffer, every entry written (zeros too), the Coulomb
//! columns as `sign(qd_i)`.

use proc_macro2::{Literal, TokenStream};
use quote::quote;
use robot_spec::derive::Dynamics;
use robot_spec::derive::regressor::{COULOMB, PER_JOINT};

use crate::Ctx;
use crate::body::function;
use crate::methods::{Function, Method};

/// The inherent function's signature: fixed-size inputs, the output a slice whose length is
/// checked (`13 n^2` entries would need a const-generic expression in the skeleton).
pub(crate) fn method(ctx: &Ctx, nn: &TokenStream, g: &TokenStream) -> Method {
    let core = &ctx.core;
    Method::new(
        Function::Regressor,
        quote!(
            /// The regressor `Y(q, qd, qdd)` into `out`, `n x 13 n` row-major: `tau = Y pi` with
            /// per joint `i` the parameters `m, mx, my, mz, XX, XY, XZ, YY, YZ, ZZ` of link `i`
            /// about the origin of link frame `i` (its axes), then `Ia` (`N^2 Jm`), `Fv`, `Fc`
            /// (columns `qdd_i`, `qd_i`, `sign(qd_i)` in row `i`); see
            /// `robot_spec::numeric::regressor`. `Err` when `out` does not have `13 n^2` entries.
            #[inline]
            pub fn regressor #g (&self, q: &[f64; #nn], qd: &[f64; #nn], qdd: &[f64; #nn], out: &mut [f64]) -> ::core::result::Result<(), #core::DimensionError>
        ),
        quote!(
            #core::check_len("out", out.len(), 13 * #nn * #nn)?;
            for x in out.iter_mut() {
                *x = 0.0;
            }
            ::core::result::Result::Ok(())
        ),
    )
}

/// The generated body.
pub(crate) fn body(ctx: &Ctx, dy: &Dynamics) -> TokenStream {
    let core = &ctx.core;
    let n = dy.dof;
    let cols = PER_JOINT * n;
    let len = Literal::usize_unsuffixed(n * cols);
    let (lets, outs) = function(dy, &dy.regressor, core);
    let stores = outs.iter().enumerate().map(|(k, e)| {
        let idx = Literal::usize_unsuffixed(k);
        let (row, col) = (k / cols, k % cols);
        if col % PER_JOINT == COULOMB && col / PER_JOINT == row {
            let r = Literal::usize_unsuffixed(row);
            quote!(out[#idx] = if qd[#r] > 0.0 { 1.0 } else if qd[#r] < 0.0 { -1.0 } else { 0.0 };)
        } else {
            quote!(out[#idx] = #e;)
        }
    });
    quote!(
        let got = out.len();
        let out: &mut [f64; #len] = match <&mut [f64; #len]>::try_from(out) {
            ::core::result::Result::Ok(x) => x,
            ::core::result::Result::Err(_) => {
                return ::core::result::Result::Err(#core::DimensionError {
                    argument: "out", expected: #len, got,
                })
            }
        };
        #lets
        #(#stores)*
        ::core::result::Result::Ok(())
    )
}
