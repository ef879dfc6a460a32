# BVH joints -> human segments, proposed by `mrqp mapping --propose` for ../shared/data/mocap/cmu/002_10.bvh
# (Character Creator / iClone (CC_Base_*) rig, 22 of its joints found). Review it: docs/mocap.md has every key.
up_axis: y
units: cm
# The actor faces +x at the first frame (from the hips).
heading: auto
# The floor: the lowest sole points over the recording.
floor: auto
# Orientation offsets (rpy) from frame 0 of 002_10.bvh, an N-pose: they are the rig's,
# so this mapping serves every file of this rig.
segments:
  Pelvis: {joint: CC_Base_Pelvis, rpy: [0.0099, -0.0807, -0.0000]}
  L5: {joint: CC_Base_Waist, rpy: [-0.0269, -0.2069, 0.0217]}
  L3: {joint: CC_Base_Spine01, rpy: [-0.0313, 0.1283, 0.0520]}
  # T12: no joint in this rig
  T8: {joint: CC_Base_Spine02, rpy: [-0.0244, 0.2115, 0.0687]}
  Neck: {joint: CC_Base_NeckTwist01, rpy: [0.0552, -0.0102, 0.2005]}
  Head: {joint: CC_Base_Head, rpy: [-0.0630, 0.0406, 0.4317]}
  RightShoulder: {joint: CC_Base_R_Clavicle, rpy: [-1.5880, 0.3289, -0.0216]}
  RightUpperArm: {joint: CC_Base_R_Upperarm, rpy: [-3.1253, 0.2442, 0.5797]}
  RightForeArm: {joint: CC_Base_R_Forearm, rpy: [3.1033, -0.6993, 0.6284]}
  RightHand: {joint: CC_Base_R_Hand, rpy: [-2.7404, -0.9508, -0.0139]}
  LeftShoulder: {joint: CC_Base_L_Clavicle, rpy: [1.5112, 0.1948, 0.0245]}
  LeftUpperArm: {joint: CC_Base_L_Upperarm, rpy: [-3.0762, 0.0358, -0.3184]}
  LeftForeArm: {joint: CC_Base_L_Forearm, rpy: [3.0691, -0.5090, -0.3036]}
  LeftHand: {joint: CC_Base_L_Hand, rpy: [2.9207, -0.0418, 0.2791]}
  RightUpperLeg: {joint: CC_Base_R_Thigh, rpy: [-3.1345, -0.0063, 0.0620]}
  RightLowerLeg: {joint: CC_Base_R_Calf, rpy: [-3.1193, 0.2480, 0.0589]}
  RightFoot: {joint: CC_Base_R_Foot, rpy: [-2.2659, -1.1553, -0.8991]}
  RightToe: {joint: CC_Base_R_ToeBase, rpy: [-1.2890, -1.2873, -1.7783]}
  LeftUpperLeg: {joint: CC_Base_L_Thigh, rpy: [-3.1229, -0.0105, -0.0120]}
  LeftLowerLeg: {joint: CC_Base_L_Calf, rpy: [-3.1240, 0.2812, -0.0059]}
  LeftFoot: {joint: CC_Base_L_Foot, rpy: [2.1225, -1.0571, 1.0863]}
  LeftToe: {joint: CC_Base_L_ToeBase, rpy: [1.3306, -1.1570, 1.7553]}
