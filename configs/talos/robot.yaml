# TALOS (PAL Robotics) as an mrqp robot module: the 32-joint control model of example-robot-data
# (talos_reduced.urdf). The URDF, its meshes and its SRDF stay in ../shared/data (never copied
# into the repository); this file only names them. The meshes' package://example-robot-data/
# robots/talos_data/... URIs are found by the rest of their path (the loader says so once).
name: talos
urdf: ../../../shared/data/robots/talos/talos_data/robots/talos_reduced.urdf
surfaces: talos.surfaces.yaml
# half_sitting comes from the SRDF's reference posture (group_state half_sitting).
srdf: ../../../shared/data/robots/talos/talos_data/srdf/talos.srdf
default_posture: half_sitting
