# A test robot with every loss of the drive chain switched on (issue 12; docs/MODEL.md):
# joint-side Coulomb and viscous friction, motor Coulomb friction, gear efficiencies forward and
# backward, hot windings, inverter conduction and switching losses, a supply efficiency, and one
# DC link with its own brake chopper per drive. It exists so that the CasADi reference
# (tools/casadi/reference.py), the energy evaluator and the simulation are compared on a robot
# where every new term is nonzero; it is not a model of any real arm.
#
# KINEMATICS, INERTIAS, MOTORS AND GEAR RATIOS: those of the shipped KUKA KR 5 arc file as it was
# when this file was made (generated/robots/kr5_arc.yaml; its header gives every source). The
# tags beside those lines are that file's.
#
# LOSS PARAMETERS [assumed], chosen plausible for an arm of this size, not measured:
#   joint friction: A1-A3 6 N m Coulomb and 2.5 N m s/rad viscous, A4-A6 0.8 N m and
#     0.15 N m s/rad (the order of the identified joint friction of 5-15 kg payload arms);
#   gears: 85 % forward / 78 % backward on A1-A3, 80 % / 70 % on the wrist (harmonic and
#     cycloidal reducers at partial load lie around 70-90 %; backward lower);
#   motor Coulomb friction 0.04 / 0.01 N m; windings at 90 C (A1-A3) and 70 C (wrist) with the
#     copper coefficient of annealed copper, 0.00393 1/K;
#   inverters: IGBT-class devices, threshold 1.1 V / 0.9 V, on-resistance 45 / 200 mOhm,
#     switching energy 0.1 / 0.04 mJ per ampere at 8 kHz;
#   supply (rectifier) efficiency 96 %; per-drive DC links.
name: all_losses
dh_convention: standard
gravity: [0.0, 0.0, -9.81]
joints:
  - name: a1
    a: 0.180                          # m [spec]
    alpha: -1.5707963267948966        # -pi/2 [spec]
    d: 0.400                          # m [spec]
    theta_offset: 0.0                 # q1 = -A1 (see the header)
    q_limits: [-2.705260340591211, 2.705260340591211]   # A1 -155 .. +155 deg [spec], sign-symmetric
    qd_max: 2.6878070480712677        # 154 deg/s [spec]
    link:                             # [CAD] link1.stl: volume 0.0132538 m^3, mass 25.68 kg;
      #   repaired: 98 triangles flipped
      mass: 25.675
      com: [-0.087985, 0.066484, 0.0055021]
      inertia: {xx: 0.30592, yy: 0.44542, zz: 0.43969, xy: 0.13866, xz: -0.018307, yz: 0.013215}
    friction: {coulomb: 6.0, viscous: 2.5}   # joint side [assumed]
    drive:
      gear_ratio: 233.76              # 628.3 / 2.6878 [estimate]
      gear_efficiency: 0.85           # forward [assumed] (see the header)
      gear_efficiency_backward: 0.78  # backward [assumed]
      motor:                          # Siemens 1FT7044-AK7 [spec], converted as in the header
        pole_pairs: 3
        rs: 0.61                      # ohm
        ld: 0.0042                    # H
        lq: 0.0042                    # H
        psi_m: 0.1481                 # Wb
        j: 6.3e-4                     # kg m^2, with brake
        b: 1.0e-4                     # N m s/rad [assumed]
        tau_c: 0.04                   # N m [assumed]
        winding_temperature: 90.0     # C [assumed]
        copper_coefficient: 0.00393     # 1/K, annealed copper [spec]
        i_max: 42.43                  # A, sqrt(2) * 30 A rms
        speed_max: 628.3              # rad/s, 6000 rpm
      inverter:                       # [assumed], see the header
        v_threshold: 1.1
        r_on: 0.045
        switching_energy: 1.0e-4
        switching_frequency: 8000.0
  - name: a2
    a: 0.600                          # m [spec]
    alpha: 0.0
    d: 0.0
    theta_offset: 0.0                 # q2 = A2 (ARTE: -pi/2 with q2 = A2 + 90 deg)
    q_limits: [-3.141592653589793, 1.1344640137963142]  # A2 -180 .. +65 deg [spec]
    qd_max: 2.6878070480712677        # 154 deg/s [spec]
    link:                             # [CAD] link2.stl: volume 0.00955191 m^3, mass 18.5 kg;
      #   repaired: 4 holes closed with 4.4e-09 m^2
      mass: 18.504
      com: [-0.27884, 0.0016228, -0.13498]
      inertia: {xx: 0.19689, yy: 0.96185, zz: 0.82148, xy: -0.0027998, xz: -0.18267, yz: 0.0015887}
    friction: {coulomb: 6.0, viscous: 2.5}   # joint side [assumed]
    drive:
      gear_ratio: 233.76              # 628.3 / 2.6878 [estimate]
      gear_efficiency: 0.85           # forward [assumed] (see the header)
      gear_efficiency_backward: 0.78  # backward [assumed]
      motor:                          # Siemens 1FT7044-AK7 [spec]
        pole_pairs: 3
        rs: 0.61
        ld: 0.0042
        lq: 0.0042
        psi_m: 0.1481
        j: 6.3e-4
        b: 1.0e-4
        tau_c: 0.04                   # N m [assumed]
        winding_temperature: 90.0     # C [assumed]
        copper_coefficient: 0.00393     # 1/K, annealed copper [spec]
        i_max: 42.43
        speed_max: 628.3
      inverter:                       # [assumed], see the header
        v_threshold: 1.1
        r_on: 0.045
        switching_energy: 1.0e-4
        switching_frequency: 8000.0
  - name: a3
    a: 0.120                          # m [spec]
    alpha: 1.5707963267948966         # pi/2 [spec]
    d: 0.0
    theta_offset: -1.5707963267948966 # q3 = A3 (ARTE: 0 with q3 = A3 - 90 deg)
    q_limits: [-0.2617993877991494, 2.7576202181510405] # A3 -15 .. +158 deg [spec]
    qd_max: 3.979350694547071         # 228 deg/s [spec]
    link:                             # [CAD] link3.stl: volume 0.0114012 m^3, mass 22.09 kg
      mass: 22.086
      com: [-0.020359, -0.017516, -0.038756]
      inertia: {xx: 0.71829, yy: 0.69367, zz: 0.14561, xy: -0.030686, xz: 0.013771, yz: 0.015629}
    friction: {coulomb: 6.0, viscous: 2.5}   # joint side [assumed]
    drive:
      gear_ratio: 157.89              # 628.3 / 3.9794 [estimate]
      gear_efficiency: 0.85           # forward [assumed] (see the header)
      gear_efficiency_backward: 0.78  # backward [assumed]
      motor:                          # Siemens 1FT7044-AK7 [spec]
        pole_pairs: 3
        rs: 0.61
        ld: 0.0042
        lq: 0.0042
        psi_m: 0.1481
        j: 6.3e-4
        b: 1.0e-4
        tau_c: 0.04                   # N m [assumed]
        winding_temperature: 90.0     # C [assumed]
        copper_coefficient: 0.00393     # 1/K, annealed copper [spec]
        i_max: 42.43
        speed_max: 628.3
      inverter:                       # [assumed], see the header
        v_threshold: 1.1
        r_on: 0.045
        switching_energy: 1.0e-4
        switching_frequency: 8000.0
  - name: a4
    a: 0.0
    alpha: -1.5707963267948966        # -pi/2 [spec]
    d: -0.620                         # m [spec]
    theta_offset: 0.0                 # q4 = A4
    q_limits: [-6.1086523819801535, 6.1086523819801535] # A4 -350 .. +350 deg [spec]
    qd_max: 5.986479334340297         # 343 deg/s [spec]
    link:                             # [CAD] link4.stl: volume 0.00277586 m^3, mass 5.377 kg
      mass: 5.3774
      com: [3.5299e-05, -0.14316, -0.0063195]
      inertia: {xx: 0.043444, yy: 0.012068, zz: 0.039332, xy: -5.3684e-06, xz: -3.2573e-06, yz: 0.0028519}
    friction: {coulomb: 0.8, viscous: 0.15}  # joint side [assumed]
    drive:
      gear_ratio: 104.96              # 628.3 / 5.9865 [estimate]
      gear_efficiency: 0.8            # forward [assumed]
      gear_efficiency_backward: 0.7   # backward [assumed]
      motor:                          # Wittenstein premo 320 V stator 1D [spec]
        pole_pairs: 4
        rs: 3.74                      # ohm, 7.48 / 2
        ld: 0.0051                    # H, 10.2 mH / 2
        lq: 0.0051
        psi_m: 0.04873                # Wb
        j: 5.2e-5                     # kg m^2, with brake
        b: 1.0e-4                     # [assumed]
        tau_c: 0.01                   # N m [assumed]
        winding_temperature: 70.0     # C [assumed]
        copper_coefficient: 0.00393     # 1/K, annealed copper [spec]
        i_max: 10.90                  # A, sqrt(2) * 7.71 A rms
        speed_max: 628.3              # rad/s [assumed]
      inverter:                       # [assumed], see the header
        v_threshold: 0.9
        r_on: 0.2
        switching_energy: 4.0e-5
        switching_frequency: 8000.0
  - name: a5
    a: 0.0
    alpha: 1.5707963267948966         # pi/2 [spec]
    d: 0.0
    theta_offset: 0.0                 # q5 = A5
    q_limits: [-2.2689280275926285, 2.2689280275926285] # A5 -130 .. +130 deg [spec]
    qd_max: 6.702064327658225         # 384 deg/s [spec]
    link:                             # [CAD] link5.stl: volume 0.000759112 m^3, mass 1.471 kg
      mass: 1.4705
      com: [-0.0001339, 0.0096808, -0.03273]
      inertia: {xx: 0.003166, yy: 0.0031, zz: 0.0013199, xy: -3.6134e-07, xz: 5.9632e-06, yz: -0.00035745}
    friction: {coulomb: 0.8, viscous: 0.15}  # joint side [assumed]
    drive:
      gear_ratio: 93.75               # 628.3 / 6.7021 [estimate]
      gear_efficiency: 0.8            # forward [assumed]
      gear_efficiency_backward: 0.7   # backward [assumed]
      motor:                          # Wittenstein premo 320 V stator 1D [spec]
        pole_pairs: 4
        rs: 3.74
        ld: 0.0051
        lq: 0.0051
        psi_m: 0.04873
        j: 5.2e-5
        b: 1.0e-4
        tau_c: 0.01                   # N m [assumed]
        winding_temperature: 70.0     # C [assumed]
        copper_coefficient: 0.00393     # 1/K, annealed copper [spec]
        i_max: 10.90
        speed_max: 628.3
      inverter:                       # [assumed], see the header
        v_threshold: 0.9
        r_on: 0.2
        switching_energy: 4.0e-5
        switching_frequency: 8000.0
  - name: a6
    a: 0.0
    alpha: 3.141592653589793          # pi [spec]
    d: -0.115                         # m [spec]
    theta_offset: 0.0                 # q6 = A6
    q_limits: [-6.1086523819801535, 6.1086523819801535] # A6 -350 .. +350 deg [spec]
    qd_max: 12.583824494514294        # 721 deg/s [spec]
    link:                             # [CAD] link6.stl: volume 7.23292e-06 m^3, mass 0.01401 kg
      mass: 0.014012
      com: [0.0, 0.0, -0.0031155]
      inertia: {xx: 2.581e-06, yy: 2.3365e-06, zz: 4.8285e-06, xy: 0.0, xz: 0.0, yz: 0.0}
    friction: {coulomb: 0.8, viscous: 0.15}  # joint side [assumed]
    drive:
      gear_ratio: 49.93               # 628.3 / 12.584 [estimate]
      gear_efficiency: 0.8            # forward [assumed]
      gear_efficiency_backward: 0.7   # backward [assumed]
      motor:                          # Wittenstein premo 320 V stator 1D [spec]
        pole_pairs: 4
        rs: 3.74
        ld: 0.0051
        lq: 0.0051
        psi_m: 0.04873
        j: 5.2e-5
        b: 1.0e-4
        tau_c: 0.01                   # N m [assumed]
        winding_temperature: 70.0     # C [assumed]
        copper_coefficient: 0.00393     # 1/K, annealed copper [spec]
        i_max: 10.90
        speed_max: 628.3
      inverter:                       # [assumed], see the header
        v_threshold: 0.9
        r_on: 0.2
        switching_energy: 4.0e-5
        switching_frequency: 8000.0
cabinet:
  dc_bus: 560.0              # V; 400 V three-phase mains, rectified (400 * sqrt(2) = 566 V) [assumed]
  dc_link: per_drive         # each drive its own link and brake chopper [assumed]
  supply_efficiency: 0.96    # rectifier and supply [assumed]
  auxiliary_power: 600.0     # W; KUKA-class robots idling with servos on draw 567..751 W [meas]
                             # (CTU-IIG GeneratorOfRoboticCells dataset, Skoda welding cell); the
                             # holding copper loss inside that figure is only a few watts in this
                             # model, so the idle draw is taken as the controller's constant draw
tcp: [0.0, 0.0, 0.0]         # the flange centre (no tool)
poses:
  # q in rad; KUKA axis values A1..A6 in deg beside each (q1 = -A1).
  home: [0.0, -1.5707963267948966, 1.5707963267948966, 0.0, 0.0, 0.0]
                             # A = (0, -90, 90, 0, 0, 0): upper arm vertical, forearm horizontal
  # The default demo motion of `robot-energy sweep kr5_arc` (poses `start` -> `goal`): a large
  # point-to-point move of all six axes in the spirit of the paper's test motion, lifting the arm
  # (so the drives do net work against gravity at every duration). A1 moves 150 deg,
  # which at 154 deg/s takes 0.97 s of cruise; with an acceleration phase of a quarter of the
  # duration the minimum duration is about 1.3 s, the paper's shortest duration.
  start: [-1.5707963267948966, -0.7853981633974483, 0.7853981633974483, 0.7853981633974483, -0.7853981633974483, 1.5707963267948966]
                             # A = (90, -45, 45, 45, -45, 90): reaching forward and low
  goal: [1.0471975511965976, -2.0943951023931957, 1.9198621771937625, -0.7853981633974483, 0.7853981633974483, -1.0471975511965976]
                             # A = (-60, -120, 110, -45, 45, -60): lifted up and back
  stretched: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
                             # A = 0: arm horizontal, flange at (1.515, 0, 0.520) m
