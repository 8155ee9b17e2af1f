# PUMA 560, Stanford CS225A course kit model (the default model).
# Source: the CS225A PUMA kit's parameter file puma560.prm (2007-08 kit); actuator torque limits
# as in the Stanford SAI2 PUMA model. Every number below is the kit's; SI units, radians.
# Format: docs/model-format.md.
#
# Links 1 and 3 break the triangle inequality as published (link 1: Ixx = Iyy = 0 < Izz = 0.35;
# link 3: 0.192 + 0.0154 < 0.212). They load with a warning and are built exactly: see
# docs/plant.md, "Non-realizable inertias".
name: PUMA 560 (CS225A course kit)
source: CS225A puma560.prm (2007-08 kit)
convention: modified          # Craig: row i = alpha(i-1), a(i-1), d(i), theta offset(i)
gravity: [0, 0, -9.81]

joints:
  - name: waist
    dh: {alpha: 0, a: 0, d: 0, theta_offset: 0}
    link:
      mass: 34.40
      com: [0, 0, 0]
      inertia: {xx: 0, yy: 0, zz: 0.35}
    motor: {reflected_inertia: 1.140}
    friction: {side: link, viscous: 10.0, coulomb: 2.5, static: 5.0}
    limits: {q_min: -2.7925244444, q_max: 2.7925244444, torque: 97.6}

  - name: shoulder
    dh: {alpha: -pi/2, a: 0, d: 0.2435, theta_offset: 0}
    link:
      mass: 17.40
      com: [0.068, 0.006, -0.016]
      inertia: {xx: 0.13, yy: 0.524, zz: 0.539}
    motor: {reflected_inertia: 4.710}
    friction: {side: link, viscous: 10.0, coulomb: 2.5, static: 5.0}
    limits: {q_min: -3.8920809444, q_max: 0.7504909444, torque: 186.4}

  - name: elbow
    dh: {alpha: 0, a: 0.4318, d: -0.0934, theta_offset: 0}
    link:
      mass: 6.04
      com: [0, -0.143, 0.014]
      inertia: {xx: 0.192, yy: 0.0154, zz: 0.212}
    motor: {reflected_inertia: 0.830}
    friction: {side: link, viscous: 5.0, coulomb: 1.2, static: 2.5}
    limits: {q_min: -0.6981311111, q_max: 4.1887866666, torque: 89.4}

  - name: wrist1
    dh: {alpha: pi/2, a: -0.0203, d: 0.4331, theta_offset: 0}
    link:
      mass: 0.82
      com: [0, 0, -0.019]
      inertia: {xx: 0.0018, yy: 0.0018, zz: 0.0013}
    motor: {reflected_inertia: 0.200}
    friction: {side: link, viscous: 1.0, coulomb: 0.2, static: 0.5}
    limits: {q_min: -2.2689261111, q_max: 3.1415900000, torque: 24.2}

  - name: wrist2
    dh: {alpha: -pi/2, a: 0, d: 0, theta_offset: 0}
    link:
      mass: 0.34
      com: [0, 0, 0]
      inertia: {xx: 0.0003, yy: 0.0003, zz: 0.0004}
    motor: {reflected_inertia: 0.179}
    friction: {side: link, viscous: 0.5, coulomb: 0.1, static: 0.2}
    limits: {q_min: -1.7453277777, q_max: 1.7453277777, torque: 20.1}

  - name: wrist3
    dh: {alpha: pi/2, a: 0, d: 0, theta_offset: 0}
    link:
      mass: 0.09
      com: [0, 0, 0.032]
      inertia: {xx: 0.00015, yy: 0.00015, zz: 0.00004}
    motor: {reflected_inertia: 0.193}
    friction: {side: link, viscous: 0.5, coulomb: 0.1, static: 0.2}
    limits: {q_min: -4.6425718888, q_max: 4.6425718888, torque: 21.3}

# Gripper, rigidly fixed to link 6: frame 0.06 along z6; tip 0.1 further (0.16 from frame 6).
end_effector:
  offset: {alpha: 0, a: 0, d: 0.06, theta_offset: 0}
  mass: 0.20
  com: [0, 0, 0.050]
  inertia: {xx: 0.01, yy: 0.01, zz: 0.02}
  operational_point: [0, 0, 0.1]
