# Retargeting map of mrqp_humanoid: robot surface <- human contact frame (same names; the
# human frames are defined in core/src/mocap/human_model.cpp, with the same conventions as
# the robot's surfaces: z out of the sole or palm). Keys: docs/retargeting.md.
robot: mrqp_humanoid
scale: 0            # 0: robot base height / human pelvis height at the first frame
blend_time: 2.0     # s over which the start-pose difference fades out
links:
  LeftHand: {}
  RightHand: {}
  LeftGripper: {human: LeftGripper}
  RightGripper: {human: RightGripper}
  LeftFoot: {}
  RightFoot: {}
# Tracked whenever free (E2'); grippers share the hands' segments and are tracked through them.
tracked: [LeftHand, RightHand, LeftFoot, RightFoot]
# Bodies whose orientation follows a human segment (always tracked): the pelvis and the
# chest, so the robot squats like the human instead of folding at the waist.
bodies:
  base_link: {segment: Pelvis, weight: 30}
  CHEST_Y_LINK: {segment: T8, weight: 30}
