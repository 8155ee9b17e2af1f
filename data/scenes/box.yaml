# The table with a box on it: a 20 cm x 20 cm block 10 cm high whose top is at z = 0.2, turned
# 30 degrees about z. Format: docs/contact.md.
name: box
tool: {radius: 0.01, stiffness: 2e11}
surfaces:
  - {name: table, type: table, height: 0.1, stiffness: 1e8, dissipation: 0.5,
     mu_static: 0.4, mu_dynamic: 0.3}
  - {name: block, type: box, center: [0.6, -0.2, 0.15], half: [0.1, 0.1, 0.05],
     rpy: [0, 0, 0.5235987755982988], stiffness: 1e8, dissipation: 0.5, mu_static: 0.4, mu_dynamic: 0.3}
