# The paper's first experiment (Fig. 1 and 3): lean forward, put the left hand flat on a
# table as a support, reach a bag further away with the right hand, grasp its handle, lift
# it off the table, bring it back while straightening, take the hand off the table and
# stand holding the bag. The demonstration (demos/bag_retrieval.bvh, a 1.5 kg bag) is
# retargeted onto the humanoid; the scene is the demonstration's, scaled like box_lift's by
# the robot/human size ratio (0.874): try --set objects.bag.mass=3.
scenario: bag_retrieval
duration: 40.0          # upper bound: the run ends when the demonstration does
robot:
  module: ../models/mrqp_humanoid/robot.yaml
  posture: half_sitting
  stance: [LeftFoot, RightFoot]
objects:
  # Demonstration: a 0.8 x 1.2 m top 0.75 m high, centred at x = 0.80 (near edge at 0.40).
  table: {kind: table, height: 0.656, top: [0.699, 1.049], position: [0.699, 0.0]}
  # Demonstration: a 0.15 (x) x 0.30 (y) x 0.25 m body centred at (0.82, -0.15), the handle
  # bar along y, its grip point 0.08 m above the top. The bag model's bar runs along its own
  # x axis, so the model is turned a quarter turn: its size is (along y, along x, up), and
  # handle_height is the bar's axis above the top (0.08 * 0.874 less the bar's 12 mm radius).
  bag:
    kind: bag
    size: [0.262, 0.131, 0.219]
    mass: 1.5
    handle_height: 0.058
    yaw: 1.5708
    on: table/Top
    position: [0.017, -0.131]   # from the top's centre (0.699, 0): (0.717, -0.131)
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
    # The right hand reaches over the table's near edge to the handle (the human's hand path
    # skims it) and the bag comes back past the robot's legs: keep the right arm off the table
    # top and the bag off the robot's body. The left hand, which leans on the top, is left out.
    - type: collision
      interaction_distance: 0.06
      safety_distance: 0.015
      max_acceleration: 0.5
      shapes:
        - {from_model: true, entity: bag}
        - {from_model: true, entity: robot, links: [base_link, CHEST_Y_LINK, R_HIP_P_LINK, L_HIP_P_LINK, R_KNEE_P_LINK, L_KNEE_P_LINK]}
        - {from_model: true, entity: robot, links: [R_ELBOW_P_LINK, R_WRIST_Y_LINK, R_WRIST_R_LINK, R_HAND_J0_LINK]}
        # The whole top, 4 cm thick, under the table's Top surface.
        - {name: table_top, entity: table, link: table, type: box, size: [0.699, 1.049, 0.04], origin: {xyz: [0, 0, 0.636]}}
      pairs:
        - {shape: bag/bag, entity: robot}
        - {shape: table_top, entity: robot}
  tasks:
    # The state machine adds the CoM task, the tracking tasks and the approach tasks.
    - {type: posture, entity: robot, posture: half_sitting, weight: 1, stiffness: 10}
    # Every torque step costs: the torques move over several ticks when the optimum jumps.
    - {type: torque_rate, entity: robot, weight: 1}
demonstration:
  source: {type: bvh, file: ../demos/bag_retrieval.bvh, mapping: ../demos/xsens23.mapping.yaml}
  events: ../demos/bag_retrieval.events.yaml
  retargeting: ../models/mrqp_humanoid/retarget.yaml
  com_reference: support_polygon
  com: {weight: 1000, stiffness: 30, filter_time: 0.3, feedback: 1.0}
  tracking: {weight: 100, stiffness: 30, orientation_weight: 0.3}
  # hold_weight: the left hand goes down onto the table where it is (above the human's palm
  # point), not where the posture task would let it drift in the table's plane.
  approach: {weight: 3000, stiffness: 25, tolerance: 0.005, slide_tolerance: 0.01, angle_tolerance: 0.015, timeout: 6, hold_weight: 1000}
  removal: {margin: 0.035, speed: 0.05, timeout: 5}
goals:
  # lifted: judged on the simulated state at the end of the run: the bag's Bottom at least
  # `height` (m) above the plane of table/Top (the summary reports that height, m), with the
  # robot's `by` surface within `tolerance` (m) of the bag's `at` surface. That the left hand
  # really was a support is in the summary's robot contact loads (LeftHand/table: the normal
  # force the QP planned and the simulator measured while the bag was held).
  - lifted: {object: bag, above: table/Top, height: 0.05, by: RightGripper, at: Handle, tolerance: 0.05}
sim:
  backend: bullet
  dt: 0.001
  # Compliant arms: a grip is the QP's feed-forward torques, not millimetres of servo error.
  servo:
    saturation: 0.004
    joints: {"*SHOULDER*": 0.06, "*ELBOW*": 0.06, "*WRIST*": 0.06}
  # The closed right hand: the simulator has no gripper mechanism (a palm on a bar cannot
  # pull), so the grasp the controller makes is held by a spring-damper between the palm
  # and the bag at the grip point (about 5 mm of sag under the bag's weight).
  grip: {stiffness: 3000, damping: 60, angular_stiffness: 20, angular_damping: 0.2}
snapshots:
  times: [4, 7, 9, 12]
  camera: {eye: [2.4, -2.6, 1.6], target: [0.4, 0.0, 0.6]}
