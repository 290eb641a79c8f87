name: ui_arm
dh_convention: standard
joints:
  - name: q1
    a: 0.5
    alpha: 0.0
    d: 0.0
    dee: 1.0
    link:
      mass: 1.0
      com: [-0.25, 0.0, 0.0]
      inertia: {xx: 0.001, yy: 0.02, zz: 0.02, xy: 0.0, xz: 0.0, yz: 0.0}
