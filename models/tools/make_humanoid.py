#!/usr/bin/env python3
"""Generate mrqp_humanoid, the project's own HRP-4-class humanoid (stdlib only).

Writes, relative to the repository's models/ folder:
    mrqp_humanoid/urdf/mrqp_humanoid.urdf
    mrqp_humanoid/mrqp_humanoid.surfaces.yaml
    mrqp_humanoid/robot.yaml

Every number of the model is defined in this file: edit here, then run
    python3 models/tools/make_humanoid.py            # regenerate and print the summary
    python3 models/tools/make_humanoid.py --check    # exit 1 if the files on disk are stale

Conventions (see docs/models.md):
  * x forward, y left, z up. At q = 0 the robot stands straight, arms hanging down, every
    joint frame has the orientation of the base (identity rotations on every actuated joint).
  * Every actuated joint axis is +x (roll), +y (pitch) or +z (yaw). Left limits are the mirror
    of the right ones: same limits for pitch joints, negated and swapped for roll/yaw joints.
  * Pitch (+y) is positive when the child swings backward / the torso or head leans forward:
    knee flexion is positive (KNEE_P in [0, 2.6]), hip flexion (thigh forward) is negative,
    elbow flexion is negative (ELBOW_P in [-2.5, 0]), CHEST_P > 0 bends the torso forward,
    NECK_P > 0 looks down, SHOULDER_P < 0 raises the arm forward.
  * Roll (+x) is positive toward +y: the right leg/arm abducts with negative roll, the left
    one with positive roll. R_HAND_J0 closes with positive values, L_HAND_J0 with negative.
"""

import argparse
import math
import os
import sys

ROBOT = "mrqp_humanoid"
HERE = os.path.dirname(os.path.abspath(__file__))
MODEL_DIR = os.path.normpath(os.path.join(HERE, "..", ROBOT))
URDF_REL = "urdf/%s.urdf" % ROBOT
SURFACES_REL = "%s.surfaces.yaml" % ROBOT
ROBOT_YAML_REL = "robot.yaml"

TOTAL_MASS_TARGET = 39.0
TOTAL_MASS_TOL = 0.5
HALF_PI = math.pi / 2.0

# --------------------------------------------------------------------------------------------
# Colours: light grey shells, dark grey joints, an orange accent, a black visor.
MATERIALS = [
    ("shell", (0.86, 0.87, 0.89, 1.0)),
    ("joint", (0.24, 0.25, 0.28, 1.0)),
    ("accent", (0.95, 0.47, 0.13, 1.0)),
    ("visor", (0.06, 0.07, 0.09, 1.0)),
]

# --------------------------------------------------------------------------------------------
# Dimensions (m). Heights are along z at the zero configuration.
SOLE_TO_ANKLE = 0.085        # ankle axes above the sole plane
FOOT_LEN, FOOT_WID = 0.22, 0.12
FOOT_X = 0.015               # foot (and sole frame) centre ahead of the ankle axes
SHANK_LEN = 0.30             # knee -> ankle
THIGH_LEN = 0.30             # hip pitch -> knee
HIP_Y_TO_HIP_R = 0.07        # hip yaw -> hip roll/pitch (coincident)
BASE_TO_HIP_Y = 0.09         # pelvis origin -> hip yaw (down)
HIP_HALF_SPACING = 0.08      # |y| of the hips (and feet)
BASE_TO_CHEST_P = 0.10
CHEST_P_TO_CHEST_Y = 0.03
CHEST_Y_TO_NECK_Y = 0.31
NECK_Y_TO_NECK_P = 0.04
CHEST_Y_TO_SHOULDER_Z = 0.26
SHOULDER_HALF_SPACING = 0.19
SHOULDER_R_TO_Y = 0.06       # shoulder centre -> shoulder yaw (down)
SHOULDER_Y_TO_ELBOW = 0.18   # upper arm: 0.24 from the shoulder centre to the elbow
ELBOW_TO_WRIST_Y = 0.10
WRIST_Y_TO_WRIST_P = 0.12    # forearm: 0.22 from the elbow to the wrist centre
PALM_X, PALM_T, PALM_LEN = 0.07, 0.035, 0.09   # palm box: width (x), thickness (y), length (z)
PALM_TOP = 0.01              # palm box starts this far below the wrist centre
PALM_PAD = 0.022             # padded inner face of the palm: proud of the forearm (r 0.03) and elbow (r 0.037), so a palm laid on a surface touches it first
FINGER_LEN = 0.05

HALF_SITTING = {
    "HIP_P": -0.38, "KNEE_P": 0.74, "ANKLE_P": -0.36,
    "SHOULDER_P": -0.10, "SHOULDER_R": -0.20, "ELBOW_P": -0.50,   # right side; left mirrored
}


# --------------------------------------------------------------------------------------------
# Small linear algebra (3x3 matrices as tuples of rows).

def mat_mul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def mat_vec(a, v):
    return tuple(sum(a[i][k] * v[k] for k in range(3)) for i in range(3))


def vadd(a, b):
    return tuple(x + y for x, y in zip(a, b))


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return ((1, 0, 0), (0, c, -s), (0, s, c))


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return ((c, 0, s), (0, 1, 0), (-s, 0, c))


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return ((c, -s, 0), (s, c, 0), (0, 0, 1))


def rpy_matrix(rpy):
    """URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return mat_mul(rot_z(rpy[2]), mat_mul(rot_y(rpy[1]), rot_x(rpy[0])))


def axis_rotation(axis, q):
    ax = tuple(axis)
    if ax == (1, 0, 0):
        return rot_x(q)
    if ax == (0, 1, 0):
        return rot_y(q)
    if ax == (0, 0, 1):
        return rot_z(q)
    raise ValueError("axis must be +x, +y or +z, got %r" % (axis,))


class Pose:
    def __init__(self, R=((1, 0, 0), (0, 1, 0), (0, 0, 1)), p=(0.0, 0.0, 0.0)):
        self.R, self.p = R, tuple(p)

    def __mul__(self, other):
        return Pose(mat_mul(self.R, other.R), vadd(mat_vec(self.R, other.p), self.p))

    def apply(self, v):
        return vadd(mat_vec(self.R, v), self.p)


# --------------------------------------------------------------------------------------------
# Geometry and inertia primitives.

CYL_RPY = {"x": (0.0, HALF_PI, 0.0), "y": (HALF_PI, 0.0, 0.0), "z": (0.0, 0.0, 0.0)}


class Shape:
    def __init__(self, kind, dims, xyz=(0, 0, 0), rpy=(0, 0, 0), material="shell", name=None):
        self.kind, self.dims, self.xyz, self.rpy = kind, dims, tuple(xyz), tuple(rpy)
        self.material, self.name = material, name


def box(sx, sy, sz, xyz=(0, 0, 0), material="shell", name=None):
    return Shape("box", (sx, sy, sz), xyz, (0, 0, 0), material, name)


def cyl(r, length, axis="z", xyz=(0, 0, 0), material="joint", name=None):
    return Shape("cylinder", (r, length), xyz, CYL_RPY[axis], material, name)


def sphere(r, xyz=(0, 0, 0), material="joint", name=None):
    return Shape("sphere", (r,), xyz, (0, 0, 0), material, name)


def box_inertia(m, sx, sy, sz):
    return (m * (sy * sy + sz * sz) / 12.0, m * (sx * sx + sz * sz) / 12.0,
            m * (sx * sx + sy * sy) / 12.0)


def cylinder_inertia(m, r, length, axis):
    axial = 0.5 * m * r * r
    trans = m * (3.0 * r * r + length * length) / 12.0
    return {"x": (axial, trans, trans), "y": (trans, axial, trans), "z": (trans, trans, axial)}[axis]


class Link:
    def __init__(self, name, mass=None, com=(0, 0, 0), inertia=None, shape_desc="",
                 visuals=(), collisions=(), doc=""):
        self.name, self.mass, self.com, self.inertia = name, mass, tuple(com), inertia
        self.shape_desc, self.visuals, self.collisions, self.doc = shape_desc, list(visuals), \
            list(collisions), doc


def body(name, mass, com, inertia_shape, visuals, collisions, doc=""):
    """A link whose inertia is the one of a solid primitive of the link's mass about its CoM.

    inertia_shape: ("box", sx, sy, sz) or ("cylinder", r, length, axis)."""
    kind = inertia_shape[0]
    if kind == "box":
        diag = box_inertia(mass, *inertia_shape[1:])
        desc = "box %s x %s x %s" % tuple(fmt(v) for v in inertia_shape[1:])
    elif kind == "cylinder":
        diag = cylinder_inertia(mass, *inertia_shape[1:])
        desc = "cylinder r %s l %s along %s" % (fmt(inertia_shape[1]), fmt(inertia_shape[2]),
                                               inertia_shape[3])
    else:
        raise ValueError(kind)
    return Link(name, mass, com, diag, desc, visuals, collisions, doc)


class Joint:
    def __init__(self, name, jtype, parent, child, xyz, rpy=(0, 0, 0), axis=None, lower=None,
                 upper=None, velocity=None, effort=None, damping=None):
        self.name, self.type, self.parent, self.child = name, jtype, parent, child
        self.xyz, self.rpy, self.axis = tuple(xyz), tuple(rpy), axis
        self.lower, self.upper, self.velocity, self.effort, self.damping = \
            lower, upper, velocity, effort, damping


# --------------------------------------------------------------------------------------------
# The robot.

# name suffix: (axis, lower, upper, velocity, effort, damping) for the RIGHT side / centre.
JOINT_SPECS = {
    "HIP_Y": ((0, 0, 1), -0.80, 0.80, 5.0, 60.0, 0.2),
    "HIP_R": ((1, 0, 0), -0.70, 0.35, 5.0, 120.0, 0.2),
    "HIP_P": ((0, 1, 0), -2.30, 1.00, 6.0, 200.0, 0.2),
    "KNEE_P": ((0, 1, 0), 0.00, 2.60, 7.0, 150.0, 0.2),
    "ANKLE_P": ((0, 1, 0), -1.20, 1.20, 6.0, 120.0, 0.2),
    "ANKLE_R": ((1, 0, 0), -0.60, 0.60, 6.0, 80.0, 0.2),
    "CHEST_P": ((0, 1, 0), -0.35, 1.30, 4.0, 160.0, 0.2),
    "CHEST_Y": ((0, 0, 1), -1.00, 1.00, 4.0, 100.0, 0.2),
    "NECK_Y": ((0, 0, 1), -1.20, 1.20, 6.0, 15.0, 0.05),
    "NECK_P": ((0, 1, 0), -0.60, 0.90, 6.0, 15.0, 0.05),
    "SHOULDER_P": ((0, 1, 0), -3.00, 1.00, 6.0, 50.0, 0.1),
    "SHOULDER_R": ((1, 0, 0), -1.70, 0.60, 6.0, 80.0, 0.1),
    "SHOULDER_Y": ((0, 0, 1), -2.00, 2.00, 6.0, 50.0, 0.1),
    "ELBOW_P": ((0, 1, 0), -2.50, 0.00, 6.0, 30.0, 0.1),
    "WRIST_Y": ((0, 0, 1), -2.60, 2.60, 8.0, 10.0, 0.05),
    "WRIST_P": ((0, 1, 0), -1.40, 1.40, 8.0, 10.0, 0.05),
    "WRIST_R": ((1, 0, 0), -1.40, 1.40, 8.0, 10.0, 0.05),
    "HAND_J0": ((1, 0, 0), 0.00, 1.50, 3.0, 5.0, 0.02),
}


def revolute(name, parent, child, xyz, spec_key, mirror=False):
    axis, lo, hi, vel, eff, damp = JOINT_SPECS[spec_key]
    if mirror and axis != (0, 1, 0):
        lo, hi = -hi, -lo
    return Joint(name, "revolute", parent, child, xyz, (0, 0, 0), axis, lo, hi, vel, eff, damp)


def fixed(name, parent, child, xyz, rpy=(0, 0, 0)):
    return Joint(name, "fixed", parent, child, xyz, rpy)


def build_robot():
    links, joints = [], []

    def add(link, joint=None):
        links.append(link)
        if joint is not None:
            joints.append(joint)

    # Pelvis.
    add(body("base_link", 6.0, (0, 0, -0.02), ("box", 0.18, 0.25, 0.14), [
        box(0.18, 0.25, 0.12, (-0.005, 0, -0.02), "shell", "pelvis"),
        box(0.12, 0.20, 0.02, (0.0, 0, -0.085), "joint", "pelvis_bottom"),
        box(0.008, 0.10, 0.03, (0.0865, 0, 0.0), "accent", "pelvis_badge"),
    ], [box(0.18, 0.25, 0.12, (-0.005, 0, -0.02))], "pelvis, root of the tree"))

    # IMU on the pelvis (massless frame).
    add(Link("imu_link", doc="IMU frame on the pelvis (massless)"),
        fixed("imu_joint", "base_link", "imu_link", (0, 0, 0)))

    # Legs, right then left (y sign sy; the foot/hip positions are mirrored).
    for side, sy in (("R", -1.0), ("L", 1.0)):
        lo = side.lower()
        mirror = side == "L"
        pre = side + "_"
        add(body(pre + "HIP_Y_LINK", 0.4, (0, 0, -0.03), ("cylinder", 0.045, 0.08, "z"), [
            cyl(0.042, 0.08, "z", (0, 0, -0.03), "joint"),
        ], [cyl(0.042, 0.08, "z", (0, 0, -0.03))], "hip yaw housing"),
            revolute(pre + "HIP_Y", "base_link", pre + "HIP_Y_LINK",
                     (0, sy * HIP_HALF_SPACING, -BASE_TO_HIP_Y), "HIP_Y", mirror))
        add(body(pre + "HIP_R_LINK", 0.5, (0, 0, 0), ("box", 0.10, 0.09, 0.09), [
            sphere(0.055, (0, 0, 0), "joint"),
            cyl(0.038, 0.12, "x", (0, 0, 0), "joint"),
        ], [sphere(0.055)], "hip roll/pitch cross"),
            revolute(pre + "HIP_R", pre + "HIP_Y_LINK", pre + "HIP_R_LINK",
                     (0, 0, -HIP_Y_TO_HIP_R), "HIP_R", mirror))
        add(body(pre + "HIP_P_LINK", 3.0, (0, 0, -0.13), ("box", 0.11, 0.10, THIGH_LEN), [
            box(0.11, 0.10, 0.21, (0, 0, -0.145), "shell"),
            box(0.008, 0.06, 0.12, (0.059, 0, -0.15), "accent"),
        ], [box(0.11, 0.10, 0.21, (0, 0, -0.145))], "thigh"),
            revolute(pre + "HIP_P", pre + "HIP_R_LINK", pre + "HIP_P_LINK", (0, 0, 0),
                     "HIP_P", mirror))
        add(body(pre + "KNEE_P_LINK", 1.8, (0, 0, -0.12), ("box", 0.095, 0.09, SHANK_LEN), [
            cyl(0.05, 0.105, "y", (0, 0, 0), "joint"),
            box(0.095, 0.085, 0.21, (0, 0, -0.15), "shell"),
        ], [cyl(0.05, 0.105, "y"), box(0.095, 0.085, 0.21, (0, 0, -0.15))], "shank"),
            revolute(pre + "KNEE_P", pre + "HIP_P_LINK", pre + "KNEE_P_LINK",
                     (0, 0, -THIGH_LEN), "KNEE_P", mirror))
        add(body(pre + "ANKLE_P_LINK", 0.3, (0, 0, 0), ("box", 0.06, 0.08, 0.06), [
            cyl(0.035, 0.085, "y", (0, 0, 0), "joint"),
        ], [cyl(0.035, 0.085, "y")], "ankle pitch/roll cross"),
            revolute(pre + "ANKLE_P", pre + "KNEE_P_LINK", pre + "ANKLE_P_LINK",
                     (0, 0, -SHANK_LEN), "ANKLE_P", mirror))
        sole_z = -SOLE_TO_ANKLE
        add(body(pre + "ANKLE_R_LINK", 1.0, (FOOT_X, 0, -0.06),
                 ("box", FOOT_LEN, FOOT_WID, 0.05), [
            cyl(0.03, 0.075, "x", (0, 0, 0), "joint"),
            box(0.07, 0.075, 0.04, (0, 0, -0.035), "shell"),
            box(FOOT_LEN, FOOT_WID, 0.025, (FOOT_X, 0, sole_z + 0.0175), "shell"),
            box(FOOT_LEN, FOOT_WID, 0.005, (FOOT_X, 0, sole_z + 0.0025), "joint"),
            box(0.06, 0.004, 0.012, (FOOT_X + 0.05, sy * (FOOT_WID / 2 + 0.002),
                                     sole_z + 0.018), "accent"),
        ], [box(FOOT_LEN, FOOT_WID, 0.03, (FOOT_X, 0, sole_z + 0.015)),
            box(0.07, 0.075, 0.04, (0, 0, -0.035))], "foot"),
            revolute(pre + "ANKLE_R", pre + "ANKLE_P_LINK", pre + "ANKLE_R_LINK", (0, 0, 0),
                     "ANKLE_R", mirror))
        add(Link(lo + "_sole", doc="sole frame: centre of the sole rectangle, z up"),
            fixed(lo + "_sole_joint", pre + "ANKLE_R_LINK", lo + "_sole", (FOOT_X, 0, sole_z)))

    # Waist and torso.
    add(body("CHEST_P_LINK", 1.0, (0, 0, 0), ("box", 0.10, 0.16, 0.06), [
        cyl(0.045, 0.16, "y", (0, 0, 0), "joint"),
    ], [cyl(0.045, 0.16, "y")], "waist pitch housing"),
        revolute("CHEST_P", "base_link", "CHEST_P_LINK", (0, 0, BASE_TO_CHEST_P), "CHEST_P"))
    sh_z = CHEST_Y_TO_SHOULDER_Z
    add(body("CHEST_Y_LINK", 9.5, (-0.01, 0, 0.16), ("box", 0.18, 0.24, 0.30), [
        cyl(0.07, 0.03, "z", (0, 0, 0.01), "joint", "waist_bearing"),
        box(0.17, 0.24, 0.27, (0, 0, 0.16), "shell", "chest"),
        box(0.07, 0.18, 0.18, (-0.11, 0, 0.17), "shell", "backpack"),
        box(0.008, 0.12, 0.07, (0.089, 0, 0.21), "accent", "chest_plate"),
        cyl(0.035, 0.06, "y", (0, -0.14, sh_z), "joint", "r_shoulder_axle"),
        cyl(0.035, 0.06, "y", (0, 0.14, sh_z), "joint", "l_shoulder_axle"),
        cyl(0.035, 0.02, "z", (0, 0, 0.30), "joint", "neck_base"),
    ], [box(0.17, 0.24, 0.27, (0, 0, 0.16)), box(0.07, 0.18, 0.18, (-0.11, 0, 0.17))],
        "torso"),
        revolute("CHEST_Y", "CHEST_P_LINK", "CHEST_Y_LINK", (0, 0, CHEST_P_TO_CHEST_Y),
                 "CHEST_Y"))

    # Neck and head.
    add(body("NECK_Y_LINK", 0.3, (0, 0, 0.02), ("cylinder", 0.03, 0.05, "z"), [
        cyl(0.025, 0.04, "z", (0, 0, 0.02), "joint"),
    ], [cyl(0.025, 0.04, "z", (0, 0, 0.02))], "neck"),
        revolute("NECK_Y", "CHEST_Y_LINK", "NECK_Y_LINK", (0, 0, CHEST_Y_TO_NECK_Y), "NECK_Y"))
    add(body("NECK_P_LINK", 2.0, (0.01, 0, 0.095), ("box", 0.16, 0.15, 0.16), [
        cyl(0.022, 0.06, "y", (0, 0, 0), "joint"),
        box(0.16, 0.15, 0.15, (0.005, 0, 0.10), "shell", "skull"),
        box(0.012, 0.12, 0.045, (0.0905, 0, 0.11), "visor", "visor"),
        cyl(0.03, 0.012, "y", (0, -0.081, 0.10), "accent", "r_ear"),
        cyl(0.03, 0.012, "y", (0, 0.081, 0.10), "accent", "l_ear"),
    ], [box(0.17, 0.15, 0.15, (0.01, 0, 0.10))], "head"),
        revolute("NECK_P", "NECK_Y_LINK", "NECK_P_LINK", (0, 0, NECK_Y_TO_NECK_P), "NECK_P"))
    add(body("head_camera", 0.1, (0, 0, 0), ("box", 0.02, 0.06, 0.03), [
        cyl(0.012, 0.006, "x", (0, 0, 0), "accent", "lens"),
    ], [], "camera frame, x forward, z up (not an optical frame)"),
        fixed("head_camera_joint", "NECK_P_LINK", "head_camera", (0.0965, 0, 0.11)))

    # Arms, right then left.
    for side, sy in (("R", -1.0), ("L", 1.0)):
        lo = side.lower()
        mirror = side == "L"
        pre = side + "_"
        med = -sy    # medial (toward the body) direction along y
        add(body(pre + "SHOULDER_P_LINK", 0.3, (0, 0, 0), ("cylinder", 0.045, 0.09, "y"), [
            cyl(0.045, 0.09, "y", (0, 0, 0), "joint"),
        ], [], "shoulder pitch housing"),
            revolute(pre + "SHOULDER_P", "CHEST_Y_LINK", pre + "SHOULDER_P_LINK",
                     (0, sy * SHOULDER_HALF_SPACING, sh_z), "SHOULDER_P", mirror))
        add(body(pre + "SHOULDER_R_LINK", 0.3, (0, 0, 0), ("box", 0.08, 0.08, 0.08), [
            sphere(0.052, (0, 0, 0), "shell"),
        ], [sphere(0.052)], "shoulder ball"),
            revolute(pre + "SHOULDER_R", pre + "SHOULDER_P_LINK", pre + "SHOULDER_R_LINK",
                     (0, 0, 0), "SHOULDER_R", mirror))
        add(body(pre + "SHOULDER_Y_LINK", 1.0, (0, 0, -0.07), ("cylinder", 0.04, 0.22, "z"), [
            cyl(0.043, 0.012, "z", (0, 0, -0.004), "accent"),
            cyl(0.04, 0.13, "z", (0, 0, -0.075), "shell"),
        ], [cyl(0.04, 0.13, "z", (0, 0, -0.075))], "upper arm"),
            revolute(pre + "SHOULDER_Y", pre + "SHOULDER_R_LINK", pre + "SHOULDER_Y_LINK",
                     (0, 0, -SHOULDER_R_TO_Y), "SHOULDER_Y", mirror))
        add(body(pre + "ELBOW_P_LINK", 0.6, (0, 0, -0.04), ("cylinder", 0.035, 0.10, "z"), [
            cyl(0.037, 0.075, "y", (0, 0, 0), "joint"),
            cyl(0.034, 0.075, "z", (0, 0, -0.06), "shell"),
        ], [cyl(0.037, 0.075, "y"), cyl(0.034, 0.075, "z", (0, 0, -0.06))], "forearm (upper)"),
            revolute(pre + "ELBOW_P", pre + "SHOULDER_Y_LINK", pre + "ELBOW_P_LINK",
                     (0, 0, -SHOULDER_Y_TO_ELBOW), "ELBOW_P", mirror))
        add(body(pre + "WRIST_Y_LINK", 0.3, (0, 0, -0.05), ("cylinder", 0.03, 0.12, "z"), [
            cyl(0.036, 0.012, "z", (0, 0, 0), "joint"),
            cyl(0.03, 0.09, "z", (0, 0, -0.055), "shell"),
        ], [cyl(0.03, 0.09, "z", (0, 0, -0.055))], "forearm (lower)"),
            revolute(pre + "WRIST_Y", pre + "ELBOW_P_LINK", pre + "WRIST_Y_LINK",
                     (0, 0, -ELBOW_TO_WRIST_Y), "WRIST_Y", mirror))
        add(body(pre + "WRIST_P_LINK", 0.1, (0, 0, 0), ("box", 0.04, 0.04, 0.04), [
            sphere(0.028, (0, 0, 0), "joint"),
        ], [sphere(0.028)], "wrist cross"),
            revolute(pre + "WRIST_P", pre + "WRIST_Y_LINK", pre + "WRIST_P_LINK",
                     (0, 0, -WRIST_Y_TO_WRIST_P), "WRIST_P", mirror))
        palm_zc = -(PALM_TOP + PALM_LEN / 2)
        add(body(pre + "WRIST_R_LINK", 0.4, (0, 0, palm_zc), ("box", PALM_X, PALM_T, 0.10), [
            box(PALM_X, PALM_T, PALM_LEN, (0, 0, palm_zc), "shell", "palm"),
            box(0.06, PALM_PAD, 0.08, (0, med * (PALM_T / 2 + PALM_PAD / 2), palm_zc),
                "joint", "palm_pad"),
        ], [box(PALM_X, PALM_T + PALM_PAD, PALM_LEN, (0, med * PALM_PAD / 2, palm_zc))],
            "hand (palm)"),
            revolute(pre + "WRIST_R", pre + "WRIST_P_LINK", pre + "WRIST_R_LINK", (0, 0, 0),
                     "WRIST_R", mirror))
        # Palm frame: on the pad surface, z out of the palm (medial at q = 0), x forward,
        # y along the fingers for the right hand (down) and opposite for the left one (up).
        add(Link(lo + "_palm", doc="palm centre, z out of the palm"),
            fixed(lo + "_palm_joint", pre + "WRIST_R_LINK", lo + "_palm",
                  (0, med * (PALM_T / 2 + PALM_PAD), palm_zc), (sy * HALF_PI, 0, 0)))
        add(body(pre + "HAND_J0_LINK", 0.05, (0, 0, -0.03), ("box", 0.065, 0.025, 0.055), [
            cyl(0.011, 0.066, "x", (0, 0, 0), "joint"),
            box(0.065, 0.024, FINGER_LEN, (0, 0, -0.01 - FINGER_LEN / 2), "shell"),
        ], [box(0.065, 0.024, FINGER_LEN, (0, 0, -0.01 - FINGER_LEN / 2))], "finger"),
            revolute(pre + "HAND_J0", pre + "WRIST_R_LINK", pre + "HAND_J0_LINK",
                     (0, med * 0.004, -(PALM_TOP + PALM_LEN)), "HAND_J0", mirror))
    return links, joints


def half_sitting_posture(joints):
    q = {j.name: 0.0 for j in joints if j.type != "fixed"}
    for side in "RL":
        for key, val in HALF_SITTING.items():
            axis = JOINT_SPECS[key][0]
            q[side + "_" + key] = val if (axis == (0, 1, 0) or side == "R") else -val
    return q


# --------------------------------------------------------------------------------------------
# Kinematics.

class Tree:
    def __init__(self, links, joints):
        self.links = {l.name: l for l in links}
        self.link_order = [l.name for l in links]
        self.joints = joints
        self.parent_joint = {j.child: j for j in joints}
        roots = [n for n in self.link_order if n not in self.parent_joint]
        if len(roots) != 1:
            raise SystemExit("expected one root link, got %r" % roots)
        self.root = roots[0]
        self.children = {n: [] for n in self.link_order}
        for j in joints:
            self.children[j.parent].append(j)

    def fk(self, q, base=Pose()):
        poses = {self.root: base}
        stack = [self.root]
        while stack:
            name = stack.pop()
            for j in self.children[name]:
                T = poses[name] * Pose(rpy_matrix(j.rpy), j.xyz)
                if j.type != "fixed":
                    T = T * Pose(axis_rotation(j.axis, q.get(j.name, 0.0)))
                poses[j.child] = T
                stack.append(j.child)
        return poses

    def total_mass(self):
        return sum(l.mass or 0.0 for l in self.links.values())

    def com(self, poses):
        m = self.total_mass()
        c = [0.0, 0.0, 0.0]
        for l in self.links.values():
            if l.mass:
                p = poses[l.name].apply(l.com)
                for i in range(3):
                    c[i] += l.mass * p[i] / m
        return tuple(c)

    def visual_z_range(self, poses):
        zmin, zmax = float("inf"), -float("inf")
        for l in self.links.values():
            for s in l.visuals:
                T = poses[l.name] * Pose(rpy_matrix(s.rpy), s.xyz)
                zc = T.p[2]
                row = T.R[2]
                if s.kind == "box":
                    ext = sum(abs(row[k]) * s.dims[k] / 2 for k in range(3))
                elif s.kind == "cylinder":
                    az = abs(row[2])
                    ext = az * s.dims[1] / 2 + s.dims[0] * math.sqrt(max(0.0, 1 - az * az))
                else:
                    ext = s.dims[0]
                zmin, zmax = min(zmin, zc - ext), max(zmax, zc + ext)
        return zmin, zmax


# --------------------------------------------------------------------------------------------
# Output.

def fmt(v):
    """Fixed-point, no exponent (some hand-written parsers dislike 1e-05), trailing zeros cut."""
    if abs(v) < 5e-13:
        return "0"
    s = "%.10f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def vec(v):
    return " ".join(fmt(x) for x in v)


def geometry_xml(s):
    if s.kind == "box":
        return '<box size="%s"/>' % vec(s.dims)
    if s.kind == "cylinder":
        return '<cylinder radius="%s" length="%s"/>' % (fmt(s.dims[0]), fmt(s.dims[1]))
    return '<sphere radius="%s"/>' % fmt(s.dims[0])


def urdf_text(links, joints):
    out = []
    w = out.append
    w('<?xml version="1.0"?>')
    w("<!-- %s: the mrqp project's own HRP-4-class humanoid." % ROBOT)
    w("     GENERATED by models/tools/make_humanoid.py - do not edit by hand; edit the generator")
    w("     and run it again. Conventions and joint table: docs/models.md. -->")
    w('<robot name="%s">' % ROBOT)
    for name, rgba in MATERIALS:
        w('  <material name="%s">' % name)
        w('    <color rgba="%s"/>' % vec(rgba))
        w("  </material>")
    parent_joint = {j.child: j for j in joints}
    for link in links:
        j = parent_joint.get(link.name)
        if j is not None:
            w("")
            w('  <joint name="%s" type="%s">' % (j.name, j.type))
            w('    <parent link="%s"/>' % j.parent)
            w('    <child link="%s"/>' % j.child)
            w('    <origin xyz="%s" rpy="%s"/>' % (vec(j.xyz), vec(j.rpy)))
            if j.type != "fixed":
                w('    <axis xyz="%s"/>' % vec(j.axis))
                w('    <limit lower="%s" upper="%s" velocity="%s" effort="%s"/>'
                  % (fmt(j.lower), fmt(j.upper), fmt(j.velocity), fmt(j.effort)))
                w('    <dynamics damping="%s" friction="0"/>' % fmt(j.damping))
            w("  </joint>")
        w('  <link name="%s">' % link.name)
        if link.doc:
            w("    <!-- %s -->" % link.doc)
        if link.mass:
            ixx, iyy, izz = link.inertia
            w("    <inertial>")
            w("      <!-- solid %s, %s kg -->" % (link.shape_desc, fmt(link.mass)))
            w('      <origin xyz="%s" rpy="0 0 0"/>' % vec(link.com))
            w('      <mass value="%s"/>' % fmt(link.mass))
            w('      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>'
              % (fmt(ixx), fmt(iyy), fmt(izz)))
            w("    </inertial>")
        for i, s in enumerate(link.visuals):
            vname = s.name or "%s_visual_%d" % (link.name, i)
            w('    <visual name="%s">' % vname)
            w('      <origin xyz="%s" rpy="%s"/>' % (vec(s.xyz), vec(s.rpy)))
            w("      <geometry>%s</geometry>" % geometry_xml(s))
            w('      <material name="%s"/>' % s.material)
            w("    </visual>")
        for i, s in enumerate(link.collisions):
            w('    <collision name="%s_collision_%d">' % (link.name, i))
            w('      <origin xyz="%s" rpy="%s"/>' % (vec(s.xyz), vec(s.rpy)))
            w("      <geometry>%s</geometry>" % geometry_xml(s))
            w("    </collision>")
        w("  </link>")
    w("</robot>")
    return "\n".join(out) + "\n"


def surfaces_text():
    hand = [0.06, 0.08]        # across the palm (x) by along the fingers (y)
    foot = [FOOT_LEN, FOOT_WID]
    grip = [[0.025, 0.03, 0], [0.025, -0.03, 0], [-0.025, 0.03, 0], [-0.025, -0.03, 0]]

    def pts(points):
        return "[" + ", ".join("[" + ", ".join(fmt(c) for c in p) + "]" for p in points) + "]"

    def size(s):
        return "[" + ", ".join(fmt(c) for c in s) + "]"

    lines = [
        "# Contact surfaces of %s. Each surface frame's z axis is the outward normal." % ROBOT,
        "# GENERATED by models/tools/make_humanoid.py - do not edit by hand.",
        "# Feet: the whole sole rectangle; the sole frames are at its centre with z up, so the",
        "#   surface frame is turned half a turn about x: z points down, out of the sole.",
        "# Hands: the palm pads (palm frames: z out of the palm, x toward the thumb side, i.e.",
        "#   forward with the arms hanging), for leaning on a table or pressing on a box side.",
        "# Grippers: four points on the palm pad, for grasping a handle.",
        "surfaces:",
    ]
    for name, link in (("LeftFoot", "l_sole"), ("RightFoot", "r_sole")):
        lines += ["  - name: %s" % name, "    link: %s" % link, "    type: planar",
                  "    origin: {xyz: [0, 0, 0], rpy: [3.141592653589793, 0, 0]}",
                  "    size: %s" % size(foot)]
    for name, link in (("LeftHand", "l_palm"), ("RightHand", "r_palm")):
        lines += ["  - name: %s" % name, "    link: %s" % link, "    type: planar",
                  "    origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}", "    size: %s" % size(hand)]
    for name, link in (("LeftGripper", "l_palm"), ("RightGripper", "r_palm")):
        lines += ["  - name: %s" % name, "    link: %s" % link, "    type: points",
                  "    origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}", "    points: %s" % pts(grip)]
    return "\n".join(lines) + "\n"


def robot_yaml_text(joints, q_half, base_z):
    lines = [
        "# %s: the mrqp project's own HRP-4-class humanoid (docs/models.md)." % ROBOT,
        "# GENERATED by models/tools/make_humanoid.py - do not edit by hand.",
        "name: %s" % ROBOT,
        "urdf: %s" % URDF_REL,
        "surfaces: %s" % SURFACES_REL,
        "postures:",
        "  # HRP-style bent-knee stance; hip + knee + ankle pitch = 0 keeps the soles flat.",
        "  # With the pelvis upright, the soles touch z = 0 for a base height of %s m." % fmt(
            round(base_z, 4)),
        "  half_sitting:",
    ]
    for j in joints:
        if j.type != "fixed":
            lines.append("    %s: %s" % (j.name, fmt(q_half[j.name])))
    lines.append("default_posture: half_sitting")
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------------------------
# Self-checks.

def check_model(tree, joints, q_half):
    errors = []
    mass = tree.total_mass()
    if abs(mass - TOTAL_MASS_TARGET) > TOTAL_MASS_TOL:
        errors.append("total mass %.3f kg is not %.1f +- %.1f" % (mass, TOTAL_MASS_TARGET,
                                                                   TOTAL_MASS_TOL))
    moving = {j.child for j in joints if j.type != "fixed"} | {tree.root}
    for l in tree.links.values():
        if l.name in moving and not (l.mass and l.mass > 0):
            errors.append("moving link %s has no positive mass" % l.name)
        if l.mass:
            a, b, c = l.inertia
            if min(a, b, c) <= 0:
                errors.append("%s: inertia not positive definite" % l.name)
            if a + b < c or b + c < a or a + c < b:
                errors.append("%s: inertia violates the triangle inequality" % l.name)
    names = [j.name for j in joints]
    if len(set(names)) != len(names):
        errors.append("duplicate joint names")
    actuated = [j for j in joints if j.type != "fixed"]
    if len(actuated) != 32:
        errors.append("expected 32 actuated joints, got %d" % len(actuated))
    for j in actuated:
        if not j.lower <= q_half[j.name] <= j.upper:
            errors.append("half_sitting %s = %g outside [%g, %g]" % (j.name, q_half[j.name],
                                                                     j.lower, j.upper))
        if not j.lower <= 0.0 <= j.upper:
            errors.append("zero configuration outside the limits of %s" % j.name)
    for side in "RL":
        s = sum(q_half[side + k] for k in ("_HIP_P", "_KNEE_P", "_ANKLE_P"))
        if abs(s) > 1e-12:
            errors.append("%s hip+knee+ankle pitch = %g, soles not flat" % (side, s))
    return errors


def analyse(links, joints):
    tree = Tree(links, joints)
    q_half = half_sitting_posture(joints)
    q0 = {j.name: 0.0 for j in joints if j.type != "fixed"}
    errors = check_model(tree, joints, q_half)

    # Zero configuration: put the soles on z = 0.
    p0 = tree.fk(q0)
    sole0 = p0["r_sole"].p[2]
    base0 = -sole0
    zmin0, zmax0 = tree.visual_z_range(p0)
    height = zmax0 - sole0
    if abs((zmin0 - sole0)) > 1e-9:
        errors.append("some visual geometry is below the soles at q = 0 (%.4f)" % (zmin0 - sole0))

    # Half sitting.
    ph = tree.fk(q_half)
    rs, ls = ph["r_sole"], ph["l_sole"]
    base_half = -rs.p[2]
    for s in (rs, ls):
        nz = s.R[2][2]
        if abs(nz - 1.0) > 1e-9:
            errors.append("a sole is not horizontal at half_sitting (n_z = %.9f)" % nz)
    if abs(rs.p[2] - ls.p[2]) > 1e-9:
        errors.append("soles not coplanar at half_sitting (dz = %g)" % (rs.p[2] - ls.p[2]))
    base = Pose(p=(0, 0, base_half))
    ph = tree.fk(q_half, base)
    com = tree.com(ph)
    rs, ls = ph["r_sole"], ph["l_sole"]
    # Support polygon of the two (parallel, axis-aligned) feet: its bounding rectangle.
    xs = [s.p[0] + d for s in (rs, ls) for d in (-FOOT_LEN / 2, FOOT_LEN / 2)]
    ys = [s.p[1] + d for s in (rs, ls) for d in (-FOOT_WID / 2, FOOT_WID / 2)]
    margin_x = min(com[0] - min(xs), max(xs) - com[0])
    margin_y = min(com[1] - min(ys), max(ys) - com[1])
    between = min(rs.p[1], ls.p[1]) <= com[1] <= max(rs.p[1], ls.p[1])
    if not (between and margin_x > 0.03 and margin_y > 0.03):
        errors.append("CoM (%.4f, %.4f) not well over the feet at half_sitting" % com[:2])
    feet_centre_x = 0.5 * (rs.p[0] + ls.p[0])
    pz = tree.visual_z_range(ph)[0]
    if pz < -1e-9:
        errors.append("geometry below the ground at half_sitting (%.4f)" % pz)

    com0 = tree.com(tree.fk(q0, Pose(p=(0, 0, base0))))
    summary = [
        "%s summary" % ROBOT,
        "  links %d (%d with mass), joints %d actuated + %d fixed, nq = %d, nv = %d"
        % (len(links), sum(1 for l in links if l.mass),
           sum(1 for j in joints if j.type != "fixed"), sum(1 for j in joints if j.type == "fixed"),
           sum(1 for j in joints if j.type != "fixed") + 7,
           sum(1 for j in joints if j.type != "fixed") + 6),
        "  total mass                         %.3f kg" % tree.total_mass(),
        "  zero configuration: head top above the soles %.4f m, base height %.4f m, CoM z %.4f m"
        % (height, base0, com0[2]),
        "  half_sitting: base height (soles on z = 0)   %.4f m" % base_half,
        "  half_sitting: CoM                            (%.4f, %.4f, %.4f) m"
        % com,
        "  half_sitting: feet centre x %.4f m, CoM - feet centre x %.4f m; support margins"
        " x %.3f m, y %.3f m" % (feet_centre_x, com[0] - feet_centre_x, margin_x, margin_y),
        "  half_sitting: soles at x = %.4f / %.4f, y = %.4f / %.4f, z = %.6f / %.6f"
        % (rs.p[0], ls.p[0], rs.p[1], ls.p[1], round(rs.p[2], 9) + 0.0, round(ls.p[2], 9) + 0.0),
    ]
    return q_half, base_half, summary, errors


def verify_urdf_text(text):
    """Re-read the generated URDF (xml.etree) and check it as a loader would see it."""
    import xml.etree.ElementTree as ET
    errors = []
    root = ET.fromstring(text)
    if root.tag != "robot" or root.get("name") != ROBOT:
        errors.append("root element is not <robot name=%s>" % ROBOT)
    links = [l.get("name") for l in root.findall("link")]
    if len(set(links)) != len(links):
        errors.append("duplicate link names")
    materials = {m.get("name") for m in root.findall("material")}
    children, mass = set(), 0.0
    revolute = 0
    for j in root.findall("joint"):
        p, c = j.find("parent").get("link"), j.find("child").get("link")
        if p not in links or c not in links:
            errors.append("joint %s names a missing link" % j.get("name"))
        if c in children:
            errors.append("link %s has two parents" % c)
        children.add(c)
        if j.get("type") == "revolute":
            revolute += 1
            lim = j.find("limit")
            if lim is None or float(lim.get("lower")) >= float(lim.get("upper")) or \
                    float(lim.get("velocity")) <= 0 or float(lim.get("effort")) <= 0:
                errors.append("joint %s: bad or missing <limit>" % j.get("name"))
            axis = tuple(float(v) for v in j.find("axis").get("xyz").split())
            if sorted(axis) != [0.0, 0.0, 1.0]:
                errors.append("joint %s: axis %r is not +x, +y or +z" % (j.get("name"), axis))
        elif j.get("type") != "fixed":
            errors.append("joint %s: unexpected type %s" % (j.get("name"), j.get("type")))
    roots = [l for l in links if l not in children]
    if roots != ["base_link"]:
        errors.append("roots are %r, expected ['base_link']" % roots)
    if revolute != 32:
        errors.append("%d revolute joints in the file, expected 32" % revolute)
    for l in root.findall("link"):
        inertial = l.find("inertial")
        if inertial is not None:
            m = float(inertial.find("mass").get("value"))
            I = inertial.find("inertia")
            a, b, c = (float(I.get(k)) for k in ("ixx", "iyy", "izz"))
            off = [float(I.get(k)) for k in ("ixy", "ixz", "iyz")]
            if m <= 0 or min(a, b, c) <= 0 or any(off) or a + b < c or b + c < a or a + c < b:
                errors.append("link %s: bad inertial in the file" % l.get("name"))
            mass += m
        for v in l.findall("visual"):
            mat = v.find("material")
            if mat is None or mat.get("name") not in materials:
                errors.append("link %s: visual without a defined material" % l.get("name"))
    if abs(mass - TOTAL_MASS_TARGET) > TOTAL_MASS_TOL:
        errors.append("mass in the file %.4f kg" % mass)
    return errors


# --------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="do not write; exit 1 if the files on disk differ from the generated ones")
    ap.add_argument("--out", default=MODEL_DIR, help="output folder (default: %(default)s)")
    args = ap.parse_args()

    links, joints = build_robot()
    q_half, base_half, summary, errors = analyse(links, joints)
    print("\n".join(summary))
    if errors:
        for e in errors:
            print("CHECK FAILED: " + e, file=sys.stderr)
        return 2

    urdf = urdf_text(links, joints)
    errors = verify_urdf_text(urdf)
    if errors:
        for e in errors:
            print("CHECK FAILED (URDF): " + e, file=sys.stderr)
        return 2
    print("  self-checks: mass, inertias (positive, triangle inequality), limits, flat coplanar"
          " soles, CoM over the feet, URDF re-read: OK")
    files = {
        URDF_REL: urdf,
        SURFACES_REL: surfaces_text(),
        ROBOT_YAML_REL: robot_yaml_text(joints, q_half, base_half),
    }
    stale = []
    for rel, text in files.items():
        path = os.path.join(args.out, rel)
        old = None
        if os.path.exists(path):
            with open(path, "r", encoding="utf-8", newline="") as f:
                old = f.read()
        if old == text:
            continue
        if args.check:
            stale.append(path)
            continue
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        print("  wrote " + os.path.relpath(path))
    if stale:
        for p in stale:
            print("STALE: %s (run models/tools/make_humanoid.py)" % p, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
