# Contact events of demos/box_lift.bvh for JVRC-1 (configs/box_lift_jvrc1.yaml): the human's
# (demos/box_lift.events.yaml) with one change, written by hand. The human lets go of the box
# on one leg (12.5 s) and puts its right foot down after (14.5 s); JVRC-1 puts its foot down
# first (14.5 s) and lets go on both feet (14.6 s), its hands holding the box on the table
# in between. Leaning over the table on its left leg, JVRC-1's stance hip pitch (100 N m,
# 85 N m in the QP) carries the trunk and the arms' 16 kg only while its hands rest on the
# box: with the human's order it fell 0.07 s after letting go (the config's header has the
# numbers). Times are the demonstration's, in s.
motion: ../../demos/box_lift.bvh
scene: ../../demos/box_lift.scene.yaml
initial:
  - {pair: robot-environment, link: LeftFoot, environment: ground}
  - {pair: robot-environment, link: RightFoot, environment: ground}
  - {pair: object-environment, object: box, surface: Bottom, environment: ground}
events:
  - {time: 4.500, type: make, pair: robot-object, link: LeftHand, object: box, surface: Left}
  - {time: 4.500, type: make, pair: robot-object, link: RightHand, object: box, surface: Right}
  - {time: 5.000, type: break, pair: object-environment, object: box, surface: Bottom, environment: ground}
  - {time: 9.500, type: break, pair: robot-environment, link: RightFoot, environment: ground}
  - {time: 12.000, type: make, pair: object-environment, object: box, surface: Bottom, environment: table, environment_surface: Top}
  - {time: 14.500, type: make, pair: robot-environment, link: RightFoot, environment: ground}
  - {time: 14.600, type: break, pair: robot-object, link: LeftHand, object: box, surface: Left}
  - {time: 14.600, type: break, pair: robot-object, link: RightHand, object: box, surface: Right}
