//! The code generator: a [`Robot`]'s derived expressions as straight-line Rust, the body of
//! the `robot!` macro.
//!
//! [`robot_tokens`] emits, for a robot named `kr5_arc`, a unit struct `Kr5Arc` with
//! - constants (module `constants`): `NAME`, `DOF`, `JOINT_NAMES`, the DH table
//!   (`DH_A`, `DH_ALPHA`, `DH_D`, `THETA_OFFSET`), `GRAVITY`, `TCP`, `JOINT_LIMITS`,
//!   `DRIVES`, `CABINET`, `DEFAULT_PAYLOAD` and `ROTOR_INERTIA` (`N_i^2 Jm_i`, the reflected
//!   rotor inertia that the drive adds to the diagonal of `B`);
//! - inherent functions on fixed-size arrays (module `methods`): `mass_matrix`,
//!   `mass_matrix_with_rotors` (`B + diag(N^2 Jm)`), `coriolis_matrix`, `gravity`,
//!   `inverse_dynamics`, `forward_kinematics`, `tcp_position`, `tcp_velocity`,
//!   `pmsm_derivatives`, `pmsm_voltages`, `regressor` (`Y(q, qd, qdd)`, module `regressor`),
//!   the fused `inverse_dynamics_and_tcp_velocity` and `mass_matrix_and_inverse_dynamics`, and
//!   `inverse_dynamics_derivatives` (`tau`, `d tau / d q`, `d tau / d qd`);
//! - `impl RobotDynamics` (module `slice_impl`), the slice versions, which check every length and
//!   return a `DimensionError` instead of panicking.
//!
//! Each function body (module `body`) is a flat sequence of `let` bindings: one per expression
//! node used more than once, named as the derivation names it (`w3_x`, the angular velocity
//! of joint frame 3) or numbered densely within the function (`x1`, `x2`, ...), with a
//! comment per joint and pass; single-use nodes are inlined; a `sin_cos` per joint angle it
//! needs. No loops, no arrays beyond the return value, no heap, no recursion, no indexing
//! that can fail (array indices are constants into fixed-size arrays), so the code compiles
//! under `#![no_std]` and never panics. The output depends only on the robot: same YAML,
//! byte-identical tokens.
//!
//! This is a normal library (the `robot!` macro in `dh-macro` is a shim over [`expand`]), so
//! the generator is tested as a function on token streams. It is the only crate of the
//! workspace that depends on `proc-macro2`, `quote` and `syn`.
//!
//! ```
//! let yaml = "
//! name: pendulum
//! dh_convention: standard
//! joints:
//!   - name: q1
//!     a: 0.5
//!     alpha: 0.0
//!     d: 0.0
//!     link: {mass: 1.0, com: [-0.25, 0, 0], inertia: {xx: 0, yy: 0.02, zz: 0.02, xy: 0, xz: 0, yz: 0}}
//! ";
//! let robot = robot_spec::load_str(yaml, "pendulum.yaml").unwrap();
//! let code = robot_emit::robot_tokens(&robot, None).to_string();
//! assert!(code.contains("pub struct Pendulum"));
//! assert!(code.contains("fn mass_matrix"));
//! ```
#![deny(missing_docs)]

mod body;
mod constants;
mod expand;
mod literal;
mod methods;
mod regressor;
mod skeleton;
mod slice_impl;

pub use expand::{ExpandError, expand, manifest_dir, try_expand};

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use robot_spec::derive::{Dynamics, derive};
use robot_spec::{DhConvention, Robot};

/// The Rust type name of a robot: its `name` in UpperCamelCase (`kr5_arc` -> `Kr5Arc`),
/// with a leading `Robot` when it would not start with a letter.
pub fn type_name(name: &str) -> String {
    let mut out = String::new();
    for word in name.split(|c: char| !c.is_ascii_alphanumeric()) {
        let mut chars = word.chars();
        if let Some(first) = chars.next() {
            out.push(first.to_ascii_uppercase());
            out.extend(chars);
        }
    }
    if !out.starts_with(|c: char| c.is_ascii_alphabetic()) || out == "Self" {
        out.insert_str(0, "Robot");
    }
    out
}

/// The generated robot type for `robot`, naming robot-core's items as `::robot_core`.
/// `yaml_path`, if given, is an absolute path whose bytes the output includes (so that cargo
/// rebuilds when the description changes).
pub fn robot_tokens(robot: &Robot, yaml_path: Option<&str>) -> TokenStream {
    robot_tokens_from(robot, &derive(robot), yaml_path)
}

/// [`robot_tokens`] from expressions already derived.
pub fn robot_tokens_from(robot: &Robot, dy: &Dynamics, yaml_path: Option<&str>) -> TokenStream {
    robot_tokens_with(robot, dy, yaml_path, &quote!(::robot_core))
}

/// [`robot_tokens_from`] naming robot-core's items (`Payload`, `RobotDynamics`, the
/// `__private` math shims, ...) through `runtime`, a path to robot-core or to a crate that
/// re-exports it (`::robot_core`, or the `robot-dynamics` facade's `$crate`).
pub fn robot_tokens_with(
    robot: &Robot,
    dy: &Dynamics,
    yaml_path: Option<&str>,
    runtime: &TokenStream,
) -> TokenStream {
    let ctx = Ctx::new(robot, runtime.clone());
    let kinematics = if robot.has_joint_frames() {
        "joint frames from a URDF".to_owned()
    } else {
        let convention = match robot.convention {
            DhConvention::Standard => "standard (distal)",
            DhConvention::Modified => "modified (Craig, proximal)",
        };
        format!("{convention} DH")
    };
    let doc = format!(
        " The robot `{}` ({} revolute joints, {kinematics}), generated by `robot!` \
         with every constant of its description folded in.\n\n Inherent functions take and \
         return fixed-size arrays; the `RobotDynamics` implementation is the checked slice \
         interface.",
        robot.name, ctx.n
    );
    let consts = constants::tokens(&ctx, robot);
    let methods = methods::tokens(&ctx, dy);
    let trait_impl = slice_impl::tokens(&ctx);
    assemble(&ctx, yaml_path, &doc, consts, methods, trait_impl)
}

/// What every section of the output needs: the path to robot-core's items, the type's name,
/// the joint count (and as a literal).
pub(crate) struct Ctx {
    pub(crate) core: TokenStream,
    pub(crate) ty: Ident,
    pub(crate) n: usize,
    pub(crate) nn: Literal,
}

impl Ctx {
    pub(crate) fn new(robot: &Robot, core: TokenStream) -> Ctx {
        let n = robot.joints.len();
        Ctx {
            core,
            ty: Ident::new(&type_name(&robot.name), Span::call_site()),
            n,
            nn: Literal::usize_unsuffixed(n),
        }
    }
}

/// The output: the rebuild trigger, the struct, its constants and inherent functions, and
/// the trait implementation.
pub(crate) fn assemble(
    ctx: &Ctx,
    yaml_path: Option<&str>,
    doc: &str,
    consts: TokenStream,
    methods: TokenStream,
    trait_impl: TokenStream,
) -> TokenStream {
    let ty = &ctx.ty;
    let include = yaml_path.map(|p| {
        quote!(
            // Makes cargo rebuild the crate when the description changes.
            const _: &[u8] = ::core::include_bytes!(#p);
        )
    });
    // Lints allowed in the generated code, by reason:
    // - the expressions are machine-made: unused_parens, clippy::double_parens,
    //   clippy::precedence, clippy::neg_multiply, clippy::identity_op, clippy::erasing_op
    //   (folding leaves no such terms, but the bodies are not written for reading);
    // - literals are exact `f64` values of the description: clippy::excessive_precision,
    //   clippy::unreadable_literal, clippy::approx_constant (a DH angle may be close to pi);
    // - one `sin_cos` per joint binds both values, even when the function needs only one:
    //   unused_variables;
    // - the per-joint comments are doc comments on `let` statements (the only comments a
    //   token stream carries): unused_doc_comments;
    // - straight-line bodies are long by design: clippy::too_many_lines,
    //   clippy::many_single_char_names, clippy::similar_names, clippy::suboptimal_flops
    //   (fused multiply-add would change the rounding the tests compare against).
    let allow = quote!(
        #[allow(unused_parens, unused_variables, unused_doc_comments, non_snake_case)]
        #[allow(
            clippy::double_parens,
            clippy::precedence,
            clippy::neg_multiply,
            clippy::identity_op,
            clippy::erasing_op,
            clippy::excessive_precision,
            clippy::unreadable_literal,
            clippy::approx_constant,
            clippy::too_many_lines,
            clippy::many_single_char_names,
            clippy::similar_names,
            clippy::suboptimal_flops,
            clippy::unnecessary_cast
        )]
    );
    quote! {
        #include
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
        pub struct #ty;

        #[automatically_derived]
        #allow
        impl #ty {
            #consts
            #methods
        }

        #trait_impl
    }
}

#[cfg(test)]
mod tests;
