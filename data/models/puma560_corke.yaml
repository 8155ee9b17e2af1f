# PUMA 560, consensus parameters.
# Source: P. Corke and B. Armstrong-Helouvry, "A search for consensus among model parameters
# reported for the PUMA 560 robot", ICRA 1994, as published in Corke's Robotics Toolbox (Puma560).
# SI units; angles as written there.
# Motor data are on the motor side (rotor inertia Jm, gear ratio G, viscous B, Coulomb Tc+/Tc-):
# the loader reflects them to the link side (Jm G^2, B G^2, |G| Tc). Format: docs/model-format.md.
#
# Link 1 (mass 0, Iyy = 0.35 about its joint axis, Ixx = Izz = 0) breaks the triangle inequality;
# it loads with a warning and is built exactly (docs/plant.md).
name: PUMA 560 (Corke & Armstrong-Helouvry consensus)
source: Corke & Armstrong-Helouvry, ICRA 1994 / Robotics Toolbox Puma560
convention: standard          # row i = d(i), a(i), alpha(i); joint i rotates about z(i-1)
gravity: [0, 0, -9.81]

joints:
  - name: waist
    dh: {d: 0, a: 0, alpha: pi/2, theta_offset: 0}
    link:
      mass: 0
      com: [0, 0, 0]
      inertia: {xx: 0, yy: 0.35, zz: 0}
    motor: {rotor_inertia: 200e-6, gear_ratio: -62.6111}
    friction: {side: motor, viscous: 1.48e-3, coulomb_pos: 0.395, coulomb_neg: -0.435}
    limits: {q_min: -160 deg, q_max: 160 deg}

  - name: shoulder
    dh: {d: 0, a: 0.4318, alpha: 0, theta_offset: 0}
    link:
      mass: 17.4
      com: [-0.3638, 0.006, 0.2275]
      inertia: {xx: 0.13, yy: 0.524, zz: 0.539}
    motor: {rotor_inertia: 200e-6, gear_ratio: 107.815}
    friction: {side: motor, viscous: 0.817e-3, coulomb_pos: 0.126, coulomb_neg: -0.071}
    limits: {q_min: -45 deg, q_max: 225 deg}

  - name: elbow
    dh: {d: 0.15005, a: 0.0203, alpha: -pi/2, theta_offset: 0}
    link:
      mass: 4.8
      com: [-0.0203, -0.0141, 0.070]
      inertia: {xx: 0.066, yy: 0.086, zz: 0.0125}
    motor: {rotor_inertia: 200e-6, gear_ratio: -53.7063}
    friction: {side: motor, viscous: 1.38e-3, coulomb_pos: 0.132, coulomb_neg: -0.105}
    limits: {q_min: -225 deg, q_max: 45 deg}

  - name: wrist1
    dh: {d: 0.4318, a: 0, alpha: pi/2, theta_offset: 0}
    link:
      mass: 0.82
      com: [0, 0.019, 0]
      inertia: {xx: 1.8e-3, yy: 1.3e-3, zz: 1.8e-3}
    motor: {rotor_inertia: 33e-6, gear_ratio: 76.0364}
    friction: {side: motor, viscous: 71.2e-6, coulomb_pos: 11.2e-3, coulomb_neg: -16.9e-3}
    limits: {q_min: -110 deg, q_max: 170 deg}

  - name: wrist2
    dh: {d: 0, a: 0, alpha: -pi/2, theta_offset: 0}
    link:
      mass: 0.34
      com: [0, 0, 0]
      inertia: {xx: 0.3e-3, yy: 0.4e-3, zz: 0.3e-3}
    motor: {rotor_inertia: 33e-6, gear_ratio: 71.923}
    friction: {side: motor, viscous: 82.6e-6, coulomb_pos: 9.26e-3, coulomb_neg: -14.5e-3}
    limits: {q_min: -100 deg, q_max: 100 deg}

  - name: wrist3
    dh: {d: 0, a: 0, alpha: 0, theta_offset: 0}
    link:
      mass: 0.09
      com: [0, 0, 0.032]
      inertia: {xx: 0.15e-3, yy: 0.15e-3, zz: 0.04e-3}
    motor: {rotor_inertia: 33e-6, gear_ratio: 76.686}
    friction: {side: motor, viscous: 36.7e-6, coulomb_pos: 3.96e-3, coulomb_neg: -10.5e-3}
    limits: {q_min: -266 deg, q_max: 266 deg}
# No tool: the operational point is the origin of frame 6.
