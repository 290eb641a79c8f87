//! `f64` values of the description as Rust literals.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// `v` as an `f64` literal: the shortest decimal that parses back to the same `f64` (Rust's
/// `Display` of `f64`), so a value written `0.4443` in the YAML is emitted `0.4443`. A
/// constant folded by the derivation (`psi_m * p`, say) is emitted exactly as computed, which
/// may print more digits (`0.1481 * 3` is `0.44430000000000003` in `f64`): printing fewer
/// would change the number.
pub(crate) fn lit(v: f64) -> TokenStream {
    // Only finite values reach here (validated inputs and folded constants of them).
    let v = if v.is_finite() { v } else { 0.0 };
    let l = Literal::f64_suffixed(v.abs());
    if v.is_sign_negative() && v != 0.0 {
        quote!(-#l)
    } else {
        quote!(#l)
    }
}

/// `Some(lit)` or `None`.
pub(crate) fn lit_opt(v: Option<f64>) -> TokenStream {
    match v {
        Some(v) => {
            let l = lit(v);
            quote!(::core::option::Option::Some(#l))
        }
        None => quote!(::core::option::Option::None),
    }
}

/// An array literal of `f64`s.
pub(crate) fn lits(v: impl IntoIterator<Item = f64>) -> TokenStream {
    let v = v.into_iter().map(lit);
    quote!([#(#v),*])
}
