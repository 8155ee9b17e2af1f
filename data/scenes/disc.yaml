# The tilted plane of data/scenes/tilted.yaml touched by a flat tool: three spheres of 5 mm on a
# circle of 3 cm about the tool's axis, in the plane of the operational point (the face's
# centre). Pressed with its face tilted, one or two of them touch and their force has a moment
# about the tip that turns the face flat if the tool is free to turn (the force study's
# orientation compliance, faxes's moment axes). Format: docs/contact.md.
name: disc
tool: {radius: 0.005, ring: 0.03, count: 3, stiffness: 2e11}
surfaces:
  - {name: ramp, type: plane, point: [0.5, 0.0, 0.3], normal: [0.0, 0.258819, 0.965926],
     stiffness: 1e8, dissipation: 0.5, mu_static: 0.4, mu_dynamic: 0.3, mu_viscous: 0.0}
