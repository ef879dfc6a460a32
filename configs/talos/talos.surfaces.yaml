# Contact surfaces of TALOS (talos_reduced.urdf), in its link frames; each surface frame's z
# axis is the outward normal. Placements come from the URDF's collision meshes, which the
# Bullet simulator turns into each mesh's bounding box, so each surface lies on a face the
# simulator collides (the numbers below are those boxes, in the named link's frame).
#
# Feet: ankle_X_collision.stl spans x -0.116..0.105, y -0.067..0.067 and its bottom is the
#   sole frame's plane (z -0.1074 in leg_*_6_link, the sole frame at -0.107). The rectangle
#   is a little inside (0.20 x 0.12 of 0.221 x 0.134), centred at x -0.006; z points down.
# Hands: TALOS's gripper is a jaw, its single-finger side toward the body's midline with the
#   arms hanging (the gripper base frame's -y). The most medial face of the hand is that of
#   the single finger's motor housing (gripper_*_motor_single_link, fixed to the wrist): in
#   the gripper base frame the plane y = -0.084, over x -0.055..0.051 and z -0.100..-0.008
#   (the finger tips and pads stop 13 mm short of it, y >= -0.071). The surface is that face,
#   9 x 8 cm. With the arms hanging, as on the project humanoid (and the human's palms): x
#   points forward, y up the left hand and down the right one (the right gripper's base
#   frame is the left one's turned half a turn about z, so its surface is turned too).
surfaces:
  - name: LeftFoot
    link: left_sole_link
    type: planar
    origin: {xyz: [-0.006, 0, 0], rpy: [3.141592653589793, 0, 0]}
    size: [0.20, 0.12]
  - name: RightFoot
    link: right_sole_link
    type: planar
    origin: {xyz: [-0.006, 0, 0], rpy: [3.141592653589793, 0, 0]}
    size: [0.20, 0.12]
  - name: LeftHand
    link: gripper_left_base_link
    type: planar
    origin: {xyz: [-0.002, -0.084, -0.054], rpy: [1.5707963267948966, 0, 0]}
    size: [0.09, 0.08]
  - name: RightHand
    link: gripper_right_base_link
    type: planar
    origin: {xyz: [-0.002, -0.084, -0.054], rpy: [-1.5707963267948966, 0, 3.141592653589793]}
    size: [0.09, 0.08]
