# Contact surfaces of JVRC-1, in its link frames; each surface frame's z axis is the outward
# normal (the convention of core/include/mrqp/model/model.hpp and the human contact frames).
# Placements come from the URDF's collision geometry, which the Bullet simulator turns into
# each mesh's bounding box, so a surface lies on a face of the box the simulator collides.
#
# Feet: the ankle-pitch link's mesh box spans x -0.095..0.157, y -0.05..0.05 and its bottom
#   is at z = -0.1077 (the mc_rtc sole frames of rsdf/ sit at the same place). The rectangle
#   is a little inside the box (0.22 x 0.09 of 0.252 x 0.10) so that the QP's centre of
#   pressure never asks for the very edge. z points down, out of the sole.
# Hands: JVRC-1 has no palm pad but a three-finger gripper. The flat face of each hand is
#   its +x side: the wrist mesh box ends at x = 0.035 and the index finger's box (x = 0.025
#   +- 0.01, straight fingers) ends on the same plane, giving a 3 cm x 16 cm face. The
#   surface is the upper part of that face (0.03 x 0.08, centred 8.5 cm below the wrist
#   axis). Surface x is the link's -y (right) / +y (left), i.e. forward in the half-sitting
#   pose where WRIST_Y turns that face toward the midline; y then runs down the fingers.
surfaces:
  - name: LeftFoot
    link: L_ANKLE_P_S
    type: planar
    origin: {xyz: [0.031, 0, -0.1077], rpy: [3.141592653589793, 0, 0]}
    size: [0.22, 0.09]
  - name: RightFoot
    link: R_ANKLE_P_S
    type: planar
    origin: {xyz: [0.031, 0, -0.1077], rpy: [3.141592653589793, 0, 0]}
    size: [0.22, 0.09]
  - name: LeftHand
    link: L_WRIST_Y_S
    type: planar
    origin: {xyz: [0.035, 0.0, -0.085], rpy: [1.5707963267948966, 0, 1.5707963267948966]}
    size: [0.03, 0.08]
  - name: RightHand
    link: R_WRIST_Y_S
    type: planar
    origin: {xyz: [0.035, 0.0, -0.085], rpy: [-1.5707963267948966, 0, -1.5707963267948966]}
    size: [0.03, 0.08]
