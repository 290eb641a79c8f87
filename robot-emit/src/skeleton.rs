//! What `robot!` emits after an error besides the `compile_error!`: the full public surface
//! of the robot type (struct, constants, inherent functions, trait implementation) with
//! placeholder values and bodies returning zeros, so that user code naming the type, its
//! constants or its functions adds no follow-on errors to the one that matters.

use proc_macro2::TokenStream;
use robot_core::{Cabinet, Inertia, JointFriction, JointLimits, Payload};
use robot_spec::{DhConvention, Joint, Link, Robot};

use crate::{Ctx, assemble, constants, methods, slice_impl};

/// What is known about the robot a bad description meant.
pub(crate) struct Known {
    /// The type name's source: the description's `name` if it parsed, else the file stem.
    pub(crate) name: String,
    /// The joint names, if the joint list parsed (the joint count fixes the array sizes).
    pub(crate) joints: Option<Vec<String>>,
}

/// The skeleton of the robot type. With the joint count known, every signature is the one
/// the valid description would give; without it the inherent functions are generic over the
/// joint count (`<const N: usize>`, inferred from the caller's arrays) and the per-joint
/// constants are empty.
pub(crate) fn tokens(known: &Known, core: &TokenStream, include: Option<&str>) -> TokenStream {
    let names = known.joints.clone().unwrap_or_default();
    let robot = placeholder(&known.name, &names);
    let ctx = Ctx::new(&robot, core.clone());
    let consts = constants::tokens(&ctx, &robot);
    let generic = known.joints.is_none();
    let methods: TokenStream = methods::signatures(&ctx, generic)
        .iter()
        .map(methods::Method::zero)
        .collect();
    let doc = " Placeholder: the robot description has errors (see the compile error).";
    let trait_impl = slice_impl::tokens(&ctx);
    assemble(&ctx, include, doc, consts, methods, trait_impl)
}

/// A robot with `joints` massless, zero-length joints and no drives: the values of the
/// skeleton's constants.
fn placeholder(name: &str, joints: &[String]) -> Robot {
    let joint = |name: &String| Joint {
        name: name.clone(),
        a: 0.0,
        alpha: 0.0,
        d: 0.0,
        theta_offset: 0.0,
        limits: JointLimits::default(),
        link: Link {
            mass: 0.0,
            com: [0.0; 3],
            inertia: Inertia::ZERO,
        },
        drive: None,
        friction: JointFriction::ZERO,
        frame: None,
    };
    Robot {
        name: name.to_owned(),
        convention: DhConvention::Standard,
        gravity: [0.0; 3],
        joints: joints.iter().map(joint).collect(),
        cabinet: Cabinet::default(),
        payload: Payload::NONE,
        tcp: [0.0; 3],
        poses: Vec::new(),
    }
}
