# The box lift (configs/box_lift.yaml) on JVRC-1 instead of the project's humanoid: squat,
# grasp the 0.35 kg box from the floor with both hands, stand, shift onto the left leg
# pushing the right one back, place the box on the table, release it, put the foot down.
# Same demonstration and events. JVRC-1 (../shared/data/robots/jvrc1, not part of the
# repository) stands with its base 0.826 m high against the human's 0.920 m pelvis, so the
# retargeting scales the human by 0.898 and the scene here is the demonstration's
# (demos/box_lift.scene.yaml) scaled by the same ratio.
# Status: the run does NOT complete. JVRC-1 squats with the human and its left hand makes its
# grasp (6.5 s; the right one mostly too, 8.5-8.8 s), but the simulated palms hardly touch
# the box (1 N or less on average) and the robot falls or drops the box at 9-10 s, before or
# just after the lift-off (tests/run/test_box_lift_jvrc1.cpp asserts what works). The blocker
# is the waist pitch: JVRC-1 carries 30 kg above it (16 kg of arms) on 100 N m, and every
# squat that brings the palms onto the faces of a box on the floor 0.43 m ahead bends the
# chest 75-100 deg and needs 80-95 N m there against gravity alone (a sagittal statics
# sweep; the plan is at its 85 N m limit from 3.75 s on, most ticks): no margin is left to
# balance or grasp.
# The postures that need less (40-60 N m: legs nearly straight, trunk folded down past the
# horizontal) put the head under the table top, and the way there sweeps it through the top.
scenario: box_lift_jvrc1
duration: 40.0          # upper bound: the run ends when the demonstration does
robot:
  module: jvrc1/robot.yaml
  posture: half_sitting
  stance: [LeftFoot, RightFoot]
objects:
  table: {kind: table, height: 0.673, top: [0.539, 0.898], position: [0.763, 0.0]}
  box: {kind: box, size: [0.269, 0.269, 0.269], mass: 0.35, on: ground/Ground, position: [0.431, 0.0]}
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
    - {type: joint_limits, interaction_distance: 0.2, max_deceleration: 20}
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
        # The top's lower half only (the 4 cm top ends at the table's height, 0.673): it
        # guards the edge and the underside, while a box resting on the top (2 cm above
        # this volume) is allowed.
        - {name: table_top, entity: table, link: table, type: box, size: [0.539, 0.898, 0.02], origin: {xyz: [0, 0, 0.643]}}
        # The whole 4 cm top, for the head: bent over the box, the head reaches the top's
        # edge at its height, where the lower half alone does not guard it.
        - {name: table_slab, entity: table, link: table, type: box, size: [0.539, 0.898, 0.04], origin: {xyz: [0, 0, 0.653]}}
      pairs:
        - {shape: box/box, entity: robot}
        - [box/box, table_top]
        - [head, table_slab]
  tasks:
    # The state machine adds the CoM task, the tracking tasks and the approach tasks.
    - {type: posture, entity: robot, posture: half_sitting, weight: 1, stiffness: 10}
demonstration:
  source: {type: bvh, file: ../demos/box_lift.bvh, mapping: ../demos/xsens23.mapping.yaml}
  events: ../demos/box_lift.events.yaml
  retargeting: jvrc1/retarget.yaml
  com_reference: support_polygon
  # The CoM height follows the human's squat: with it held at standing height the robot
  # stoops with straight legs and, once the CoM height is let go for the hands' approach,
  # plunges into the squat and falls at 6 s. The hands track loosely (weight 10): JVRC-1's
  # waist pitch is at its torque limit in the squat (see the Status above), and hands pulled
  # toward the human's (weight 40 or 100) fold the trunk further and it falls at 4.7-4.9 s.
  com: {weight: 1000, stiffness: 30, filter_time: 0.3, feedback: 1.0, height_from_human: true}
  tracking: {weight: 10, stiffness: 30, orientation_weight: 0.3, weights: {RightFoot: 100}}
  grip_depth: 0.005
  # standoff 0.08: the hands arrive far from the box (0.2-0.3 m); a wider pre-contact
  # distance keeps their swing off the box's top edge. slide_tolerance 0.03 (the default):
  # squatting with its hips and waist at their limits, the right hand stops 27 mm short of
  # the face's centre, and its approach timed out with 0.01.
  approach: {weight: 3000, stiffness: 25, tolerance: 0.005, slide_tolerance: 0.03, angle_tolerance: 0.015, timeout: 6, standoff: 0.08}
  removal: {margin: 0.035, speed: 0.05, timeout: 5}
goals:
  - on: {object: box, surface: table/Top}
sim:
  backend: bullet
  dt: 0.001
  # Compliant arms: a grip is the QP's feed-forward torques, not millimetres of servo error.
  # JVRC-1 gives every joint a 100 N m effort, so the default saturation (4 mrad) is a
  # 25 000 N m/rad servo even on the wrists and fingers.
  servo:
    saturation: 0.004
    joints: {"*SHOULDER*": 0.06, "*ELBOW*": 0.06, "*WRIST*": 0.06}
snapshots:
  times: [4, 8, 11, 14]
  camera: {eye: [2.6, -2.8, 1.7], target: [0.4, 0.0, 0.55]}
