use super::*;

/// A shipped robot's description, validated.
fn shipped(name: &str) -> Robot {
    let path = format!(
        "{}/../generated/robots/{name}.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    robot_spec::load(std::path::Path::new(&path)).expect("shipped description is valid")
}

fn pretty(t: TokenStream) -> String {
    let file: syn::File = syn::parse2(t).expect("generated code parses");
    prettyplease::unparse(&file)
}

#[test]
fn type_names() {
    assert_eq!(type_name("kr5_arc"), "Kr5Arc");
    assert_eq!(type_name("panda"), "Panda");
    assert_eq!(type_name("2link"), "Robot2link");
    assert_eq!(type_name("self"), "RobotSelf");
    assert_eq!(type_name("my-arm v2"), "MyArmV2");
}

#[test]
fn output_is_valid_rust_and_deterministic() {
    for r in [shipped("kr5_arc"), shipped("panda")] {
        let a = pretty(robot_tokens(&r, Some("/x/arm.yaml")));
        let b = pretty(robot_tokens(&r, Some("/x/arm.yaml")));
        assert_eq!(a, b);
        assert!(a.contains(&format!("pub struct {};", type_name(&r.name))));
        assert!(a.contains("include_bytes!(\"/x/arm.yaml\")"));
        // Straight-line code: no loops or heap in the dynamics functions.
        let body = &a[a.find("pub fn coriolis_matrix").unwrap()..a.find("pub fn gravity").unwrap()];
        for banned in ["for ", "while ", "loop", "Vec", "Box"] {
            assert!(!body.contains(banned), "{banned} in generated code");
        }
        let dy = derive(&r);
        let angles = dy.arena.op_count(&dy.coriolis_matrix).sin_cos as usize;
        assert_eq!(body.matches("sin_cos(").count(), angles);
    }
}

#[test]
fn expansion_errors_are_compile_errors_with_a_skeleton() {
    let dir = env!("CARGO_MANIFEST_DIR");
    // Not a string literal.
    let e = try_expand(quote!(robots / arm), Some(dir)).unwrap_err();
    assert!(e.error.to_string().contains("string literal"));
    // No manifest directory.
    let e = try_expand(quote!("x.yaml"), None).unwrap_err();
    assert!(e.error.to_string().contains("CARGO_MANIFEST_DIR"));
    // Missing file: the message names the path as written; the skeleton is named after it.
    let out = expand(quote!("tests/no_such_arm.yaml"), Some(dir)).to_string();
    assert!(out.contains("compile_error"), "{out}");
    assert!(out.contains("tests/no_such_arm.yaml"));
    assert!(out.contains("pub struct NoSuchArm"));
    assert!(
        !out.contains("include_bytes"),
        "no include of a file that does not exist"
    );
    // A bare name is no path; the help points at the shipped types.
    let e = try_expand(quote!("kr5_arc"), Some(dir)).unwrap_err();
    assert!(
        e.error.to_string().contains("robot_generated::Kr5Arc"),
        "{}",
        e.error
    );
}

/// Every public item of the real type, as `pub const NAME` / `pub fn name` / `fn name`.
fn surface(code: &str) -> Vec<String> {
    let mut items: Vec<String> = code
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("pub const ") || l.starts_with("pub fn ") || l.starts_with("fn "))
        .map(|l| l.split(['(', ':', '<']).next().unwrap_or("").to_owned())
        .collect();
    items.sort();
    items
}

#[test]
fn the_skeleton_has_the_full_public_surface() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated");
    let real = pretty(expand(quote!("robots/planar2.yaml"), Some(dir)));
    // A description that parses but fails validation: the skeleton has its name and joints.
    let bad = "name: planar2\ndh_convention: standard\njoints:\n  - {name: q1, a: 0.5, alpha: 0, d: 0, \
               link: {mass: -1, com: [0, 0, 0], inertia: {xx: 0, yy: 0, zz: 0, xy: 0, xz: 0, yz: 0}}}\n  \
               - {name: q2, a: 0.5, alpha: 0, d: 0, link: {mass: 1, com: [0, 0, 0], \
               inertia: {xx: 0, yy: 0, zz: 0, xy: 0, xz: 0, yz: 0}}}\n";
    let tmp = std::env::temp_dir().join(format!("robot-emit-skeleton-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(tmp.join("bad.yaml"), bad).unwrap();
    let e = try_expand(quote!("bad.yaml"), tmp.to_str()).unwrap_err();
    assert!(e.error.to_string().contains("mass"), "{}", e.error);
    let skeleton = pretty(e.fallback);
    assert!(skeleton.contains("pub struct Planar2;"), "{skeleton}");
    assert!(skeleton.contains("pub const DOF: usize = 2;"), "{skeleton}");
    assert!(skeleton.contains("q: &[f64; 2],"), "{skeleton}");
    assert_eq!(surface(&skeleton), surface(&real));
    // Without a joint count (a syntax error), the functions are generic over it.
    std::fs::write(tmp.join("broken.yaml"), "name: [unclosed\n").unwrap();
    let e = try_expand(quote!("broken.yaml"), tmp.to_str()).unwrap_err();
    let skeleton = pretty(e.fallback);
    assert!(skeleton.contains("pub struct Broken;"), "{skeleton}");
    assert!(
        skeleton.contains("pub fn mass_matrix<const N: usize>"),
        "{skeleton}"
    );
    assert_eq!(surface(&skeleton), surface(&real));
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn the_runtime_path_is_the_callers() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated");
    let out = expand(
        quote!(@runtime ::my_facade; "robots/planar2.yaml"),
        Some(dir),
    )
    .to_string();
    assert!(
        out.contains("impl :: my_facade :: RobotDynamics for Planar2"),
        "{out}"
    );
    assert!(
        !out.contains("robot_core"),
        "every path goes through the facade"
    );
}

#[test]
fn literals_are_the_shortest_that_round_trip() {
    for v in [
        0.4443,
        0.1481 * 3.0,
        1e-20,
        2.5e17,
        5.942744640000001,
        -0.62,
        0.0,
    ] {
        let t = literal::lit(v).to_string().replace(' ', "");
        let digits = t.trim_end_matches("f64");
        assert_eq!(digits.parse::<f64>().unwrap(), v, "{t} round-trips");
        // No shorter decimal gives the same value.
        let sig = digits
            .trim_start_matches('-')
            .replace('.', "")
            .trim_matches('0')
            .len();
        for p in 0..sig.saturating_sub(1) {
            let shorter: f64 = format!("{v:.p$e}").parse().unwrap();
            assert_ne!(shorter, v, "{t}: {p} significant digits would do");
        }
    }
    assert_eq!(literal::lit(0.4443).to_string(), "0.4443f64");
}

#[test]
fn negative_constants_are_subtracted() {
    let a = pretty(robot_tokens(&shipped("kr5_arc"), None));
    assert!(!a.contains("+ -"), "no `a + -c x` in the output");
    // Names from the derivation and dense numbering within each function.
    assert!(
        a.contains("let w2_z = ") && a.contains("let dw1_y = "),
        "the angular velocity of frame 2 and the acceleration of frame 1 are named"
    );
    let g = &a[a.find("pub fn gravity").unwrap()..a.find("pub fn inverse_dynamics").unwrap()];
    assert!(!g.contains("let x0 ") && (g.contains("let x1 ") || !g.contains("let x")));
}

#[test]
fn expansion_of_a_valid_file_includes_it() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated");
    let out = expand(quote!("robots/planar2.yaml"), Some(dir)).to_string();
    assert!(!out.contains("compile_error"));
    assert!(out.contains("include_bytes"));
    assert!(out.contains("pub struct Planar2"));
    assert!(out.contains("impl :: robot_core :: RobotDynamics for Planar2"));
}

#[test]
fn drive_chain_fields_are_emitted_as_given() {
    let mut r = shipped("kr5_arc");
    r.joints[2].friction = robot_core::JointFriction {
        coulomb: 1.5,
        viscous: 0.25,
    };
    let d = r.joints[1].drive.as_mut().unwrap();
    d.gear_efficiency_backward = 0.75;
    d.inverter = Some(robot_core::Inverter {
        v_threshold: 1.1,
        r_on: 0.05,
        switching_energy: 2.5e-6,
        switching_frequency: 8000.0,
    });
    d.motor.winding_temperature = 100.0;
    r.cabinet.dc_link = robot_core::DcLink::PerDrive;
    r.cabinet.supply_efficiency = 0.96;
    let code = pretty(robot_tokens(&r, None));
    for want in [
        "::robot_core::JointFriction {\n            coulomb: 1.5f64,\n            viscous: 0.25f64,",
        "gear_efficiency_backward: 0.75f64",
        "v_threshold: 1.1f64",
        "switching_energy: 0.0000025f64",
        "switching_frequency: 8000f64",
        "winding_temperature: 100f64",
        "dc_link: ::robot_core::DcLink::PerDrive",
        "supply_efficiency: 0.96f64",
        "fn joint_friction(&self, i: usize) -> ::robot_core::JointFriction",
    ] {
        assert!(code.contains(want), "`{want}` not in the generated code");
    }
}

#[test]
fn prismatic_joints_enter_the_code_as_their_travel() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let code =
        pretty(try_expand(quote!("tests/fixtures/urdf/prismatic_arm.urdf"), Some(dir)).unwrap());
    assert!(code.contains("pub struct PrismaticArm;"));
    // `lift` (joint 0) and `reach` (joint 2) slide: their coordinates are used as they are,
    // only the revolute joints 1 and 3 take a `sin_cos`.
    assert!(code.contains("sin_cos(q[1])") && code.contains("sin_cos(q[3])"));
    assert!(!code.contains("sin_cos(q[0])") && !code.contains("sin_cos(q[2])"));
    assert!(code.contains("q[0]") && code.contains("q[2]"));
}
