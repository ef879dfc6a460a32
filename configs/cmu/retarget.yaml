# Retargeting map of the project humanoid for the CMU recordings: as
# models/mrqp_humanoid/retarget.yaml, but the chest does not follow the human's T8 (wash.yaml
# keeps it upright instead: the CMU actors bend their trunks further than the robot can hold).
robot: mrqp_humanoid
scale: 0            # 0: robot base height / human pelvis height at the first frame
blend_time: 2.0     # s over which the start-pose difference fades out
links:
  LeftHand: {}
  RightHand: {}
  LeftFoot: {}
  RightFoot: {}
tracked: [LeftHand, RightHand, LeftFoot, RightFoot]
bodies:
  base_link: {segment: Pelvis, weight: 30}
