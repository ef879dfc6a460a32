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
# Bodies whose orientation follows a human segment, so the robot squats like the human
# instead of folding at the waist: the pelvis (the free-flyer body base_link, PELVIS_S is
# merged into it) and the chest (WAIST_R_S, the body above the three waist joints that
# carries the arms and the neck).
bodies:
  base_link: {segment: Pelvis, weight: 30}
  WAIST_R_S: {segment: T8, weight: 30}
