# Fuzz seed: contact surfaces of robot.urdf.
surfaces:
  - name: Palm
    link: hand
    type: planar
    origin: {xyz: [0, 0, 0.02], rpy: [0, 0, 0]}
    size: [0.06, 0.04]
  - name: Base
    link: base
    type: planar
    origin: {xyz: [0, 0, 0], rpy: [3.141592653589793, 0, 0]}
    size: [0.2, 0.2]
