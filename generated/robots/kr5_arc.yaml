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
# DRIVES. KUKA publishes no gear ratio, motor, gear, friction or amplifier data for this robot
# (its specification, Spez KR 5 arc V2 of 23.05.2014, gives payload, mass, ranges and speeds;
# the wrist load diagram could not be read in any stored copy). Every drive number below is a
# catalogue part of the right size [spec] or an estimate from published measurements of
# comparable arms [estimate]; docs/research/kr5-drive-data.md has the derivation, the sources
# and the alternatives that were rejected.
# Motors, real catalogue servos with their catalogue constants [spec]:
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
# Gear ratios [estimate], sized by torque, speed checked. What each axis must carry: the static
# gravity torque of the CAD links with the 5 kg payload 0.1 m beyond the flange [assumed
# load-centre distance], scanned over A2..A5 (A2 350 N m, or 428 with a 12 kg supplementary
# load on the arm [assumed]; A3 92-99; A4/A5 11.0), plus the axis inertia reaching qd_max in
# 0.3 s [assumed] for the peak. Wrist: KUKA's permissible wrist moments were not found; those of
# comparable arms [spec] (Yaskawa EA1900N, 3 kg: 8.8/8.8/2.9 N m, manual HW0482170 sec. 6.1;
# OTC NB04L-02, 4 kg: 10.1/10.1/2.94 N m, sec. 2.1.3; Yaskawa MA2010, 10 kg: 22/22/9.8 N m,
# sec. 7.4) interpolated to 5 kg give 11/11/5 N m [estimate] (the payload's own 11.0 N m), and
# their permissible inertias 0.35/0.35/0.05 kg m^2 at 20-40 rad/s^2 a peak of 25/25/10 N m.
#   axis  N    N*M_max  N*M0*eta_f  peak need  continuous need  motor rpm at qd_max  N^2 J_m
#   A1   100   2300     425         400        ~100 (dynamic)   2567                 6.30 kg m^2 (arm 12-47)
#   A2   120   2760     510         700        350-428          3080                 9.07 (arm 26-36)
#   A3   100   2300     425         190        99               3800                 6.30 (arm 6.5)
#   A4    60    166      52          25        11               3430                 0.19
#   A5    60    166      52          25        11               3840                 0.19
#   A6    48    132      42          10        5                5768                 0.12
# All motor speeds stay under the 6000 rpm (628.3 rad/s) speed_max; A6's 721 deg/s allows at
# most N = 49.9. The direction (sign) of each gear is unknown and taken positive [assumed].
# Gear efficiency [estimate]: forward 0.85 on A1-A3 (RV/cycloidal class), 0.80 on the wrist:
# the load-proportional part only, because the joint friction below carries the no-load running
# torque. Catalogue totals at rated torque, for comparison: Harmonic Drive units 78 % (HFUC-20-80,
# 1000 rpm, 20 C; Harmonic Drive AG, CSD-2A engineering data 1019659, p. 24) and 50-63 %
# (SHG-20-80-2UH; manual 1021387, p. 36); with the joint friction below, A2 at 350 N m and
# 1 rad/s transmits 350 / (350/0.85 + 29.4 + 13.7) = 77 % in total. Backward 2 - 1/forward
# (the same loss coefficient in both directions; Giberti, Cinquemani, Legnani, Mechatronics 20
# (2010)): 0.8235 and 0.75.
# Joint friction [estimate] from [meas]: the joint-side Coulomb and viscous friction of two
# identified arms, interpolated in log payload to 5 kg (the geometric mean; sqrt(2 x 15) = 5.5):
#   Staubli TX40 (2 kg) [meas]: coulomb 7.14, 8.26, 6.34, 2.48, 3.03, 0.282 N m; viscous 8.05,
#     5.53, 1.97, 1.11, 1.86, 0.65 N m s/rad (FIGAROH examples, staubli_tx40 TX40_config.yaml,
#     "additional parameters provided by Staubli for the TX40");
#   Manutec r3 (15 kg) [meas]: Modelica Standard Library, MultiBody.Examples.Systems.RobotR3:
#     axes 1-3 at the motor, Rv0 = 0.4/0.5/0.7 N m, Rv1 = 0.13/160, 0.1/130, 0.2/130 N m s/rad,
#     ratios 105/210/60, so 42/105/42 N m and 8.96/33.9/5.54 N m s/rad at the joint; axes 4-6 at
#     the joint, 21.8/30.1/10.9 N m and 9.8/0.03/3.92 N m s/rad.
# Uncertain by a factor of 2 either way (temperature alone changes joint friction about twofold:
# Nevmerzhitskiy et al., J. Robotics 2019, 6931563, a KUKA KR10 joint between 25 and 65 C). A5's
# viscous 0.236 is low because the r3's axis 5 value (0.03) is. Motor b and tau_c are 0
# [assumed]: both identifications lump motor, bearing and gear friction into the joint values.
# Windings [estimate]: 60 C (rs x 1.157). The motors run at 17-67 % of M0 in this arm's poses, a
# rise of about 100 K x (T/M0)^2 over the cell; a KUKA KR10 joint motor ran between 25 and 65 C
# (Nevmerzhitskiy 2019). copper_coefficient 0.00393 1/K [spec]: annealed copper (IEC 60028).
# Inverter [estimate], one per drive, of the 1200 V / 25 A IGBT4 six-pack class (Infineon
# F12-25R12KT4G Technical Information [spec]: V_CEsat 2.15 V at 25 A and 125 C, E_on 2.30 mJ at
# 25 A and 600 V): v_threshold 0.9 V (IGBT V_CE0 and diode V_F0 of the class, averaged);
# r_on 0.04 ohm (IGBT (2.15 - 0.85)/25 = 0.052, diode about 0.03, averaged); switching_energy
# (E_on 2.3 + E_off ~2.0 + E_rec ~1.3 mJ) / 25 A x 560/600 = 2.1e-4 J/A; switching_frequency
# 8 kHz, the default PWM of a current servo-drive class (Beckhoff AX8000, object 3243:0A) [spec];
# KUKA's own amplifiers' values were not found.
# Cabinet: one supply and one DC link with one ballast resistor for all axes (KR C2 power supply
# KPS with its "ballast switch", KR C4 KUKA Power Pack [spec, via third-party manuals]), so the
# axes exchange energy over the link and, with no grid feedback as standard, surplus braking
# energy is burnt: `--regen none` is this cabinet's policy (`net`, the CLI default, is the
# paper's). Supply efficiency 0.98 [estimate]: a B6 diode bridge (two diodes of ~1 V at 560 V,
# 0.35 %) plus choke and cabling (~1 %).
# WHICH NUMBER MOVES THE RESULT MOST: the joint friction. Measured one at a time with
# tools/sensitivity/kr5_losses.py (drive energy `energy_j`, trapezoid, regeneration net, at
# 1.5 s; the paper's motion paper_start -> paper_goal / the default start -> goal):
#   this file                                    55.5 J / 413.9 J
#   joint friction off / x0.5 / x2               -64 / -36 / +95 %    -62 / -32 / +74 %
#   inverter off / at 4 kHz / at 16 kHz          -53 / -17 / +34 %    -11 /  -3 /  +7 %
#   gear ratios speed-sized (234 ... 50)         -35 %                 -6 %
#   gear efficiency 1 (backward = forward)       -20 % (0 %)          -21 % (-0.3 %)
#   windings at 20 C / 100 C                      -3 / +3 %            -1 / +1 %
#   supply efficiency 1                           -2 %                 -2 %
#   regeneration none / none on per-drive links    0 / 0 %             +4 / +15 %
# Joint friction is also the least certain number here (a factor of 2). On the slow paper
# motion the inverter comes second: the drives hold the arm against gravity all the time, and
# the threshold and switching terms (2.58 V x |i| per phase) cost more than the copper. The
# regeneration policy, the largest lever of the loss-free file, moves little: friction and the
# gears take most of the braking energy before it reaches the DC link.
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
    friction: {coulomb: 17.3, viscous: 8.49} # joint side, N m and N m s/rad [estimate] (header)
    drive:
      gear_ratio: 100.0           # [estimate] torque-sized; 2567 rpm at qd_max
      gear_efficiency: 0.85       # forward [estimate] (header)
      gear_efficiency_backward: 0.8235 # 2 - 1/forward [estimate]
      motor:                          # Siemens 1FT7044-AK7 [spec], converted as in the header
        pole_pairs: 3
        rs: 0.61                      # ohm
        ld: 0.0042                    # H
        lq: 0.0042                    # H
        psi_m: 0.1481                 # Wb
        j: 6.3e-4                     # kg m^2, with brake
        b: 0.0                        # [assumed] friction lumped at the joint (header)
        tau_c: 0.0                    # [assumed] (header)
        winding_temperature: 60.0     # C [estimate] (header)
        copper_coefficient: 0.00393   # 1/K, annealed copper [spec] (header)
        i_max: 42.43                  # A, sqrt(2) * 30 A rms
        speed_max: 628.3              # rad/s, 6000 rpm
      inverter:                       # 1200 V / 25 A IGBT4 class at 8 kHz [estimate] (header)
        v_threshold: 0.9              # V
        r_on: 0.04                    # ohm
        switching_energy: 2.1e-4      # J/A at 560 V
        switching_frequency: 8000.0   # Hz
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
    friction: {coulomb: 29.4, viscous: 13.7} # joint side, N m and N m s/rad [estimate] (header)
    drive:
      gear_ratio: 120.0           # [estimate] torque-sized; 3080 rpm at qd_max
      gear_efficiency: 0.85       # forward [estimate] (header)
      gear_efficiency_backward: 0.8235 # 2 - 1/forward [estimate]
      motor:                          # Siemens 1FT7044-AK7 [spec]
        pole_pairs: 3
        rs: 0.61
        ld: 0.0042
        lq: 0.0042
        psi_m: 0.1481
        j: 6.3e-4
        b: 0.0                        # [assumed] friction lumped at the joint (header)
        tau_c: 0.0                    # [assumed] (header)
        winding_temperature: 60.0     # C [estimate] (header)
        copper_coefficient: 0.00393   # 1/K, annealed copper [spec] (header)
        i_max: 42.43
        speed_max: 628.3
      inverter:                       # 1200 V / 25 A IGBT4 class at 8 kHz [estimate] (header)
        v_threshold: 0.9              # V
        r_on: 0.04                    # ohm
        switching_energy: 2.1e-4      # J/A at 560 V
        switching_frequency: 8000.0   # Hz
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
    friction: {coulomb: 16.3, viscous: 3.30} # joint side, N m and N m s/rad [estimate] (header)
    drive:
      gear_ratio: 100.0           # [estimate] torque-sized; 3800 rpm at qd_max
      gear_efficiency: 0.85       # forward [estimate] (header)
      gear_efficiency_backward: 0.8235 # 2 - 1/forward [estimate]
      motor:                          # Siemens 1FT7044-AK7 [spec]
        pole_pairs: 3
        rs: 0.61
        ld: 0.0042
        lq: 0.0042
        psi_m: 0.1481
        j: 6.3e-4
        b: 0.0                        # [assumed] friction lumped at the joint (header)
        tau_c: 0.0                    # [assumed] (header)
        winding_temperature: 60.0     # C [estimate] (header)
        copper_coefficient: 0.00393   # 1/K, annealed copper [spec] (header)
        i_max: 42.43
        speed_max: 628.3
      inverter:                       # 1200 V / 25 A IGBT4 class at 8 kHz [estimate] (header)
        v_threshold: 0.9              # V
        r_on: 0.04                    # ohm
        switching_energy: 2.1e-4      # J/A at 560 V
        switching_frequency: 8000.0   # Hz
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
    friction: {coulomb: 7.35, viscous: 3.30} # joint side, N m and N m s/rad [estimate] (header)
    drive:
      gear_ratio: 60.0            # [estimate] torque-sized; 3430 rpm at qd_max
      gear_efficiency: 0.80       # forward [estimate] (header)
      gear_efficiency_backward: 0.75 # 2 - 1/forward [estimate]
      motor:                          # Wittenstein premo 320 V stator 1D [spec]
        pole_pairs: 4
        rs: 3.74                      # ohm, 7.48 / 2
        ld: 0.0051                    # H, 10.2 mH / 2
        lq: 0.0051
        psi_m: 0.04873                # Wb
        j: 5.2e-5                     # kg m^2, with brake
        b: 0.0                        # [assumed] friction lumped at the joint (header)
        tau_c: 0.0                    # [assumed] (header)
        winding_temperature: 60.0     # C [estimate] (header)
        copper_coefficient: 0.00393   # 1/K, annealed copper [spec] (header)
        i_max: 10.90                  # A, sqrt(2) * 7.71 A rms
        speed_max: 628.3              # rad/s [assumed]
      inverter:                       # 1200 V / 25 A IGBT4 class at 8 kHz [estimate] (header)
        v_threshold: 0.9              # V
        r_on: 0.04                    # ohm
        switching_energy: 2.1e-4      # J/A at 560 V
        switching_frequency: 8000.0   # Hz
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
    friction: {coulomb: 9.55, viscous: 0.236} # joint side, N m and N m s/rad [estimate] (header)
    drive:
      gear_ratio: 60.0            # [estimate] torque-sized; 3840 rpm at qd_max
      gear_efficiency: 0.80       # forward [estimate] (header)
      gear_efficiency_backward: 0.75 # 2 - 1/forward [estimate]
      motor:                          # Wittenstein premo 320 V stator 1D [spec]
        pole_pairs: 4
        rs: 3.74
        ld: 0.0051
        lq: 0.0051
        psi_m: 0.04873
        j: 5.2e-5
        b: 0.0                        # [assumed] friction lumped at the joint (header)
        tau_c: 0.0                    # [assumed] (header)
        winding_temperature: 60.0     # C [estimate] (header)
        copper_coefficient: 0.00393   # 1/K, annealed copper [spec] (header)
        i_max: 10.90
        speed_max: 628.3
      inverter:                       # 1200 V / 25 A IGBT4 class at 8 kHz [estimate] (header)
        v_threshold: 0.9              # V
        r_on: 0.04                    # ohm
        switching_energy: 2.1e-4      # J/A at 560 V
        switching_frequency: 8000.0   # Hz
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
    friction: {coulomb: 1.75, viscous: 1.60} # joint side, N m and N m s/rad [estimate] (header)
    drive:
      gear_ratio: 48.0            # [estimate] torque-sized; 5768 rpm at qd_max
      gear_efficiency: 0.80       # forward [estimate] (header)
      gear_efficiency_backward: 0.75 # 2 - 1/forward [estimate]
      motor:                          # Wittenstein premo 320 V stator 1D [spec]
        pole_pairs: 4
        rs: 3.74
        ld: 0.0051
        lq: 0.0051
        psi_m: 0.04873
        j: 5.2e-5
        b: 0.0                        # [assumed] friction lumped at the joint (header)
        tau_c: 0.0                    # [assumed] (header)
        winding_temperature: 60.0     # C [estimate] (header)
        copper_coefficient: 0.00393   # 1/K, annealed copper [spec] (header)
        i_max: 10.90
        speed_max: 628.3
      inverter:                       # 1200 V / 25 A IGBT4 class at 8 kHz [estimate] (header)
        v_threshold: 0.9              # V
        r_on: 0.04                    # ohm
        switching_energy: 2.1e-4      # J/A at 560 V
        switching_frequency: 8000.0   # Hz
cabinet:
  dc_bus: 560.0              # V; 400 V three-phase mains, rectified (400 * sqrt(2) = 566 V) [estimate]
  dc_link: shared            # one supply and one DC link with one ballast resistor for all axes
                             # (KUKA KR C2 "KPS", KR C4 "KPP") [spec, via third party] (header)
  supply_efficiency: 0.98    # diode rectifier, choke and cabling [estimate] (header)
  auxiliary_power: 600.0     # W; KUKA-class robots idling with servos on draw 567..751 W [meas]
                             # (CTU-IIG GeneratorOfRoboticCells dataset, Skoda welding cell); the
                             # drives' holding loss inside that figure (copper and inverter) is
                             # 8 W at `home` and 43 W stretched in this model, so the idle draw
                             # is taken as the controller's constant draw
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
