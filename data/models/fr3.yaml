# Franka Research 3 (FR3): the arm to its flange (fr3_link8), from fr3.urdf beside this file.
# Numbers: frankarobotics/franka_description, tag 1.0.1 (commit 566ba44); every value is in fr3.urdf,
# copied digit for digit from ../shared/reference/arms.md, section 1.
# Licence: Apache License 2.0. NOTICE: Copyright 2023 Franka Robotics GmbH.
#
# What the URDF does not carry: Franka publishes no rotor inertias (motors: none here), and the
# description's joint friction (damping 0.003 N m s/rad, friction 0.2 N m on every joint, read from
# the URDF's <dynamics>) is marked simulation-only. The tool point is the flange's origin.
# Note: q = 0 is outside the limits of joints 4 and 6 (arms.md, section 5.3).
# Format: docs/model-format.md, "URDF".
name: Franka Research 3 (FR3)
source: franka_description 1.0.1 (Apache-2.0), via ../shared/reference/arms.md
urdf: fr3.urdf
base: base
tip: fr3_link8
gravity: [0, 0, -9.81]
