# TALOS holds a 3 kg box in front of its chest with both hands (the outer faces of its
# grippers: talos.surfaces.yaml). As configs/box_hold.yaml for the project humanoid: a setup
# phase (QP only, no physics) brings the hands onto the box sides while the box is held
# still; then the hand contacts are made and physics starts. The palms end 3 mm inside the box sides
# (offset -0.003): the squeeze that lets friction carry the box from the first step.
scenario: talos_box_hold
duration: 5.0
robot:
  module: robot.yaml
  posture: half_sitting
  stance: [LeftFoot, RightFoot]
objects:
  box: {kind: box, size: [0.25, 0.34, 0.25], mass: 3.0, position: [0.36, 0.0, 0.88]}
setup:
  duration: 5.0
  frozen: [box]
  tasks:
    - {type: surface_transform, name: approach_left, entity: robot, surface: LeftHand, target_entity: box,
       target_surface: Left, offset: -0.003, weight: 3000, stiffness: 25, dimensions: [1, 1, 1, 1, 1, 0.2]}
    - {type: surface_transform, name: approach_right, entity: robot, surface: RightHand, target_entity: box,
       target_surface: Right, offset: -0.003, weight: 3000, stiffness: 25, dimensions: [1, 1, 1, 1, 1, 0.2]}
  contacts_after:
    - {a: robot/LeftHand, b: box/Left, friction: 0.8}
    - {a: robot/RightHand, b: box/Right, friction: 0.8}
controller:
  mode: multi-robot
  dt: 0.005
  solver: {type: dense-active-set}
  tasks:
    # The multi-robot CoM: robot and box together over the feet.
    - {type: com, entities: [robot, box], reference: support_polygon, weight: 1000, stiffness: 30}
    - {type: posture, entity: robot, posture: half_sitting, weight: 1, stiffness: 10}
  constraints:
    - {type: dynamics}
    - {type: torque_limits}
    - {type: contact}
    - {type: friction_cone, min_normal_force: 10}
    - {type: joint_limits}
goals:
  - holding: {object: box}
sim:
  backend: bullet
  dt: 0.001
snapshots:
  times: [0, 2.5]
  camera: {eye: [2.6, -2.6, 1.8], target: [0.2, 0.0, 0.9]}
