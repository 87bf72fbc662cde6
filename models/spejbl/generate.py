#!/usr/bin/env python3
"""Generates models/spejbl/spejbl.urdf and models/spejbl/meshes/*.stl.

Every number is defined once, below, with its source; models/spejbl/README.md
tables them.  The generated files are committed; re-run this script after a
change (`python3 models/spejbl/generate.py`) and commit its output too.

Frames (REP 103): x forward, y left, z up; all joint frames are parallel to
base_link at the zero posture (legs straight, feet flat, toes forward).
Inertia tensors are computed from the same boxes and cylinders that the meshes
draw (solid, uniform density), about each link's centre of mass.
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# --- Kinematics (paper Table 1; assumptions marked) -------------------------
SHIN_M = 0.12          # d3 = d11, Table 1 / Table 2 "Shin 0.12 m"
THIGH_M = 0.12         # d4 = d10, Table 2 "Thigh 0.12 m"
ANKLE_HEIGHT_M = 0.042 # d1, Table 2 "Ankle joints 0.042 m": ankle axes above the sole
HIP_WIDTH_M = 0.13     # d7, ASSUMPTION: hip-yaw axes 0.13 m apart, 2 cm gap between 0.11 m soles
R4_M = 0.0             # r4 = r10, ASSUMPTION: thigh in the hip's sagittal plane
SOLE_LENGTH_M = 0.18   # L_p, Table 2 "Foot 0.18 x 0.11"
SOLE_WIDTH_M = 0.11    # l_p, Table 2
TOE_TO_ANKLE_M = 0.09  # -r1, ASSUMPTION: ankle above the sole centre (big feet for static walking)
SOLE_THICKNESS_M = 0.012  # ASSUMPTION: foot plate thickness (sets the foot inertia only)

# --- Masses (paper Table 2, hip row read per side; see README) ---------------
M_TORSO = 0.39
M_HIP_PER_SIDE = 0.26  # split evenly between the yaw bracket and the roll/pitch block
M_THIGH = 0.12
M_SHIN = 0.05
M_ANKLE = 0.13
M_FOOT = 0.30

# --- Limits (ASSUMPTIONS: hobby-servo class actuators, see README) -----------
VEL_LIMIT = 5.24       # rad/s: 0.20 s / 60 deg no-load speed
EFFORT_LIMIT = 2.5     # N m: 25 kg cm class servo
RANGES = {             # rad
    "hip_yaw": (-0.785, 0.785),
    "hip_roll": (-0.524, 0.524),
    "hip_pitch": (-1.571, 1.571),
    "knee": (0.0, 2.094),
    "ankle_pitch": (-0.785, 0.785),
    "ankle_roll": (-0.524, 0.524),
}


def box_inertia(m, sx, sy, sz):
    return (m * (sy * sy + sz * sz) / 12.0, m * (sx * sx + sz * sz) / 12.0,
            m * (sx * sx + sy * sy) / 12.0)


def cylinder_z_inertia(m, r, length):
    t = m * (3.0 * r * r + length * length) / 12.0
    return (t, t, 0.5 * m * r * r)


# --- Meshes ------------------------------------------------------------------
def box_triangles(c, s):
    cx, cy, cz = c
    hx, hy, hz = (s[0] / 2, s[1] / 2, s[2] / 2)
    v = [(cx + sx * hx, cy + sy * hy, cz + sz * hz)
         for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    # vertex index = 4*(sx>0) + 2*(sy>0) + (sz>0); faces wound outward
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = []
    for a, b, cc, d in quads:
        tris.append((v[a], v[b], v[cc]))
        tris.append((v[a], v[cc], v[d]))
    return tris


def cylinder_z_triangles(c, r, length, n=24):
    cx, cy, cz = c
    z0, z1 = cz - length / 2, cz + length / 2
    ring = [(cx + r * math.cos(2 * math.pi * i / n), cy + r * math.sin(2 * math.pi * i / n))
            for i in range(n)]
    tris = []
    for i in range(n):
        (x0, y0), (x1, y1) = ring[i], ring[(i + 1) % n]
        tris.append(((x0, y0, z0), (x1, y1, z0), (x1, y1, z1)))
        tris.append(((x0, y0, z0), (x1, y1, z1), (x0, y0, z1)))
        tris.append(((cx, cy, z1), (x0, y0, z1), (x1, y1, z1)))
        tris.append(((cx, cy, z0), (x1, y1, z0), (x0, y0, z0)))
    return tris


def write_stl(path, name, tris):
    with open(path, "wb") as f:
        f.write(name.encode().ljust(80, b" ")[:80])
        f.write(struct.pack("<I", len(tris)))
        for a, b, c in tris:
            u = [b[i] - a[i] for i in range(3)]
            w = [c[i] - a[i] for i in range(3)]
            nrm = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
            ln = math.sqrt(sum(x * x for x in nrm)) or 1.0
            f.write(struct.pack("<3f", *(x / ln for x in nrm)))
            for p in (a, b, c):
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")


# --- Links -------------------------------------------------------------------
# name: (mass, com, shape, colour); shape = ("box", size) or ("cyl", r, length)
FOOT_COM = (TOE_TO_ANKLE_M - SOLE_LENGTH_M / 2, 0.0, -ANKLE_HEIGHT_M + SOLE_THICKNESS_M / 2)
LINKS_PER_SIDE = {
    "hip_yaw_link": (M_HIP_PER_SIDE / 2, (0.0, 0.0, 0.015), ("box", (0.04, 0.04, 0.03)), "servo"),
    "hip_roll_link": (M_HIP_PER_SIDE / 2, (0.0, 0.0, 0.0), ("box", (0.04, 0.05, 0.04)), "servo"),
    "thigh": (M_THIGH, (0.0, 0.0, -THIGH_M / 2), ("cyl", 0.015, THIGH_M), "frame"),
    "shin": (M_SHIN, (0.0, 0.0, -SHIN_M / 2), ("cyl", 0.010, SHIN_M), "frame"),
    "ankle_link": (M_ANKLE, (0.0, 0.0, 0.0), ("box", (0.04, 0.04, 0.03)), "servo"),
    "foot": (M_FOOT, FOOT_COM, ("box", (SOLE_LENGTH_M, SOLE_WIDTH_M, SOLE_THICKNESS_M)), "foot"),
}
TORSO = (M_TORSO, (0.0, 0.0, 0.07), ("box", (0.06, HIP_WIDTH_M, 0.14)), "torso")
COLOURS = {"servo": "0.15 0.15 0.17 1", "frame": "0.75 0.76 0.78 1",
           "foot": "0.85 0.45 0.10 1", "torso": "0.20 0.40 0.75 1"}

# (joint, parent suffix, child suffix, origin, axis) in chain order from the pelvis
JOINTS_PER_SIDE = [
    ("hip_yaw", None, "hip_yaw_link", "hip", (0, 0, 1)),
    ("hip_roll", "hip_yaw_link", "hip_roll_link", (0.0, 0.0, 0.0), (1, 0, 0)),
    ("hip_pitch", "hip_roll_link", "thigh", (0.0, 0.0, 0.0), (0, 1, 0)),
    ("knee", "thigh", "shin", (0.0, R4_M, -THIGH_M), (0, 1, 0)),
    ("ankle_pitch", "shin", "ankle_link", (0.0, 0.0, -SHIN_M), (0, 1, 0)),
    ("ankle_roll", "ankle_link", "foot", (0.0, 0.0, 0.0), (1, 0, 0)),
]


def fmt(v):
    return " ".join(f"{x + 0.0:.9g}" for x in v)  # + 0.0 turns -0.0 into 0


def inertial_xml(mass, com, shape):
    if shape[0] == "box":
        ixx, iyy, izz = box_inertia(mass, *shape[1])
    else:
        ixx, iyy, izz = cylinder_z_inertia(mass, shape[1], shape[2])
    return (f'    <inertial>\n      <origin xyz="{fmt(com)}" rpy="0 0 0"/>\n'
            f'      <mass value="{mass:.9g}"/>\n'
            f'      <inertia ixx="{ixx:.9g}" ixy="0" ixz="0" iyy="{iyy:.9g}" iyz="0" izz="{izz:.9g}"/>\n'
            f'    </inertial>\n')


def link_xml(name, mass, com, shape, colour, mesh_dir):
    if shape[0] == "box":
        tris = box_triangles(com, shape[1])
        collision = f'<box size="{fmt(shape[1])}"/>'
    else:
        tris = cylinder_z_triangles(com, shape[1], shape[2])
        collision = f'<cylinder radius="{shape[1]:.9g}" length="{shape[2]:.9g}"/>'
    write_stl(os.path.join(mesh_dir, f"{name}.stl"), f"GaitStudio SPEJBL {name}", tris)
    return (f'  <link name="{name}">\n' + inertial_xml(mass, com, shape) +
            f'    <visual>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n'
            f'      <geometry><mesh filename="meshes/{name}.stl"/></geometry>\n'
            f'      <material name="{colour}"/>\n    </visual>\n'
            f'    <collision>\n      <origin xyz="{fmt(com)}" rpy="0 0 0"/>\n'
            f'      <geometry>{collision}</geometry>\n    </collision>\n  </link>\n')


def joint_xml(name, jtype, parent, child, origin, axis=None, limits=None):
    s = (f'  <joint name="{name}" type="{jtype}">\n    <parent link="{parent}"/>\n'
         f'    <child link="{child}"/>\n    <origin xyz="{fmt(origin)}" rpy="0 0 0"/>\n')
    if axis is not None:
        s += f'    <axis xyz="{fmt(axis)}"/>\n'
    if limits is not None:
        lo, hi = limits
        s += (f'    <limit lower="{lo:.9g}" upper="{hi:.9g}" velocity="{VEL_LIMIT:.9g}" '
              f'effort="{EFFORT_LIMIT:.9g}"/>\n')
    return s + "  </joint>\n"


def main():
    mesh_dir = os.path.join(HERE, "meshes")
    os.makedirs(mesh_dir, exist_ok=True)
    out = ['<?xml version="1.0"?>\n',
           "<!-- Generated by models/spejbl/generate.py; edit that script, not this file. -->\n",
           "<!-- SPEJBL biped (Tlalolini, Aoustin, Chevallereau 2008, Tables 1-2); sources of every\n"
           "     value and every assumption: models/spejbl/README.md. REP 103 axes. -->\n",
           '<robot name="spejbl">\n']
    for cname, rgba in COLOURS.items():
        out.append(f'  <material name="{cname}"><color rgba="{rgba}"/></material>\n')
    out.append('  <link name="base_link"/>\n')
    out.append(link_xml("torso", *TORSO, mesh_dir))
    out.append(joint_xml("torso_joint", "fixed", "base_link", "torso", (0, 0, 0)))
    for prefix, side in (("r_", -1.0), ("l_", 1.0)):
        for suffix, (mass, com, shape, colour) in LINKS_PER_SIDE.items():
            out.append(link_xml(prefix + suffix, mass, com, shape, colour, mesh_dir))
        for jname, parent, child, origin, axis in JOINTS_PER_SIDE:
            if origin == "hip":
                origin = (0.0, side * HIP_WIDTH_M / 2, 0.0)
            else:
                origin = (origin[0], side * origin[1], origin[2])
            out.append(joint_xml(prefix + jname, "revolute",
                                 "base_link" if parent is None else prefix + parent,
                                 prefix + child, origin, axis, RANGES[jname]))
        out.append(f'  <link name="{prefix}sole"/>\n')
        out.append(joint_xml(prefix + "sole_joint", "fixed", prefix + "foot", prefix + "sole",
                             (TOE_TO_ANKLE_M, 0.0, -ANKLE_HEIGHT_M)))
    out.append("</robot>\n")
    with open(os.path.join(HERE, "spejbl.urdf"), "w") as f:
        f.write("".join(out))
    total = M_TORSO + 2 * (M_HIP_PER_SIDE + M_THIGH + M_SHIN + M_ANKLE + M_FOOT)
    print(f"wrote spejbl.urdf and {len(os.listdir(mesh_dir))} meshes; total mass {total:.3f} kg")


if __name__ == "__main__":
    main()
