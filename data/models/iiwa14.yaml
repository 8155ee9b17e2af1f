# KUKA LBR iiwa 14 R820 (Drake's iiwa14): the arm to its flange (iiwa_link_ee_kuka, the axes of
# link 7), from iiwa14.urdf beside this file.
# Numbers: RobotLocomotion/models iiwa_description/urdf/iiwa14_no_collision.urdf (commit 4723170),
# copied digit for digit from ../shared/reference/arms.md, section 2. The masses are Drake's, not
# KUKA-published. Licences: BSD (iiwa_stack: 2-clause, (c) 2015 Krug & Stoyanov; 3-clause, (c) 2016
# Virga & Esposito) and Drake's BSD 3-Clause for Drake's changes.
#
# What the URDF does not carry: the rotors, from the <transmission> blocks' drake:rotor_inertia and
# drake:gear_ratio (estimates based on the DLR LWR III, says the README); reflected inertia =
# rotor inertia x gear ratio^2. Damping 0.5 N m s/rad on every joint comes from the URDF.
# Format: docs/model-format.md, "URDF".
name: KUKA LBR iiwa 14 R820 (Drake iiwa14)
source: RobotLocomotion/models iiwa_description (BSD), via ../shared/reference/arms.md
urdf: iiwa14.urdf
base: base
tip: iiwa_link_ee_kuka
gravity: [0, 0, -9.81]
motors:
  iiwa_joint_1: {rotor_inertia: 0.0001321, gear_ratio: 160.0}
  iiwa_joint_2: {rotor_inertia: 0.0001321, gear_ratio: 160.0}
  iiwa_joint_3: {rotor_inertia: 0.0001321, gear_ratio: 160.0}
  iiwa_joint_4: {rotor_inertia: 0.0001321, gear_ratio: 160.0}
  iiwa_joint_5: {rotor_inertia: 0.0001321, gear_ratio: 100.0}
  iiwa_joint_6: {rotor_inertia: 0.0000454, gear_ratio: 160.0}
  iiwa_joint_7: {rotor_inertia: 0.0000454, gear_ratio: 160.0}
