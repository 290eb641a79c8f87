//! The associated constants of the generated type: the description's data.

use proc_macro2::{Literal, TokenStream};
use quote::quote;
use robot_spec::Robot;

use crate::Ctx;
use crate::literal::{lit, lit_opt, lits};

/// `NAME`, `DOF`, the DH table, gravity, TCP, limits, drives, cabinet, payload and the
/// reflected rotor inertia of `robot`.
pub(crate) fn tokens(ctx: &Ctx, robot: &Robot) -> TokenStream {
    let (core, nn) = (&ctx.core, &ctx.nn);
    let name = &robot.name;
    let names = robot.joints.iter().map(|j| j.name.as_str());
    let a = lits(robot.joints.iter().map(|j| j.a));
    let alpha = lits(robot.joints.iter().map(|j| j.alpha));
    let d = lits(robot.joints.iter().map(|j| j.d));
    let offset = lits(robot.joints.iter().map(|j| j.theta_offset));
    let gravity = lits(robot.gravity);
    let tcp = lits(robot.tcp);
    let limits = robot.joints.iter().map(|j| joint_limits(core, &j.limits));
    let drives = robot.joints.iter().map(|j| drive(core, j.drive.as_ref()));
    let frictions = robot.joints.iter().map(|j| {
        let (c, v) = (lit(j.friction.coulomb), lit(j.friction.viscous));
        quote!(#core::JointFriction { coulomb: #c, viscous: #v })
    });
    let rotor = lits(robot.joints.iter().map(|j| match j.drive {
        Some(dr) => dr.gear_ratio * dr.gear_ratio * dr.motor.j,
        None => 0.0,
    }));
    let dh = if robot.has_joint_frames() {
        // The URDF's joint frames are folded into the functions; the DH constants keep the
        // type's surface the same for every robot.
        quote! {
            /// Zero: this robot's joints are given by their frames (URDF), not by a DH table.
            pub const DH_A: [f64; #nn] = #a;
            /// Zero: this robot's joints are given by their frames (URDF), not by a DH table.
            pub const DH_ALPHA: [f64; #nn] = #alpha;
            /// Zero: this robot's joints are given by their frames (URDF), not by a DH table.
            pub const DH_D: [f64; #nn] = #d;
            /// Joint angle offsets: `theta_i = q_i + THETA_OFFSET[i]`, rad (zero for URDF
            /// joints).
            pub const THETA_OFFSET: [f64; #nn] = #offset;
        }
    } else {
        quote! {
            /// DH `a` per joint, m (`a_{i-1}` for modified DH).
            pub const DH_A: [f64; #nn] = #a;
            /// DH `alpha` per joint, rad (`alpha_{i-1}` for modified DH).
            pub const DH_ALPHA: [f64; #nn] = #alpha;
            /// DH `d` per joint, m.
            pub const DH_D: [f64; #nn] = #d;
            /// Joint angle offsets: `theta_i = q_i + THETA_OFFSET[i]`, rad.
            pub const THETA_OFFSET: [f64; #nn] = #offset;
        }
    };
    let cab = cabinet(core, &robot.cabinet);
    let payload = payload(core, &robot.payload);
    quote! {
        /// The robot's name (the description's `name`).
        pub const NAME: &'static str = #name;
        /// Number of joints.
        pub const DOF: usize = #nn;
        /// Joint names, base to tool.
        pub const JOINT_NAMES: [&'static str; #nn] = [#(#names),*];
        #dh
        /// Gravity in the base frame, m/s^2.
        pub const GRAVITY: [f64; 3] = #gravity;
        /// Tool centre point in the last frame, m.
        pub const TCP: [f64; 3] = #tcp;
        /// Joint limits as the description gives them.
        pub const JOINT_LIMITS: [#core::JointLimits; #nn] = [#(#limits),*];
        /// Drive (gear and PMSM) per joint, `None` for an ideal torque source.
        pub const DRIVES: [::core::option::Option<#core::Drive>; #nn] = [#(#drives),*];
        /// Joint-side friction per joint.
        pub const JOINT_FRICTION: [#core::JointFriction; #nn] = [#(#frictions),*];
        /// The cabinet.
        pub const CABINET: #core::Cabinet = #cab;
        /// The payload the description declares.
        pub const DEFAULT_PAYLOAD: #core::Payload = #payload;
        /// Reflected rotor inertia per joint, `N_i^2 Jm_i`, kg m^2 (zero without drive): the
        /// diagonal the drives add to `B` on the joint side.
        pub const ROTOR_INERTIA: [f64; #nn] = #rotor;
    }
}

fn joint_limits(core: &TokenStream, l: &robot_core::JointLimits) -> TokenStream {
    let q = match l.q {
        Some(r) => {
            let r = lits(r);
            quote!(::core::option::Option::Some(#r))
        }
        None => quote!(::core::option::Option::None),
    };
    let (v, acc) = (lit_opt(l.qd_max), lit_opt(l.qdd_max));
    quote!(#core::JointLimits { q: #q, qd_max: #v, qdd_max: #acc })
}

fn drive(core: &TokenStream, dr: Option<&robot_core::Drive>) -> TokenStream {
    let Some(dr) = dr else {
        return quote!(::core::option::Option::None);
    };
    let m = dr.motor;
    let (gr, eta, eta_b) = (
        lit(dr.gear_ratio),
        lit(dr.gear_efficiency),
        lit(dr.gear_efficiency_backward),
    );
    let (temp, alpha_cu) = (lit(m.winding_temperature), lit(m.copper_coefficient));
    let inverter = match dr.inverter {
        Some(inv) => {
            let (vt, ron, esw, fsw) = (
                lit(inv.v_threshold),
                lit(inv.r_on),
                lit(inv.switching_energy),
                lit(inv.switching_frequency),
            );
            quote!(::core::option::Option::Some(#core::Inverter {
                v_threshold: #vt, r_on: #ron, switching_energy: #esw,
                switching_frequency: #fsw,
            }))
        }
        None => quote!(::core::option::Option::None),
    };
    let p = Literal::u32_suffixed(m.pole_pairs);
    let (rs, ld, lq, psi, jm, bm, tc) = (
        lit(m.rs),
        lit(m.ld),
        lit(m.lq),
        lit(m.psi_m),
        lit(m.j),
        lit(m.b),
        lit(m.tau_c),
    );
    let (imax, smax) = (lit_opt(m.i_max), lit_opt(m.speed_max));
    quote!(::core::option::Option::Some(#core::Drive {
        gear_ratio: #gr,
        gear_efficiency: #eta,
        gear_efficiency_backward: #eta_b,
        motor: #core::Motor {
            pole_pairs: #p, rs: #rs, ld: #ld, lq: #lq, psi_m: #psi, j: #jm, b: #bm,
            tau_c: #tc, i_max: #imax, speed_max: #smax,
            winding_temperature: #temp, copper_coefficient: #alpha_cu,
        },
        inverter: #inverter,
    }))
}

fn cabinet(core: &TokenStream, c: &robot_core::Cabinet) -> TokenStream {
    let (bus, aux) = (lit_opt(c.dc_bus), lit(c.auxiliary_power));
    let dc_link = match c.dc_link {
        robot_core::DcLink::Shared => quote!(#core::DcLink::Shared),
        robot_core::DcLink::PerDrive => quote!(#core::DcLink::PerDrive),
    };
    let supply = lit(c.supply_efficiency);
    quote!(#core::Cabinet {
        dc_bus: #bus, auxiliary_power: #aux, dc_link: #dc_link, supply_efficiency: #supply,
    })
}

fn payload(core: &TokenStream, p: &robot_core::Payload) -> TokenStream {
    let (m, c) = (lit(p.mass), lits(p.com));
    let i = &p.inertia;
    let (xx, yy, zz, xy, xz, yz) = (
        lit(i.xx),
        lit(i.yy),
        lit(i.zz),
        lit(i.xy),
        lit(i.xz),
        lit(i.yz),
    );
    quote!(#core::Payload {
        mass: #m,
        com: #c,
        inertia: #core::Inertia { xx: #xx, yy: #yy, zz: #zz, xy: #xy, xz: #xz, yz: #yz },
    })
}
