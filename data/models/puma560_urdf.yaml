# PUMA 560, Stanford CS225A course kit model (the default model).
# Source: the CS225A PUMA kit's parameter file puma560.prm (2007-08 kit); actuator torque limits
# as in the Stanford SAI2 PUMA model. Every number below is the kit's; SI units, radians.
# Format: docs/model-format.md.
#
# Links 1 and 3 break the triangle inequality as published (link 1: Ixx = Iyy = 0 < Izz = 0.35;
# link 3: 0.192 + 0.0154 < 0.212). They load with a warning and are built exactly: see
# docs/plant.md, "Non-realizable inertias".
#
# Exported by osclab export-urdf from puma560.yaml.
# Format: docs/model-format.md, "URDF".
name: "PUMA 560 (CS225A course kit)"
urdf: "puma560.urdf"
base: base
tip: tool
gravity: [0, 0, -9.81]
motors:
  "waist": {reflected_inertia: 1.14}
  "shoulder": {reflected_inertia: 4.71}
  "elbow": {reflected_inertia: 0.83}
  "wrist1": {reflected_inertia: 0.2}
  "wrist2": {reflected_inertia: 0.179}
  "wrist3": {reflected_inertia: 0.193}
friction:
  "waist": {viscous: 10, coulomb_pos: 2.5, coulomb_neg: -2.5, static: 5}
  "shoulder": {viscous: 10, coulomb_pos: 2.5, coulomb_neg: -2.5, static: 5}
  "elbow": {viscous: 5, coulomb_pos: 1.2, coulomb_neg: -1.2, static: 2.5}
  "wrist1": {viscous: 1, coulomb_pos: 0.2, coulomb_neg: -0.2, static: 0.5}
  "wrist2": {viscous: 0.5, coulomb_pos: 0.1, coulomb_neg: -0.1, static: 0.2}
  "wrist3": {viscous: 0.5, coulomb_pos: 0.1, coulomb_neg: -0.1, static: 0.2}
end_effector:
  operational_point: [0, 0, 0.1]
friction_model: {coulomb_velocity: 0.001, stribeck_velocity: 0.05}
joint_stops: {stiffness: 10000, dissipation: 1}
