dh_macro::robot!("tests/ui/negative_mass.yaml");

fn main() {
    // After the error the type still exists with its whole interface (named after the
    // description's `name`, sized by its joint list), so these lines add no error of their
    // own: a missing constant or function would be an E0599 in the expected output.
    use robot_core::RobotDynamics;
    let q = [0.0; UiArm::DOF];
    let b: [[f64; 1]; 1] = UiArm.mass_matrix(&q, &UiArm::DEFAULT_PAYLOAD);
    let _ = (b, UiArm.gravity(&q, &robot_core::Payload::NONE), UiArm::JOINT_NAMES[0]);
    let _ = UiArm.inverse_dynamics(&q, &q, &q, &robot_core::Payload::NONE);
    let _ = (UiArm.forward_kinematics(&q), UiArm.pmsm_voltages(0, Default::default(), 0.0, 0.0, 0.0));
    let _ = RobotDynamics::dof(&UiArm);
}
