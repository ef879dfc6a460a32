# The humanoid reaches with its right hand to a point 30 cm from where the hand starts,
# feet fixed, balancing with the CoM task.
scenario: reach
duration: 4.0
robot:
  module: ../models/mrqp_humanoid/robot.yaml
  posture: half_sitting
  stance: [LeftFoot, RightFoot]
controller:
  dt: 0.005
  solver: {type: dense-active-set}
  tasks:
    - {type: com, entity: robot, reference: support_polygon, weight: 1000, stiffness: 50}
    - {type: posture, entity: robot, posture: half_sitting, weight: 1, stiffness: 10}
    - {type: transform, name: reach, entity: robot, frame: RightHand, components: position,
       target: {xyz: [0.40, -0.20, 0.93]}, weight: 100, stiffness: 20}
goals:
  - reach: {entity: robot, frame: RightHand, target: [0.40, -0.20, 0.93], tolerance: 0.01}
sim:
  backend: bullet
  dt: 0.001
snapshots:
  times: [0, 2]
  camera: {eye: [2.2, -2.2, 1.5], target: [0.2, -0.1, 0.75]}
