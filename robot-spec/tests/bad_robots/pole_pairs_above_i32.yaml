# pole pairs past the 32-bit signed range
name: two_link
dh_convention: standard
gravity: [0.0, -9.81, 0.0]
joints:
  - name: shoulder
    a: 0.5
    alpha: 0.0
    d: 0.0
    q_limits: [deg(-170), deg(170)]
    qd_max: 3.0
    qdd_max: 20.0
    link:
      mass: 2.0
      com: [-0.25, 0.0, 0.0]
      inertia: {xx: 0.002, yy: 0.0427, zz: 0.0427, xy: 0.0, xz: 0.0, yz: 0.0}
    drive:
      gear_ratio: 100.0
      gear_efficiency: 0.9
      motor:
        pole_pairs: 2147483648
        rs: 0.6
        ld: 0.003
        lq: 0.003
        psi_m: 0.1
        j: 3.0e-5
        b: 1.0e-5
        tau_c: 0.01
        i_max: 10.0
        speed_max: 628.0
  - name: elbow
    a: 0.4
    alpha: 0.0
    d: 0.0
    theta_offset: 0.0
    q_limits: [-2.5, 2.5]
    link:
      mass: 1.5
      com: [-0.2, 0.0, 0.0]
      inertia: {xx: 0.001, yy: 0.0205, zz: 0.0205, xy: 0.0, xz: 0.0, yz: 0.0}
    drive:
      gear_ratio: -80.0
      motor: {pole_pairs: 3, rs: 0.9, ld: 0.002, lq: 0.0025, psi_m: 0.05, j: 1.0e-5, b: 0.0}
cabinet:
  dc_bus: 560.0
  auxiliary_power: 50.0
payload: {mass: 0.5, com: [0.0, 0.0, 0.02]}
tcp: [0.05, 0.0, 0.0]
poses:
  home: [0.0, 0.0]
  reach: [rad(pi/4), deg(-30)]
