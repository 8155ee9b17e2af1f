# A plane tilted 15 degrees about the base's x axis, rising towards -y, through (0.5, 0, 0.3):
# the FR3's wiping surface (its normal (0, sin 15, cos 15)). Format: docs/contact.md.
name: tilted
tool: {radius: 0.01, stiffness: 2e11}
surfaces:
  - {name: ramp, type: plane, point: [0.5, 0.0, 0.3], normal: [0.0, 0.258819, 0.965926],
     stiffness: 1e8, dissipation: 0.5, mu_static: 0.4, mu_dynamic: 0.3, mu_viscous: 0.0}
