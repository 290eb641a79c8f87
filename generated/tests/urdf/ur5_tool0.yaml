# The shipped UR5 URDF with its chain ending at `tool0`, for tests/urdf.rs: robot! on a YAML
# that takes its arm from a URDF.
name: ur5_tool0
urdf: ../../robots/urdf/ur5.urdf
tip: tool0
