# A table under the PUMA's workspace: a horizontal half-space whose top is 0.1 m above the base
# frame's origin, of a hard rubber (E/(1 - nu^2) = 1e8 Pa: 10 N presses a 1 cm sphere 83 um
# deep), with rubber-on-steel friction. The tool is a 1 cm steel sphere at the operational point.
# Format: docs/contact.md. Load with `osclab --scene data/scenes/table.yaml` or `scene FILE`.
name: table
tool: {radius: 0.01, stiffness: 2e11}
surfaces:
  - {name: table, type: table, height: 0.1, stiffness: 1e8, dissipation: 0.5,
     mu_static: 0.4, mu_dynamic: 0.3, mu_viscous: 0.0}
