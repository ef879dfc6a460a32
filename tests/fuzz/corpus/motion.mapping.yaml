# Mapping of tests/mocap/fixtures/cmu_like.bvh: a CMU-style skeleton, Y up, centimetres, whose
# zero pose holds the arms out sideways (T-pose). The arm segments get the rotation that turns
# the N-pose frames into the T-pose ones (about x by +-90 degrees).
up_axis: y
units: cm
segments:
  Pelvis: Hips
  L5: Spine
  T8: Spine1
  Neck: Neck
  Head: Head
  LeftUpperArm: {joint: LeftArm, rpy: [1.5707963267948966, 0, 0]}
  LeftForeArm: {joint: LeftForeArm, rpy: [1.5707963267948966, 0, 0]}
  LeftHand: {joint: LeftHand, rpy: [1.5707963267948966, 0, 0]}
  RightUpperArm: {joint: RightArm, rpy: [-1.5707963267948966, 0, 0]}
  RightForeArm: {joint: RightForeArm, rpy: [-1.5707963267948966, 0, 0]}
  RightHand: {joint: RightHand, rpy: [-1.5707963267948966, 0, 0]}
  LeftUpperLeg: LeftUpLeg
  LeftLowerLeg: LeftLeg
  LeftFoot: LeftFoot
  RightUpperLeg: RightUpLeg
  RightLowerLeg: RightLeg
  RightFoot: RightFoot
