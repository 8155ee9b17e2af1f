# The table with a block on it whose face towards the arm is the plane x = 0.55: the edge where
# the two meet, along y at z = 0.1, is the corner the force study's FR3 presses into along two
# axes (down on the table, forward on the face) while it slides along it. Format: docs/contact.md.
name: corner
tool: {radius: 0.01, stiffness: 2e11}
surfaces:
  - {name: table, type: table, height: 0.1, stiffness: 1e8, dissipation: 0.5,
     mu_static: 0.4, mu_dynamic: 0.3, mu_viscous: 0.0}
  - {name: block, type: box, center: [0.65, 0.0, 0.15], half: [0.1, 0.25, 0.05],
     rpy: [0, 0, 0], stiffness: 1e8, dissipation: 0.5, mu_static: 0.4, mu_dynamic: 0.3,
     mu_viscous: 0.0}
