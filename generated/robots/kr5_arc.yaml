# KUKA KR 5 arc: six-axis arc-welding robot, 5 kg payload, 1.412 m reach, 127 kg including the
# fixed base.
#
# Tags used in the comments:
#   [spec]     a manufacturer figure (directly or through a third-party package that copies it);
#   [meas]     measured or identified on a real robot;
#   [CAD]      computed from a CAD model;
#   [estimate] derived by a stated method from the above;
#   [assumed]  a choice made here, without a source, and said so.
#
# KINEMATICS [spec]. Standard DH (MODEL.md section 1: T = Rz(theta) Tz(d) Tx(a) Rx(alpha)). The
# link lengths are those of the KR 5 arc table in the ARTE toolbox (robots/KUKA/KR5_arc/
# parameters.m) and of the ROS-Industrial kuka_experimental package (kuka_kr5_support,
# kr5_arc_macro.xacro); robotics-toolbox-python's KR5 model has the same numbers. The frames are
# exactly ARTE's frames; only the offsets differ, chosen so that the joint values are KUKA's axis
# values:
#   q2 = A2, q3 = A3, q4 = A4, q5 = A5, q6 = A6, and q1 = -A1.
# ARTE uses theta2 = q2 - pi/2 and theta3 = q3, which makes its q2 = A2 + 90 deg and
# q3 = A3 - 90 deg (and ARTE applies KUKA's A3 range to its shifted q3, a bug not copied here).
# Here theta2 = q2 (offset 0) and theta3 = q3 - pi/2.
# Joint 1 is the one exception: KUKA's A1 turns clockwise seen from above (the URDF's joint_a1
# axis is -z), while standard DH turns joint 1 about +z0 of the base frame. Making q1 = A1 would
# need a base frame with z pointing down (and gravity +z); keeping the base frame equal to KUKA's
# robot base frame (z up, x forward) was judged more useful, so q1 = -A1. The A1 range is
# symmetric (+-155 deg), so the limits are the same either way; only poses copied from a
# controller need A1's sign flipped (the poses below list the A-values beside them).
# Check (pinned by tests/kr5_kinematics.rs): A = 0 (the URDF's all-zero, stretched pose) puts the
# flange at (1.515, 0, 0.520) m; A = (0, -90, 90, 0, 0, 0) deg puts it at (0.915, 0, 1.120) m.
#
# INERTIAL VALUES [CAD]. No inertial data for this robot is published (the ROS-Industrial URDF's
# inertial tags total only 17.3 kg of moving links and put several centres of mass outside their
# links, so they are not used). As the paper did in SolidWorks, every link's mass, centre of mass
# and inertia tensor come from its CAD solid at one uniform density: the closed STL meshes of the
# Robotics Toolbox data package rtb-data 2.0.0 (PyPI, MIT licence), rtbdata/meshes/KUKA/KR5_arc/
# link0.stl .. link6.stl, at 1937.2 kg/m^3, the density that makes the seven solids (with the
# fixed base link0, 53.87 kg, which is not in this file) weigh the robot's 127 kg [spec]. Computed
# by tools/meshes/kr5_from_rtb.py, which runs
#   robot-energy mass-properties link0.stl .. link6.stl --total-mass 127 --repair --json
# and checks that the meshes are in this file's frames (they are drawn in ARTE's frames, which
# are these: same a, alpha, d) and that every joint axis passes through both links it connects.
# --repair: link1 has a patch of 98 triangles facing inwards (flipped back), link2 four hairline
# holes (closed with 4.4e-9 m^2 of triangles); the others are used as they are.
# Limits of the method: uniform density is a model (motors are denser than cast housings, hollow
# castings lighter than solid envelopes), and link6 is only the flange ring (14 g). Cross-check: the
# mass split (base 53.9, links 25.7, 18.5, 22.1, 5.4, 1.5 kg) agrees with a KUKA KR 6-2 CAD export
# scaled to 127 kg (base 56.1, A1 column with motors 1 and 2 32.6, upper arm 16.1, A3 arm with
# motors 3 to 6 19.2, wrist 2.3, A6 and flange 0.7 kg).
#
# DRIVES [estimate]. KUKA does not publish gear ratios or motor data. Motors are real catalogue
# servos of the right size, with their catalogue constants [spec]:
#   A1-A3: Siemens 1FT7044-AK7 (SINAMICS S120 1FT7 Configuration Manual (PFT7S) 01/2009,
#          Table 4-8): 6000 rpm rated, 2p = 6 poles, M0 = 5 Nm (100 K), M_max = 23 Nm,
#          I_max = 30 A rms, kT = 0.88 Nm/A rms, kE = 57 V rms (line) per 1000 rpm,
#          R_ph = 0.61 ohm at 20 C, rotating-field inductance L_D = 4.2 mH,
#          J = 6.3e-4 kg m^2 with holding brake (5.43e-4 without).
#   A4-A6: Wittenstein alpha premo, 320 V, stator 1D (premo SP operating manual, revision 02,
#          Tbl-16): p = 4 pole pairs, T0 = 1.09 Nm, T_max = 2.76 Nm, I_max = 7.71 A rms,
#          Kt = 0.41 Nm/A rms, Ke = 25.0 V rms per 1000 rpm, terminal-terminal R_tt = 7.48 ohm and
#          L_tt = 10.2 mH, J = 0.52 kg cm^2 with brake (0.46 without), no-load speed 8855 rpm.
# Conversions to the dq model of MODEL.md section 3 (amplitude-invariant Park transform, so
# tau_e = 3/2 p psi_m i_q with i_q the phase-current amplitude):
#   rs = phase resistance (R_tt / 2 for a star winding); ld = lq = phase inductance
#   (L_tt / 2; surface magnets, so no saliency) [assumed Ld = Lq];
#   psi_m = kE * sqrt(2/3) / (p * 2 pi * 1000/60) from the 20 C voltage constant, consistent with
#   the 20 C resistance (1FT7044: 0.1481 Wb; the hot kT gives 0.1383 Wb; premo 1D: 0.04873 Wb,
#   and 3/2 * 4 * 0.04873 * sqrt(2) = 0.413 Nm/A rms reproduces its Kt = 0.41);
#   i_max = sqrt(2) * I_max rms (dq amplitude); speed_max = 6000 rpm = 628.3 rad/s for both types
#   (the 1FT7044-AK7's rated speed; premo 1D's no-load speed at 320 V is 8855 rpm) [assumed].
# Gear ratio = motor top speed / axis top speed = 628.3 rad/s / qd_max [estimate]; the direction
# (sign) is unknown and taken positive [assumed]. Viscous friction at the motor shaft
# b = 1e-4 N m s/rad (0.06 Nm at 6000 rpm, about 3 % of the rated torque) [assumed]. Gear
# efficiency 1 (the paper's ideal gear) [assumed].
name: kr5_arc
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
    drive:
      gear_ratio: 233.76              # 628.3 / 2.6878 [estimate]
      gear_efficiency: 1.0            # [assumed]
      motor:                          # Siemens 1FT7044-AK7 [spec], converted as in the header
        pole_pairs: 3
        rs: 0.61                      # ohm
        ld: 0.0042                    # H
        lq: 0.0042                    # H
        psi_m: 0.1481                 # Wb
        j: 6.3e-4                     # kg m^2, with brake
        b: 1.0e-4                     # N m s/rad [assumed]
        tau_c: 0.0                    # [assumed]
        i_max: 42.43                  # A, sqrt(2) * 30 A rms
        speed_max: 628.3              # rad/s, 6000 rpm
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
    drive:
      gear_ratio: 233.76              # 628.3 / 2.6878 [estimate]
      gear_efficiency: 1.0
      motor:                          # Siemens 1FT7044-AK7 [spec]
        pole_pairs: 3
        rs: 0.61
        ld: 0.0042
        lq: 0.0042
        psi_m: 0.1481
        j: 6.3e-4
        b: 1.0e-4
        tau_c: 0.0
        i_max: 42.43
        speed_max: 628.3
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
    drive:
      gear_ratio: 157.89              # 628.3 / 3.9794 [estimate]
      gear_efficiency: 1.0
      motor:                          # Siemens 1FT7044-AK7 [spec]
        pole_pairs: 3
        rs: 0.61
        ld: 0.0042
        lq: 0.0042
        psi_m: 0.1481
        j: 6.3e-4
        b: 1.0e-4
        tau_c: 0.0
        i_max: 42.43
        speed_max: 628.3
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
    drive:
      gear_ratio: 104.96              # 628.3 / 5.9865 [estimate]
      gear_efficiency: 1.0
      motor:                          # Wittenstein premo 320 V stator 1D [spec]
        pole_pairs: 4
        rs: 3.74                      # ohm, 7.48 / 2
        ld: 0.0051                    # H, 10.2 mH / 2
        lq: 0.0051
        psi_m: 0.04873                # Wb
        j: 5.2e-5                     # kg m^2, with brake
        b: 1.0e-4                     # [assumed]
        tau_c: 0.0
        i_max: 10.90                  # A, sqrt(2) * 7.71 A rms
        speed_max: 628.3              # rad/s [assumed]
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
    drive:
      gear_ratio: 93.75               # 628.3 / 6.7021 [estimate]
      gear_efficiency: 1.0
      motor:                          # Wittenstein premo 320 V stator 1D [spec]
        pole_pairs: 4
        rs: 3.74
        ld: 0.0051
        lq: 0.0051
        psi_m: 0.04873
        j: 5.2e-5
        b: 1.0e-4
        tau_c: 0.0
        i_max: 10.90
        speed_max: 628.3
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
    drive:
      gear_ratio: 49.93               # 628.3 / 12.584 [estimate]
      gear_efficiency: 1.0
      motor:                          # Wittenstein premo 320 V stator 1D [spec]
        pole_pairs: 4
        rs: 3.74
        ld: 0.0051
        lq: 0.0051
        psi_m: 0.04873
        j: 5.2e-5
        b: 1.0e-4
        tau_c: 0.0
        i_max: 10.90
        speed_max: 628.3
cabinet:
  dc_bus: 560.0              # V; 400 V three-phase mains, rectified (400 * sqrt(2) = 566 V) [assumed]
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
  # The paper's motion (`--from paper_start --to paper_goal`). The paper publishes no poses: it
  # says only that the motion is point to point, all six joints synchronised, with a
  # trapezoidal speed profile (zero-order acceleration, its Fig. 6), and Table 1 lists the
  # "robot velocity" at each duration: 0.1143, 0.0965, 0.0943, 0.0905, 0.0889, 0.0630 m/s at
  # 1.3, 1.4, 1.5, 1.6, 1.7, 2.0 s. A synchronised joint-space motion has a fixed TCP path, so
  # its mean TCP speed is path length / T; Table 1's v T is 0.149, 0.135, 0.142, 0.145, 0.151,
  # 0.126 m, mean 0.141 m. Chosen here [estimate]: every axis moves the same angle about the
  # `home` pose, A from home + 2 deg to home - 2 deg (the direction that lifts the arm, as the
  # default motion does), which gives a TCP path of 0.1406 m
  # (measured with `robot-energy energy ... --json`, tcp_speed_mean_mps times T), the whole
  # degree nearest to 0.141 m. Mean speeds: 0.108, 0.100, 0.094, 0.088, 0.083, 0.070 m/s
  # (-5, +4, -1, -3, -7, +12 % from Table 1; tests/energy_paper_motion.rs).
  paper_start: [-0.03490658503988659, -1.53588974175501, 1.6057029118347832, 0.03490658503988659, 0.03490658503988659, 0.03490658503988659]
                             # A = (2, -88, 92, 2, 2, 2)
  paper_goal: [0.03490658503988659, -1.6057029118347832, 1.53588974175501, -0.03490658503988659, -0.03490658503988659, -0.03490658503988659]
                             # A = (-2, -92, 88, -2, -2, -2): the arm is lifted by 6 J of potential energy
