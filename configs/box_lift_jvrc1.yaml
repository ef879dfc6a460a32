# The box lift (configs/box_lift.yaml) on JVRC-1 instead of the project's humanoid: squat,
# grasp the 0.35 kg box from the floor with both hands, stand, shift onto the left leg
# pushing the right one back, place the box on the table, put the foot down, release it.
# Same demonstration; JVRC-1's own events (configs/jvrc1/box_lift.events.yaml: the foot is
# put down before the hands let go, not after). JVRC-1 (../shared/data/robots/jvrc1, not
# part of the repository) stands with its base 0.826 m high against the human's 0.920 m
# pelvis, so the retargeting scales the human by 0.898. The box is the demonstration's scaled
# by that ratio (demos/box_lift.scene.yaml: 0.269 m, at x = 0.431 m), the table is NOT (see
# below).
# The run completes (tests/run/test_box_lift_jvrc1.cpp): both grasps (6.4 s, 8.3 s), the
# box off the floor (9.6 s), the right foot up (15.7 s), the box on the table (19.2 s), the
# right foot down (23.1 s), both hands off the box (23.2 s, 23.9 s), the demonstration
# played to its end (27.9 s), the box's centre 7.7 cm inside the top's near edge.
# The events' order: with the human's (let go on one leg, then put the foot down) JVRC-1
# set the box down and let go with both hands but fell 0.07 s after the second: leaning
# over the table on its left leg, its stance hip pitch and its waist pitch were at their
# 85 N m QP limits, and only the hands resting on the box kept the trunk up: held at rest on
# the left foot alone, the postures it let go in needed 120 and 137 N m at L_HIP_P (the FSM's
# static check; 87 N m at WAIST_P on both feet, in this order). In this order, while a
# removal still waited for the CoM to stop (before the capture-point check: docs/
# retargeting.md, break), the second hand propped the robot while its CoM drifted inwards,
# slid off the box, and the robot fell.
# How far it holds (one run each): it also completes with a 0.3 or 0.4 kg box, placement
# margins of 15 or 25 mm, grip forces of 35 or 45 N, a table 0.51, 0.52 or 0.55 m high, and
# hold_weight 300 or 3000; it falls with a 0.5 kg box, a 30 mm margin, the table 1 cm
# further, or 0.53, 0.54, 0.56 or 0.58 m high (leaning on the box on one leg before the foot
# is down, or standing up from the stoop after letting go).
# What the lift needed on JVRC-1 (it carries 30 kg, 16 kg of arms, above a 100 N m waist
# pitch, and every joint stops at 100 N m):
# - Its palms grasp the box where the human's did, 9 cm above and 3 cm behind each side
#   face's centre (box grip_offset, scaled): on the faces' centres, 13.5 cm above the floor,
#   every squat statically needs 96-99 N m at the waist pitch (a sagittal statics sweep over
#   ankle, knee, hip and waist pitch with the palms on the faces, the CoM over the feet and
#   the shins clear of the box); with the human's grasp point 85 N m (knees and hips at
#   their limits, 150 and 120 deg; knees 41 N m), and 67 N m grasped 11 cm behind and 9.5 cm
#   above the centre. A box nearer the feet does not help: 4 cm nearer, the best squat needs
#   96 N m too; 8 cm nearer, the knees of every squat that reaches it are in the box. In the run
#   the plan's waist pitch needs a median 64 N m while the hands close in, but is at its
#   85 N m limit 63 % of the lift-off (8.3-9.6 s).
# - The robot squats with its legs and keeps its waist nearly straight: the chest no longer
#   follows the human's (much more bent) trunk (configs/jvrc1/retarget.yaml), the waist
#   pitch is held at 0 by the posture (joint weight 100), and the chest is kept upright in
#   roll and yaw (free in roll and yaw the waist rolled 0.3 rad and the stance hip's roll
#   saturated).
# - A firmer squeeze (grip_force 40 N, grip_depth 15 mm; the simulated palms press 78 and
#   86 N on average) and the hands tracked at weight 20.
# The table: the scaled demonstration's (0.673 m high, 0.539 m deep, front edge at
# x = 0.494) overhangs the box by 7 cm, and the human's box path rises to 4 mm under the
# scaled top before it is drawn back; JVRC-1 lags that path and its box stuck under the top
# and was torn from its hands at 11.9-12.0 s (every variant). Here the front edge is at
# x = 0.615, clear of the lift (the box's front face passes the top's height at x = 0.61),
# and the top is shallower (0.30 m: with the scaled depth the set-down drew the box to
# x = 0.90 and the robot fell over it on one leg) and lower (0.50 m). At 0.60 m the set-down
# could not reach the top: with the box's centre only just over the edge (placement centre,
# margin 0), it stopped 14 mm short with the left shoulder roll at its limit, even with every
# joint given 150 N m instead of 100 (a diagnostic run); at 100 N m the robot fell reaching.
# The box is set down by its centre (approach.placement: centre, 2 cm inside the top's
# edge), not drawn to the middle of the top, 0.15 m further than JVRC-1 reaches on one leg.
# The simulated palms have torsional friction (sim.contact_patch_radius 0.02 m): with point
# contacts the box turned 20 deg in the hands while carried (under 1 deg with it) and, tilted,
# caught the table's edge.
scenario: box_lift_jvrc1
duration: 40.0          # upper bound: the run ends when the demonstration does
robot:
  module: jvrc1/robot.yaml
  posture: half_sitting
  stance: [LeftFoot, RightFoot]
objects:
  # JVRC-1's own table (see above): the scaled demonstration's is 0.673 m high, 0.539 m
  # deep, at x = 0.763.
  table: {kind: table, height: 0.500, top: [0.300, 0.898], position: [0.765, 0.0]}
  # grip_offset: the palms close in 8.1 cm above and 2.7 cm behind each side face's centre,
  # where the demonstration's palms are (9 and 3 cm on its 0.3 m box), not on the centre.
  box: {kind: box, size: [0.269, 0.269, 0.269], mass: 0.35, on: ground/Ground, position: [0.431, 0.0], grip_offset: [-0.027, 0.081]}
controller:
  mode: multi-robot
  dt: 0.005
  solver: {type: dense-active-set}
  constraints:
    - {type: dynamics}
    - {type: torque_limits, scale: 0.85}   # headroom for the servos' corrections
    - {type: contact}
    - {type: friction_cone}
    # JVRC-1 squats into its hip-flexion (120 deg) and waist-pitch (60 deg) limits where the
    # human bends further: brake from farther away and, if the legs cannot brake in time,
    # overshoot into the safety distance rather than ask for accelerations no torque gives.
    # Its damper starts at the interaction distance (continuous: false): on the continuing
    # line JVRC-1's squat is slowed near its limits and its plan fails at 22.3 s.
    - {type: joint_limits, interaction_distance: 0.2, max_deceleration: 20, continuous: false}
    # Keep the bulky box off the robot's own body and off the table's edge while carried.
    # JVRC-1's collision geometry is meshes, which this constraint does not take: the robot
    # shapes are the meshes' bounding boxes in the link frames (what Bullet collides too),
    # for the pelvis (base_link), the chest (WAIST_R_S), the thighs (*_HIP_Y_S) and the shins
    # (*_KNEE_S).
    - type: collision
      interaction_distance: 0.06
      safety_distance: 0.015
      max_acceleration: 0.5
      shapes:
        - {from_model: true, entity: box}
        - {name: pelvis, entity: robot, link: base_link, type: box, size: [0.22, 0.286, 0.198], origin: {xyz: [0.003, 0, 0.034]}}
        - {name: chest, entity: robot, link: WAIST_R_S, type: box, size: [0.203, 0.354, 0.435], origin: {xyz: [0.013, 0, 0.158]}}
        - {name: r_thigh, entity: robot, link: R_HIP_Y_S, type: box, size: [0.149, 0.106, 0.35], origin: {xyz: [0.009, 0, -0.234]}}
        - {name: l_thigh, entity: robot, link: L_HIP_Y_S, type: box, size: [0.149, 0.106, 0.35], origin: {xyz: [0.009, 0, -0.234]}}
        - {name: r_shin, entity: robot, link: R_KNEE_S, type: box, size: [0.134, 0.106, 0.375], origin: {xyz: [0.039, 0, -0.138]}}
        - {name: l_shin, entity: robot, link: L_KNEE_S, type: box, size: [0.134, 0.106, 0.375], origin: {xyz: [0.039, 0, -0.138]}}
        # JVRC-1's trunk is longer than the human's: bent over the box as the human is, its
        # head reaches under the table top's edge.
        - {name: head, entity: robot, link: NECK_P_S, type: box, size: [0.196, 0.197, 0.23], origin: {xyz: [0.013, 0, 0.098]}}
        # The top's lower half only (the 4 cm top ends at the table's height, 0.50): it
        # guards the edge and the underside, while a box resting on the top (2 cm above
        # this volume) is allowed.
        - {name: table_top, entity: table, link: table, type: box, size: [0.300, 0.898, 0.02], origin: {xyz: [0, 0, 0.470]}}
        # The whole 4 cm top, for the head: bent over the box, the head reaches the top's
        # edge at its height, where the lower half alone does not guard it.
        - {name: table_slab, entity: table, link: table, type: box, size: [0.300, 0.898, 0.04], origin: {xyz: [0, 0, 0.480]}}
      pairs:
        - {shape: box/box, entity: robot}
        - [box/box, table_top]
        - [head, table_slab]
  tasks:
    # The state machine adds the CoM task, the tracking tasks and the approach tasks.
    # The waist pitch held straight (weight 100): JVRC-1 squats with its hips and knees, not
    # its waist (the chest does not follow the human's trunk, configs/jvrc1/retarget.yaml).
    - {type: posture, entity: robot, posture: half_sitting, weight: 1, stiffness: 10, joint_weights: {WAIST_P: 100}}
    # The chest upright in roll and yaw only (pitch is the posture's): free, the waist rolled
    # 0.3 rad and the stance hip's roll saturated on one leg; at weight 5-30 the reach to the
    # box failed (a fall at 12.2 s, or no feasible QP with the wrists at their limits).
    - {type: transform, name: chest_upright, entity: robot, frame: WAIST_R_S, components: orientation, target: {xyz: [0, 0, 0], rpy: [0, 0, 0]}, dimensions: [0, 0, 0, 1, 0, 1], weight: 2, stiffness: 30}
demonstration:
  source: {type: bvh, file: ../demos/box_lift.bvh, mapping: ../demos/xsens23.mapping.yaml}
  events: jvrc1/box_lift.events.yaml   # the foot down before the hands let go (see above)
  retargeting: jvrc1/retarget.yaml
  com_reference: support_polygon
  # The CoM height follows the human's squat: with it held at standing height the robot
  # stoops with straight legs and, once the CoM height is let go for the hands' approach,
  # plunges into the squat and falls at 6 s. The hands track at weight 20 (10: the box ends
  # 6 mm above the table, 40: a failed QP at 19.6 s).
  com: {weight: 1000, stiffness: 30, filter_time: 0.3, feedback: 1.0, height_from_human: true}
  tracking: {weight: 10, stiffness: 30, orientation_weight: 0.3, weights: {RightFoot: 100, LeftHand: 20, RightHand: 20}}
  # A firm squeeze: with 15 N and 5 mm the box is lifted but the robot falls at 19.3 s.
  grip_force: 40
  grip_depth: 0.015
  # standoff 0.08: the hands arrive far from the box (0.2-0.3 m); a wider pre-contact
  # distance keeps their swing off the box's top edge. slide_tolerance 0.03 (the default):
  # squatting with its hips and waist at their limits, the right hand stopped 27 mm short of
  # the grip point, and its approach timed out with 0.01.
  # hold_weight: the right foot comes down where it is. Without it, the leg straightened
  # backwards as the foot came down, under a pelvis still pitched over the table, and the QP
  # failed after the first hand let go.
  # Contacts made and removed at once (load_time, unload_time 0): with the 0.2 s ramps JVRC-1,
  # at its 85 N m limits on one leg through the set-down and the releases, falls at 22.9 s.
  approach: {weight: 3000, stiffness: 25, tolerance: 0.005, slide_tolerance: 0.03, angle_tolerance: 0.015, timeout: 6, standoff: 0.08, placement: centre, placement_margin: 0.02, hold_weight: 1000, load_time: 0}
  removal: {margin: 0.035, speed: 0.05, timeout: 5, unload_time: 0}
goals:
  - on: {object: box, surface: table/Top}
sim:
  backend: bullet
  dt: 0.001
  contact_patch_radius: 0.02   # torsional friction of the palms' grip (see above)
  # Compliant arms: a grip is the QP's feed-forward torques, not millimetres of servo error.
  # JVRC-1 gives every joint a 100 N m effort, so the default saturation (4 mrad) is a
  # 25 000 N m/rad servo even on the wrists and fingers.
  servo:
    saturation: 0.004
    joints: {"*SHOULDER*": 0.06, "*ELBOW*": 0.06, "*WRIST*": 0.06}
snapshots:
  times: [4, 8, 11, 14]
  camera: {eye: [2.6, -2.8, 1.7], target: [0.4, 0.0, 0.55]}
