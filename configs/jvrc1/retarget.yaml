# Retargeting map of JVRC-1 (robot.yaml beside this file): robot surface <- human contact
# frame (same names; human frames in core/src/mocap/human_model.cpp). Keys:
# docs/retargeting.md and core/src/control/retargeting.cpp.
robot: jvrc1
scale: 0            # 0: robot base height / human pelvis height at the first frame (~0.90)
blend_time: 2.0     # s over which the start-pose difference fades out
# Only what the box lift's contact events name: JVRC-1's gripper surfaces are not defined
# (its three-finger hands grasp nothing in these demonstrations).
links:
  LeftHand: {}
  RightHand: {}
  LeftFoot: {}
  RightFoot: {}
tracked: [LeftHand, RightHand, LeftFoot, RightFoot]
# Bodies whose orientation follows a human segment: the pelvis (the free-flyer body
# base_link, PELVIS_S is merged into it). Not the chest (WAIST_R_S, above the three waist
# joints, carrying the arms and the neck): following the human's trunk, bent 65-70 deg over
# the box, JVRC-1's waist pitch (100 N m under 30 kg) was at its torque limit through the
# whole squat; configs/box_lift_jvrc1.yaml keeps the chest straight on the pelvis instead.
bodies:
  base_link: {segment: Pelvis, weight: 30}
