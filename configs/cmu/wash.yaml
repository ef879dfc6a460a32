# CMU subject 2, trial 10 ("wash self": bending down to the legs, arms around the body), a
# real recording nobody here made (../shared/data/mocap/cmu, on a development machine), on
# the project humanoid at full speed in Bullet. Its mapping is the one `mrqp mapping
# --propose` writes for the recording's Character Creator rig (cc.mapping.yaml: offsets from
# the N-pose it starts in) and its events the ones `mrqp detect-events` finds (both feet on
# the floor throughout).
#
# What it takes: the chest kept upright (retarget.yaml beside this file: it does not follow
# the human's T8). Following the human's trunk, bent 70-90 deg to wash its shins, the robot
# folded its chest at CHEST_P's 160 N m limit and fell at 3.6 s, with or without `balance`.
# Upright, it stands the whole 23 s with its CoM at least 99 mm inside its feet, its hands
# 0.06 / 0.12 m (rms) off the human's where it cannot bend as far. The `balance` constraint
# never binds here; it is the guard should a hand pull the CoM out.
scenario: cmu_wash
duration: 30.0          # upper bound: the run ends when the demonstration does
robot:
  module: ../../models/mrqp_humanoid/robot.yaml
  posture: half_sitting
  stance: [LeftFoot, RightFoot]
controller:
  mode: multi-robot
  dt: 0.005
  solver: {type: dense-active-set}
  constraints:
    - {type: dynamics}
    - {type: torque_limits, scale: 0.85}
    - {type: contact}
    - {type: friction_cone}
    - {type: joint_limits}
    - {type: balance, margin: 0.02}
  tasks:
    - {type: posture, entity: robot, posture: half_sitting, weight: 1, stiffness: 10}
    - {type: transform, name: chest_upright, entity: robot, frame: CHEST_Y_LINK, components: orientation, target: {xyz: [0, 0, 0], rpy: [0, 0, 0]}, dimensions: [0, 0, 0, 1, 1, 1], weight: 20, stiffness: 30}
demonstration:
  source: {type: bvh, file: ../../../shared/data/mocap/cmu/002_10.bvh, mapping: cc.mapping.yaml}
  events: 002_10.events.yaml
  retargeting: retarget.yaml
  com_reference: support_polygon
  com: {weight: 1000, stiffness: 30, filter_time: 0.3, feedback: 1.0}
  tracking: {weight: 100, stiffness: 30, orientation_weight: 0.3}
sim:
  backend: bullet
  dt: 0.001
snapshots:
  times: [2, 8, 14]
  camera: {eye: [2.4, -2.6, 1.6], target: [0.0, 0.0, 0.6]}
