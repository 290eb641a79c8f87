dh_macro::robot!("tests/ui/does_not_exist.yaml");

fn main() {
    // The type still exists (named after the file, its functions generic over the joint
    // count), so these lines add no error of their own.
    let _ = DoesNotExist.mass_matrix(&[0.0; 6], &robot_core::Payload::NONE);
    let _ = robot_core::RobotDynamics::dof(&DoesNotExist);
}
