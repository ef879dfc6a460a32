# The scene of the CMU recordings of ../shared/data/mocap/cmu: the actor on the floor, nothing
# else (written by the project). World frame of the human: x forward, y left, z up; metres.
demo: cmu
human: {height: 1.75, mass: 70}
environment:
  ground:
    shape: plane
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
    surfaces:
      Top: {xyz: [0, 0, 0], rpy: [0, 0, 0], size: [20, 20]}
