# The paper's second experiment: stand in front of a door, grasp its handle (a vertical bar
# near the leaf's free edge) with the right gripper, pull the door open on its hinge, let go
# and stand again. The demonstration (demos/door_open.bvh) is retargeted onto the humanoid;
# the scene is the demonstration's (demos/door_open.scene.yaml), scaled by the robot/human
# size ratio (0.874) like configs/box_lift.yaml: try --set objects.door.stiffness=100 for a
# spring-loaded door the robot has to pull harder on.
scenario: door_open
duration: 40.0          # upper bound: the run ends when the demonstration does
robot:
  module: ../models/mrqp_humanoid/robot.yaml
  posture: half_sitting
  stance: [LeftFoot, RightFoot]
objects:
  # Hinge on the right seen from the robot (the leaf extends towards -y from it), opening
  # towards the robot for positive angles. The demonstration's door (hinge at (0.72, 0.26),
  # leaf 0.75 x 2 m, handle 1.05 m high and 7 cm from the free edge) scaled by 0.874, with
  # the leaf's mass unscaled; the door stands 3 cm further and 3 cm more to the left than
  # the scaled scene, since the robot's hand (palm plus a 6 cm finger) is bulkier than the
  # human's and the retargeted pre-grasp pose would otherwise put the fingers on the bar.
  # handle_side: free_edge puts the Handle surface on the bar's free-edge side, as in the
  # demonstration: the palm closes on it towards the hinge and the curled finger hooks
  # behind the bar, which is what pulls the leaf in the simulator.
  door:
    kind: door
    hinge: right
    handle_side: free_edge
    position: [0.679, 0.258]
    width: 0.656
    height: 1.748
    thickness: 0.04
    mass: 15
    handle_height: 0.918
    handle_inset: 0.061
    stiffness: 0          # hinge spring (N m/rad): 0, 10, 100 are tested
    damping: 1            # hinge damping (N m s/rad)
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
  tasks:
    # The state machine adds the CoM task, the tracking tasks and the approach tasks.
    # The right finger is kept curled (near its 1.5 rad limit) throughout: the hook that
    # pulls the handle bar; it is clear of the bar on the way in (see door: above).
    - type: posture
      entity: robot
      posture: half_sitting
      weight: 1
      stiffness: 10
      joints: {R_HAND_J0: 1.45}
      joint_weights: {R_HAND_J0: 10}
demonstration:
  source: {type: bvh, file: ../demos/door_open.bvh, mapping: ../demos/xsens23.mapping.yaml}
  events: ../demos/door_open.events.yaml
  retargeting: ../models/mrqp_humanoid/retarget.yaml
  com_reference: support_polygon
  com: {weight: 1000, stiffness: 30, filter_time: 0.3, feedback: 1.0}
  # The pulling hand follows the human's softly (RightHand: 10): the leaf goes only as far
  # as the robot can hold it without leaning into it, so a stiffer spring opens it less
  # and takes more effort, instead of tipping the robot towards the door.
  tracking: {weight: 100, stiffness: 30, orientation_weight: 0.3, weights: {RightHand: 10}}
  approach: {weight: 3000, stiffness: 25, tolerance: 0.005, slide_tolerance: 0.02, angle_tolerance: 0.015, timeout: 6}
  # A door held open on its spring is first eased back until its spring torque is below
  # unload_torque (N m): the hooked finger is then let go without being yanked.
  removal: {margin: 0.035, speed: 0.05, timeout: 5, unload_torque: 5}
goals:
  # Judged on the simulated hinge: the largest angle it reached (a spring-loaded door swings
  # shut once released, so its final angle says nothing).
  - opened: {object: door, angle: 0.3}
sim:
  backend: bullet
  dt: 0.001
  # Stiff arms (unlike box_lift's): one hand on a hinged leaf is not over-constrained, and
  # the hook only holds if the simulated hand is where the controller puts it.
  servo:
    saturation: 0.004
snapshots:
  times: [4, 8, 11, 14]
  camera: {eye: [-0.9, -2.4, 1.6], target: [0.35, -0.1, 0.8]}
