# contact events of 002_10.bvh proposed by the 'kinematic' event detector
# (times in s of the demonstration; review before use)
motion: ../../../shared/data/mocap/cmu/002_10.bvh
scene: ground.scene.yaml
initial:
  - {pair: robot-environment, link: LeftFoot, environment: ground}
  - {pair: robot-environment, link: RightFoot, environment: ground}
events: []
