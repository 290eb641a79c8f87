# A test robot for the prismatic drive (docs/MODEL.md section 3, `lead`): the made-up
# tests/fixtures/urdf/prismatic_arm.urdf with a ball screw on each prismatic joint (one turning
# the other way: a negative lead), geared motors on the revolute joints, joint friction on the
# lift, an inverter on the reach. [assumed] values throughout: they exercise the equations of
# tools/casadi/reference.py and the runtime, not a product.
name: screw_arm
urdf: ../fixtures/urdf/prismatic_arm.urdf
drives:
  lift:
    lead: 0.01
    gear_efficiency: 0.9
    gear_efficiency_backward: 0.8
    motor: {pole_pairs: 4, rs: 0.6, ld: 2.0e-3, lq: 2.2e-3, psi_m: 0.06, j: 3.0e-5, b: 2.0e-5, tau_c: 0.01}
  shoulder:
    gear_ratio: 100
    gear_efficiency: 0.85
    motor: {pole_pairs: 4, rs: 0.8, ld: 2.5e-3, lq: 2.5e-3, psi_m: 0.05, j: 2.0e-5, b: 1.0e-5}
  reach:
    lead: -0.005
    motor: {pole_pairs: 3, rs: 1.1, ld: 3.0e-3, lq: 3.0e-3, psi_m: 0.04, j: 1.0e-5, b: 1.0e-5}
    inverter: {v_threshold: 0.9, r_on: 0.05, switching_energy: 2.0e-6, switching_frequency: 8000}
  wrist_roll:
    gear_ratio: 50
    motor: {pole_pairs: 4, rs: 1.5, ld: 3.0e-3, lq: 3.0e-3, psi_m: 0.03, j: 5.0e-6, b: 5.0e-6}
friction:
  lift: {coulomb: 5.0, viscous: 20.0}
cabinet: {auxiliary_power: 20}
payload: {mass: 0.5, com: [0, 0, 0.02], inertia: {xx: 2.0e-4, yy: 2.0e-4, zz: 1.0e-4, xy: 0, xz: 0, yz: 0}}
tcp: [0, 0, 0.05]
poses:
  start: [0.3, -1.5, 0.0, 0.0]   # the lift comes down (its drive brakes), the others drive
  goal: [0.1, 1.5, 0.25, 3.0]
