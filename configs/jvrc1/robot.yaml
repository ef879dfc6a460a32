# JVRC-1 (the JRL/AIST virtual humanoid, jrl-umi3218/jvrc_description) as an mrqp robot module.
# The URDF and its meshes stay in ../shared/data (never copied into the repository); this file
# only names them. Its meshes are package://jvrc_description/..., found without a package
# path because the URDF's own ancestors are searched and urdf/ sits in that package folder.
name: jvrc1
urdf: ../../../shared/data/robots/jvrc1/jvrc_description/urdf/jvrc1.urdf
surfaces: jvrc1.surfaces.yaml
postures:
  # Bent-knee stance. Hip, knee and ankle pitch share the y axis, so with the pelvis upright
  # HIP_P + KNEE + ANKLE_P = 0 keeps the soles flat on the ground.
  # The hands are turned a quarter turn about the forearm so that the index-finger face of
  # each hand (the flat face the palm surfaces sit on, see jvrc1.surfaces.yaml) looks at the
  # body's midline, as a human palm does with the arms hanging: the retargeting calibrates
  # each surface against the human palm in this pose. The turn is shared by ELBOW_Y and
  # WRIST_Y (+-pi/4 each; their axes coincide at WRIST_R = 0) to leave both room either way.
  half_sitting:
    R_HIP_P: -0.38
    R_HIP_R: 0
    R_HIP_Y: 0
    R_KNEE: 0.72
    R_ANKLE_R: 0
    R_ANKLE_P: -0.34
    L_HIP_P: -0.38
    L_HIP_R: 0
    L_HIP_Y: 0
    L_KNEE: 0.72
    L_ANKLE_R: 0
    L_ANKLE_P: -0.34
    WAIST_Y: 0
    WAIST_P: 0
    WAIST_R: 0
    NECK_Y: 0
    NECK_R: 0
    NECK_P: 0
    R_SHOULDER_P: -0.05
    R_SHOULDER_R: -0.2
    R_SHOULDER_Y: 0
    R_ELBOW_P: -0.5
    R_ELBOW_Y: 0.7853981633974483
    R_WRIST_R: 0
    R_WRIST_Y: 0.7853981633974483
    L_SHOULDER_P: -0.05
    L_SHOULDER_R: 0.2
    L_SHOULDER_Y: 0
    L_ELBOW_P: -0.5
    L_ELBOW_Y: -0.7853981633974483
    L_WRIST_R: 0
    L_WRIST_Y: -0.7853981633974483
    # Fingers straight: the index finger then continues the hand's flat +x face.
    R_UTHUMB: 0
    R_LTHUMB: 0
    R_UINDEX: 0
    R_LINDEX: 0
    R_ULITTLE: 0
    R_LLITTLE: 0
    L_UTHUMB: 0
    L_LTHUMB: 0
    L_UINDEX: 0
    L_LINDEX: 0
    L_ULITTLE: 0
    L_LLITTLE: 0
default_posture: half_sitting
