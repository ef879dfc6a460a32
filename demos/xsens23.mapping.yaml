# BVH joints -> human segments for the BVH files mrqp writes (demos/*.bvh): the joints
# carry the 23 Xsens MVN segment names, the files are Z up and in metres, and the zero
# pose is the N-pose, so no orientation offset is needed. Keys: docs/mocap.md.
up_axis: z
units: m
segments:
  Pelvis: Pelvis
  L5: L5
  L3: L3
  T12: T12
  T8: T8
  Neck: Neck
  Head: Head
  RightShoulder: RightShoulder
  RightUpperArm: RightUpperArm
  RightForeArm: RightForeArm
  RightHand: RightHand
  LeftShoulder: LeftShoulder
  LeftUpperArm: LeftUpperArm
  LeftForeArm: LeftForeArm
  LeftHand: LeftHand
  RightUpperLeg: RightUpperLeg
  RightLowerLeg: RightLowerLeg
  RightFoot: RightFoot
  RightToe: RightToe
  LeftUpperLeg: LeftUpperLeg
  LeftLowerLeg: LeftLowerLeg
  LeftFoot: LeftFoot
  LeftToe: LeftToe
