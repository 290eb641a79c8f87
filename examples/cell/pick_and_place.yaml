# A two-robot cell (docs/program-format.md): a KUKA KR 5 arc takes a part from a conveyor and
# puts it on a fixture; a Franka Panda takes it from the fixture to an outfeed tray. One
# interlock: the Panda may reach into the fixture only after the KR 5 arc has let go of the
# part and left. The line's cycle time is 8 s. Joint values are illustrative (each robot's
# own joint space), in degrees.
cycle_time: 8.0
robots:
  loader:
    robot: kr5_arc
    start: home
    moves:
      - to: [-60deg, -60deg, 100deg, 0deg, 50deg, 0deg]      # 0: above the conveyor
      - to: [-60deg, -50deg, 105deg, 0deg, 35deg, 0deg]      # 1: down to the part
        payload_mass: 3.0                                     #    gripped at the end: 3 kg
      - dwell: 0.4                                            # 2: gripper closes
      - to: [60deg, -75deg, 95deg, 0deg, 70deg, 0deg]        # 3: over to the fixture
        profile: scurve
      - to: [60deg, -60deg, 100deg, 0deg, 50deg, 0deg]       # 4: down into the fixture
        payload_mass: 0.0                                     #    released at the end
      - dwell: 0.3                                            # 5: gripper opens
      - to: [60deg, -75deg, 95deg, 0deg, 70deg, 0deg]        # 6: up out of the fixture
      - to: home                                              # 7: back to the start pose
  unloader:
    robot: panda
    start: ready
    moves:
      - to: [40deg, 10deg, 0deg, -120deg, 0deg, 130deg, 45deg]    # 0: waits above the fixture
      - to: [40deg, 30deg, 0deg, -110deg, 0deg, 140deg, 45deg]    # 1: down to the part
        payload_mass: 3.0
      - dwell: 0.3                                                # 2: gripper closes
      - to: [-50deg, 0deg, 0deg, -130deg, 0deg, 130deg, 45deg]    # 3: over to the outfeed
        payload_mass: 0.0
      - to: ready                                                 # 4: back to the start pose
sync:
  # The Panda goes down into the fixture only after the KR 5 arc is up out of it.
  - {after: loader.6, before: unloader.1}
