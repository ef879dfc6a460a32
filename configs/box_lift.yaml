# The paper's third experiment: squat, pick a box from the floor with both hands, stand,
# shift onto the left leg pushing the right leg back, place the box on a table, put the foot
# down. The demonstration (demos/box_lift.bvh, a 0.35 kg box) is retargeted onto the
# humanoid; the scene is the demonstration's, scaled by the robot/human size ratio (0.874):
# try --set objects.box.mass=8, and controller.mode=single-robot to see the baseline fail.
scenario: box_lift
duration: 40.0          # upper bound: the run ends when the demonstration does
robot:
  module: ../models/mrqp_humanoid/robot.yaml
  posture: half_sitting
  stance: [LeftFoot, RightFoot]
objects:
  table: {kind: table, height: 0.656, top: [0.52, 0.87], position: [0.743, 0.0]}
  box: {kind: box, size: [0.262, 0.262, 0.262], mass: 0.35, on: ground/Ground, position: [0.42, 0.0]}
controller:
  mode: multi-robot
  dt: 0.005
  solver: {type: dense-active-set}
  constraints:
    - {type: dynamics}
    - {type: torque_limits, scale: 0.85}   # headroom for the servos' corrections
    - {type: contact}
    - {type: friction_cone}
    - {type: joint_limits}
    # The box is bulky: keep it off the robot's own body and off the table's edge while it
    # is carried (it starts partly under the table top, as in the demonstration).
    - type: collision
      interaction_distance: 0.06
      safety_distance: 0.015
      max_acceleration: 0.5
      shapes:
        - {from_model: true, entity: box}
        - {from_model: true, entity: robot, links: [base_link, CHEST_Y_LINK, R_HIP_P_LINK, L_HIP_P_LINK, R_KNEE_P_LINK, L_KNEE_P_LINK]}
        # The top's lower half only: it guards the edge and the underside, while a box resting
        # on the top (2 cm above this volume) is allowed.
        - {name: table_top, entity: table, link: table, type: box, size: [0.52, 0.87, 0.02], origin: {xyz: [0, 0, 0.626]}}
      pairs:
        - {shape: box/box, entity: robot}
        - [box/box, table_top]
  tasks:
    # The state machine adds the CoM task, the tracking tasks and the approach tasks.
    - {type: posture, entity: robot, posture: half_sitting, weight: 1, stiffness: 10}
demonstration:
  source: {type: bvh, file: ../demos/box_lift.bvh, mapping: ../demos/xsens23.mapping.yaml}
  events: ../demos/box_lift.events.yaml
  retargeting: ../models/mrqp_humanoid/retarget.yaml
  com_reference: support_polygon
  com: {weight: 1000, stiffness: 30, filter_time: 0.3, feedback: 1.0}
  # The hands carrying the box are tracked harder than the free foot: a heavier box then
  # takes its balance more from the foot pushed back (the paper's Fig. 7) than from the box's
  # path.
  tracking: {weight: 100, stiffness: 30, orientation_weight: 0.3, weights: {RightFoot: 100, LeftHand: 200, RightHand: 200}}
  grip_depth: 0.005
  # Grasps are planned for less friction than the palms have (0.64 in the simulator): the
  # squeeze then holds the box through the jolts of the lift and of the single stance.
  friction: 0.4
  approach: {weight: 3000, stiffness: 25, tolerance: 0.005, slide_tolerance: 0.01, angle_tolerance: 0.015, timeout: 6}
  removal: {margin: 0.035, speed: 0.05, timeout: 5}
goals:
  - on: {object: box, surface: table/Top}
sim:
  backend: bullet
  dt: 0.001
  # Compliant arms: a grip is the QP's feed-forward torques, not millimetres of servo error
  # (stiff arms on a rigid box turn any mismatch into hundreds of newtons).
  # The wrists' pitch and roll are nearly limp (full torque only 1 rad off): each palm then
  # settles flat on its box face instead of riding on one edge of its pad, where the box
  # turned 13-33 deg in the hands while carried (6-17 deg with limp wrists).
  servo:
    saturation: 0.004
    joints: {"*SHOULDER*": 0.06, "*ELBOW*": 0.06, "*WRIST_Y*": 0.06, "*WRIST_P*": 1.0, "*WRIST_R*": 1.0}
snapshots:
  times: [4, 8, 11, 14]
  camera: {eye: [2.4, -2.6, 1.6], target: [0.4, 0.0, 0.5]}
