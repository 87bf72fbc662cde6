#!/usr/bin/env python3
"""Generates the test humanoids in models/humanoids/<name>_description/{urdf,meshes}/.

Three robots with the traits of real vendor URDFs (see models/humanoids/README.md):

  atlas10     ~10 kg. Root `world` + `floating_base` joint; waist, head, 4-joint arms; fixed
              sensor frames; hips pitch-roll-yaw; box feet; millimetre STL meshes via package://.
  valkyrie35  ~35 kg. Root `base` with mass; camelCase names; 7-joint arms with a prismatic
              and a mimic finger and a continuous wrist camera; hips roll-yaw-pitch with
              oblique roll and yaw axes (rotated joint frames); four-sphere feet; OBJ and
              COLLADA meshes.
  cad10       atlas10 "exported from CAD": small products of inertia everywhere, right-side
              mass, COM and inertia about 0.3 % off the mirror of the left; STL collision feet.

Style of models/spejbl/generate.py: every number is defined once, below, with a comment;
inertias come from the same solid boxes and cylinders that the meshes draw (uniform density,
about the link's COM, in the link frame).  Frames follow REP 103 (x forward, y left, z up);
the zero posture has straight legs, flat level feet, toes forward.  Left is y > 0.

The right side of every robot is written as the exact numeric mirror (y -> -y) of the left,
so the mirror symmetry is exact in the printed numbers (cad10 then perturbs it on purpose).
Floats are printed with repr() (shortest round-trip form), so nothing is lost in the file.

Re-run:  python3 models/humanoids/generate.py   (then python3 models/humanoids/check.py)
"""
import math
import os
import shutil
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# =============================================================================================
# Small 3x3 maths (no numpy)
# =============================================================================================
IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def matmul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def transpose(a):
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))


def matvec(a, v):
    return tuple(sum(a[i][k] * v[k] for k in range(3)) for i in range(3))


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return ((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c))


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return ((c, 0.0, s), (0.0, 1.0, 0.0), (-s, 0.0, c))


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))


def rpy_matrix(rpy):
    """URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return matmul(rot_z(rpy[2]), matmul(rot_y(rpy[1]), rot_x(rpy[0])))


def matrix_rpy(r):
    pitch = math.atan2(-r[2][0], math.hypot(r[0][0], r[1][0]))
    return (math.atan2(r[2][1], r[2][2]), pitch, math.atan2(r[1][0], r[0][0]))


def mirror_vec(v):
    return (v[0], -v[1], v[2])


def mirror_rpy(rpy):
    # M Rz(y) Ry(p) Rx(r) M = Rz(-y) Ry(p) Rx(-r) for M = diag(1, -1, 1)
    return (-rpy[0], rpy[1], -rpy[2])


def mirror_tensor(t):
    # M I M: the products with exactly one y index (ixy, iyz) change sign
    s = (1.0, -1.0, 1.0)
    return tuple(tuple(t[i][j] * s[i] * s[j] for j in range(3)) for i in range(3))


# =============================================================================================
# Solid shapes: mass properties, triangles, collision primitives
# =============================================================================================
# A part is a uniform solid box or cylinder, given in the link's *design frame*: parallel to the
# robot's root frame at the zero posture, origin at the link frame's origin.  `frame` is the
# link frame's orientation in that design frame (identity except for the oblique hip links).
CYLINDER_SEGMENTS = 16   # mesh facets around a cylinder: 4 * 16 = 64 triangles
AXIS_ROTATION = {"z": IDENTITY, "y": rot_x(-math.pi / 2), "x": rot_y(math.pi / 2)}  # z -> axis


def box(mass, centre, size):
    return {"kind": "box", "mass": mass, "centre": centre, "size": size}


def cyl(mass, centre, radius, length, axis="z"):
    return {"kind": "cyl", "mass": mass, "centre": centre, "radius": radius, "length": length,
            "axis": axis}


def part_inertia(p):
    """Inertia about the part's own centre, in the design frame (diagonal)."""
    m = p["mass"]
    if p["kind"] == "box":
        sx, sy, sz = p["size"]
        d = (m * (sy * sy + sz * sz) / 12.0, m * (sx * sx + sz * sz) / 12.0,
             m * (sx * sx + sy * sy) / 12.0)
    else:
        r, ln = p["radius"], p["length"]
        t, a = m * (3.0 * r * r + ln * ln) / 12.0, 0.5 * m * r * r
        d = {"x": (a, t, t), "y": (t, a, t), "z": (t, t, a)}[p["axis"]]
    return tuple(tuple(d[i] if i == j else 0.0 for j in range(3)) for i in range(3))


def inertial_of(parts, frame=IDENTITY):
    """(mass, COM, inertia about the COM), the last two in the link frame."""
    mass = sum(p["mass"] for p in parts)
    com = parts[0]["centre"] if len(parts) == 1 else tuple(
        sum(p["mass"] * p["centre"][i] for p in parts) / mass for i in range(3))
    inertia = [[0.0] * 3 for _ in range(3)]
    for p in parts:
        ip = part_inertia(p)
        d = [p["centre"][i] - com[i] for i in range(3)]
        dd = sum(x * x for x in d)
        for i in range(3):
            for j in range(3):  # parallel-axis theorem
                inertia[i][j] += ip[i][j] + p["mass"] * ((dd if i == j else 0.0) - d[i] * d[j])
    ft = transpose(frame)
    return mass, matvec(ft, com), matmul(ft, matmul(tuple(map(tuple, inertia)), frame))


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


def cylinder_triangles(p):
    r, ln, n = p["radius"], p["length"], CYLINDER_SEGMENTS
    rot = AXIS_ROTATION[p["axis"]]
    ring = [(r * math.cos(2 * math.pi * i / n), r * math.sin(2 * math.pi * i / n)) for i in range(n)]
    z0, z1 = -ln / 2, ln / 2
    local = []
    for i in range(n):
        (x0, y0), (x1, y1) = ring[i], ring[(i + 1) % n]
        local.append(((x0, y0, z0), (x1, y1, z0), (x1, y1, z1)))
        local.append(((x0, y0, z0), (x1, y1, z1), (x0, y0, z1)))
        local.append(((0.0, 0.0, z1), (x0, y0, z1), (x1, y1, z1)))
        local.append(((0.0, 0.0, z0), (x1, y1, z0), (x0, y0, z0)))
    c = p["centre"]
    return [tuple(tuple(a + b for a, b in zip(matvec(rot, v), c)) for v in t) for t in local]


def triangles_of(parts, frame=IDENTITY):
    ft = transpose(frame)
    tris = []
    for p in parts:
        tt = box_triangles(p["centre"], p["size"]) if p["kind"] == "box" else cylinder_triangles(p)
        tris += [tuple(matvec(ft, v) for v in t) for t in tt]
    return tris


def collisions_of(parts, frame=IDENTITY):
    """One URDF primitive per part, placed and turned into the link frame."""
    ft = transpose(frame)
    out = []
    for p in parts:
        rot = IDENTITY if p["kind"] == "box" else AXIS_ROTATION[p["axis"]]
        c = {"xyz": matvec(ft, p["centre"]), "rpy": matrix_rpy(matmul(ft, rot))}
        if p["kind"] == "box":
            c.update(kind="box", size=p["size"])
        else:
            c.update(kind="cylinder", radius=p["radius"], length=p["length"])
        out.append(c)
    return out


# =============================================================================================
# Mesh writers (all tiny: a box is 12 triangles, a cylinder 64)
# =============================================================================================
def write_stl(path, header, tris, unit):
    """Binary STL; `unit` multiplies the metre coordinates (1000 for millimetre files)."""
    with open(path, "wb") as f:
        f.write(header.encode().ljust(80, b" ")[:80])
        f.write(struct.pack("<I", len(tris)))
        for a, b, c in tris:
            u = [b[i] - a[i] for i in range(3)]
            w = [c[i] - a[i] for i in range(3)]
            nrm = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
            ln = math.sqrt(sum(x * x for x in nrm)) or 1.0
            f.write(struct.pack("<3f", *(x / ln for x in nrm)))
            for p in (a, b, c):
                f.write(struct.pack("<3f", *(x * unit for x in p)))
            f.write(b"\0\0")


def indexed(tris):
    verts, index, faces = [], {}, []
    for t in tris:
        face = []
        for v in t:
            if v not in index:
                index[v] = len(verts)
                verts.append(v)
            face.append(index[v])
        faces.append(face)
    return verts, faces


def write_obj(path, header, tris):
    verts, faces = indexed(tris)
    lines = [f"# {header}", "# Wavefront OBJ, metres, link frame (z up)", f"o {os.path.basename(path)[:-4]}"]
    lines += ["v " + fmt(v) for v in verts]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


DAE_UP_AXIS = "Z_UP"  # the link frame as it is, as most vendor files (Blender's default) write it.
# NOTE: assimp (5.2) turns Z_UP files to Y_UP through the root node's transform; rviz and MoveIt
# drop that rotation. "Y_UP" would make assimp leave the vertices alone.


def write_dae(path, header, tris):
    """Minimal COLLADA 1.4.1: one triangle mesh, metres, up axis DAE_UP_AXIS."""
    verts, faces = indexed(tris)
    name = os.path.basename(path)[:-4]
    pos = " ".join(fmt(v) for v in verts)
    idx = " ".join(str(i) for f in faces for i in f)
    with open(path, "w") as f:
        f.write(f'''<?xml version="1.0" encoding="utf-8"?>
<!-- {header} -->
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor><authoring_tool>GaitStudio models/humanoids/generate.py</authoring_tool></contributor>
    <created>2024-01-01T00:00:00Z</created>
    <modified>2024-01-01T00:00:00Z</modified>
    <unit name="meter" meter="1"/>
    <up_axis>{DAE_UP_AXIS}</up_axis>
  </asset>
  <library_geometries>
    <geometry id="{name}-mesh" name="{name}">
      <mesh>
        <source id="{name}-positions">
          <float_array id="{name}-positions-array" count="{3 * len(verts)}">{pos}</float_array>
          <technique_common>
            <accessor source="#{name}-positions-array" count="{len(verts)}" stride="3">
              <param name="X" type="float"/>
              <param name="Y" type="float"/>
              <param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="{name}-vertices">
          <input semantic="POSITION" source="#{name}-positions"/>
        </vertices>
        <triangles count="{len(faces)}">
          <input semantic="VERTEX" source="#{name}-vertices" offset="0"/>
          <p>{idx}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene" name="Scene">
      <node id="{name}" name="{name}" type="NODE">
        <instance_geometry url="#{name}-mesh"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene>
    <instance_visual_scene url="#Scene"/>
  </scene>
</COLLADA>
''')


def mirror_triangles(tris):
    # y -> -y, and reversed winding so the faces still point outward
    return [(mirror_vec(a), mirror_vec(c), mirror_vec(b)) for a, b, c in tris]


# =============================================================================================
# Robot records -> URDF
# =============================================================================================
def num(x):
    s = repr(float(x) + 0.0)  # + 0.0 turns -0.0 into 0
    return s[:-2] if s.endswith(".0") else s


def fmt(v):
    return " ".join(num(x) for x in v)


class Robot:
    """Links and joints as final numbers in their URDF frames, in file order."""

    def __init__(self, name, mesh_unit, colours):
        self.name, self.package = name, name + "_description"
        self.mesh_unit = mesh_unit       # 1000: millimetre meshes written with scale 0.001
        self.colours = colours
        self.links, self.joints = [], []

    def link(self, name, parts=None, colour=None, mesh="stl", frame=IDENTITY, collisions=None):
        """A link drawn and weighed by `parts`, or a massless frame when parts is None."""
        rec = {"name": name}
        if parts is not None:
            rec["mass"], rec["com"], rec["inertia"] = inertial_of(parts, frame)
            rec["tris"], rec["colour"], rec["mesh"] = triangles_of(parts, frame), colour, mesh
            rec["collisions"] = collisions_of(parts, frame) if collisions is None else collisions
        self.links.append(rec)
        return rec

    def joint(self, name, jtype, parent, child, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0), axis=None,
              limit=None, mimic=None):
        rec = {"name": name, "type": jtype, "parent": parent, "child": child, "xyz": xyz, "rpy": rpy,
               "axis": axis, "limit": limit, "mimic": mimic}
        self.joints.append(rec)
        return rec

    def mirror(self, left, right):
        """Appends the mirror image (y -> -y) of every record whose name starts with `left`."""
        ren = lambda s: right + s[len(left):] if s is not None and s.startswith(left) else s
        for rec in [r for r in self.links if r["name"].startswith(left)]:
            m = {"name": ren(rec["name"])}
            if "mass" in rec:
                m.update(mass=rec["mass"], com=mirror_vec(rec["com"]), inertia=mirror_tensor(rec["inertia"]),
                         tris=mirror_triangles(rec["tris"]), colour=rec["colour"], mesh=rec["mesh"])
                m["collisions"] = []
                for c in rec["collisions"]:
                    mc = dict(c, xyz=mirror_vec(c["xyz"]), rpy=mirror_rpy(c["rpy"]))
                    if c["kind"] == "mesh":
                        mc.update(file=ren(c["file"]), tris=mirror_triangles(c["tris"]))
                    m["collisions"].append(mc)
            self.links.append(m)
        for rec in [r for r in self.joints if r["name"].startswith(left)]:
            m = dict(rec, name=ren(rec["name"]), parent=ren(rec["parent"]), child=ren(rec["child"]),
                     xyz=mirror_vec(rec["xyz"]), rpy=mirror_rpy(rec["rpy"]),
                     mimic=None if rec["mimic"] is None else dict(rec["mimic"], joint=ren(rec["mimic"]["joint"])))
            a = rec["axis"]
            if rec["type"] == "prismatic":
                # a translation axis is a true vector: its mirror is M a, and the range stays
                m["axis"] = mirror_vec(a)
            elif a is not None:
                # A rotation axis is a pseudo-vector: the mirror of the left joint turns about
                # -M a (in the mirrored joint frame).  Vendors write the same axis numbers on
                # both sides; for an axis in the mirror plane (x, z: roll, yaw) that is the
                # opposite sense, so the range is mirrored: (lo, hi) -> (-hi, -lo).
                assert a[1] == 0.0 or (a[0] == 0.0 and a[2] == 0.0), a
                if a[1] == 0.0 and rec["limit"] is not None and rec["limit"].get("lower") is not None:
                    lim = rec["limit"]
                    m["limit"] = dict(lim, lower=-lim["upper"], upper=-lim["lower"])
            self.joints.append(m)

    def link_named(self, name):
        return next(r for r in self.links if r["name"] == name)

    def joint_named(self, name):
        return next(r for r in self.joints if r["name"] == name)

    # --- output ---------------------------------------------------------------------------
    def mesh_uri(self, file):
        return f"package://{self.package}/meshes/{file}"

    def write(self, comment):
        root = os.path.join(HERE, self.package)
        if os.path.isdir(root):
            shutil.rmtree(root)
        urdf_dir, mesh_dir = os.path.join(root, "urdf"), os.path.join(root, "meshes")
        os.makedirs(urdf_dir)
        os.makedirs(mesh_dir)
        out = ['<?xml version="1.0"?>\n',
               "<!-- Generated by models/humanoids/generate.py; edit that script, not this file. -->\n",
               f"<!-- {comment} -->\n", f'<robot name="{self.name}">\n']
        for cname, rgba in self.colours.items():
            out.append(f'  <material name="{cname}"><color rgba="{rgba}"/></material>\n')
        scale = "" if self.mesh_unit == 1 else f' scale="{fmt([1.0 / self.mesh_unit] * 3)}"'
        for rec in self.links:
            if "mass" not in rec:
                out.append(f'  <link name="{rec["name"]}"/>\n')
                continue
            i = rec["inertia"]
            file = f'{rec["name"]}.{rec["mesh"]}'
            header = f"GaitStudio test humanoid {self.name}: {rec['name']}"
            path = os.path.join(mesh_dir, file)
            if rec["mesh"] == "stl":
                write_stl(path, header, rec["tris"], self.mesh_unit)
            elif rec["mesh"] == "obj":
                write_obj(path, header, rec["tris"])
            else:
                write_dae(path, header, rec["tris"])
            out.append(
                f'  <link name="{rec["name"]}">\n'
                f'    <inertial>\n      <origin xyz="{fmt(rec["com"])}" rpy="0 0 0"/>\n'
                f'      <mass value="{num(rec["mass"])}"/>\n'
                f'      <inertia ixx="{num(i[0][0])}" ixy="{num(i[0][1])}" ixz="{num(i[0][2])}" '
                f'iyy="{num(i[1][1])}" iyz="{num(i[1][2])}" izz="{num(i[2][2])}"/>\n    </inertial>\n'
                f'    <visual>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n'
                f'      <geometry><mesh filename="{self.mesh_uri(file)}"{scale if rec["mesh"] == "stl" else ""}/></geometry>\n'
                f'      <material name="{rec["colour"]}"/>\n    </visual>\n')
            for c in rec["collisions"]:
                if c["kind"] == "box":
                    g = f'<box size="{fmt(c["size"])}"/>'
                elif c["kind"] == "cylinder":
                    g = f'<cylinder radius="{num(c["radius"])}" length="{num(c["length"])}"/>'
                elif c["kind"] == "sphere":
                    g = f'<sphere radius="{num(c["radius"])}"/>'
                else:  # a metre STL, no scale
                    write_stl(os.path.join(mesh_dir, c["file"]), header + " (collision)", c["tris"], 1)
                    g = f'<mesh filename="{self.mesh_uri(c["file"])}"/>'
                out.append(f'    <collision>\n      <origin xyz="{fmt(c["xyz"])}" rpy="{fmt(c["rpy"])}"/>\n'
                           f'      <geometry>{g}</geometry>\n    </collision>\n')
            out.append("  </link>\n")
        for j in self.joints:
            s = (f'  <joint name="{j["name"]}" type="{j["type"]}">\n    <parent link="{j["parent"]}"/>\n'
                 f'    <child link="{j["child"]}"/>\n    <origin xyz="{fmt(j["xyz"])}" rpy="{fmt(j["rpy"])}"/>\n')
            if j["axis"] is not None:
                s += f'    <axis xyz="{fmt(j["axis"])}"/>\n'
            if j["limit"] is not None:
                lim = j["limit"]
                rng = "" if lim.get("lower") is None else f'lower="{num(lim["lower"])}" upper="{num(lim["upper"])}" '
                s += f'    <limit {rng}velocity="{num(lim["velocity"])}" effort="{num(lim["effort"])}"/>\n'
            if j["mimic"] is not None:
                s += f'    <mimic joint="{j["mimic"]["joint"]}" multiplier="{num(j["mimic"]["multiplier"])}" offset="0"/>\n'
            out.append(s + "  </joint>\n")
        out.append("</robot>\n")
        path = os.path.join(urdf_dir, self.name + ".urdf")
        with open(path, "w") as f:
            f.write("".join(out))
        mass = sum(r.get("mass", 0.0) for r in self.links)
        ntri = sum(len(r["tris"]) for r in self.links if "tris" in r)
        print(f"wrote {os.path.relpath(path, HERE)} and {len(os.listdir(mesh_dir))} meshes "
              f"({ntri} visual triangles); total mass {mass:.3f} kg")


def rev(lower, upper, velocity, effort):
    return {"lower": lower, "upper": upper, "velocity": velocity, "effort": effort}


# =============================================================================================
# atlas10 (and cad10): ~10 kg, hips pitch-roll-yaw, box feet, millimetre STL meshes
# =============================================================================================
# --- Kinematics (m) ---
A_THIGH = 0.225            # hip centre -> knee axis
A_SHIN = 0.225             # knee axis -> ankle centre; leg length 0.45 m
A_ANKLE_HEIGHT = 0.0625    # ankle axes above the sole (exact in binary: the float32 STL sole lies at z = 0)
A_HIP_WIDTH = 0.11         # between the hip centres (0.03 m gap between the 0.08 m wide feet)
A_PELVIS_TO_HIP = 0.06     # hip centres below the pelvis frame
A_WAIST_Z = 0.07           # waist_yaw axis above the pelvis frame
A_SHOULDER_Y = 0.13        # shoulder centre from the torso mid-plane (torso half-width 0.10 + arm radius)
A_SHOULDER_Z = 0.20        # shoulder centre above the waist joint
A_UPPER_ARM = 0.12         # shoulder centre -> elbow axis
A_FOREARM = 0.10           # elbow axis -> wrist (the hand box hangs below it)
A_NECK = 0.05              # head_yaw -> head_pitch
A_IMU_Z = 0.10             # imu_link above the waist joint, inside the torso
A_PELVIS_HEIGHT = A_ANKLE_HEIGHT + A_SHIN + A_THIGH + A_PELVIS_TO_HIP  # floating_base z: soles at z = 0
# --- Shapes (m) ---
A_FOOT_SIZE = (0.20, 0.08, 0.03)   # sole box length x width x thickness; also the collision box
A_FOOT_AHEAD = 0.03                # foot box centre ahead of the ankle (0.13 to the toe, 0.07 to the heel)
A_PELVIS_SIZE = (0.10, 0.16, 0.10)
A_PELVIS_Z = -0.02                 # pelvis box centre below the pelvis frame
A_TORSO_SIZE = (0.12, 0.20, 0.24)  # stands on the waist joint
A_HEAD_SIZE = (0.10, 0.10, 0.10)   # centred above head_pitch
A_NECK_RADIUS = 0.02
A_THIGH_RADIUS = 0.035
A_SHIN_RADIUS = 0.03
A_HIP_PITCH_CYL = (0.03, 0.04)     # hip pitch actuator: radius, length along y
A_HIP_ROLL_BOX = (0.05, 0.04, 0.05)
A_ANKLE_BOX = (0.04, 0.04, 0.03)
A_SHOULDER_CYL = (0.025, 0.03)     # shoulder pitch actuator: radius, length along y
A_SHOULDER_BOX = (0.04, 0.04, 0.04)
A_UPPER_ARM_RADIUS = 0.022
A_FOREARM_RADIUS = 0.02
A_HAND_SIZE = (0.04, 0.03, 0.05)   # hangs below the forearm: the arm ends 0.27 m below the shoulder
# --- Masses (kg; ASSUMPTIONS, ~10 kg in all) ---
A_M = {"pelvis": 1.4, "torso": 2.8, "neck": 0.1, "head": 0.4,
       "shoulder_pitch_link": 0.08, "shoulder_roll_link": 0.08, "upper_arm": 0.22, "forearm": 0.13,
       "hand": 0.05, "hip_pitch_link": 0.12, "hip_roll_link": 0.12, "thigh": 0.85, "shin": 0.55,
       "ankle_link": 0.10, "foot": 0.35}
# --- Limits: rad, rad/s, N m (ASSUMPTIONS: ~10 kg class; ranges written for the left side) ---
A_LIMITS = {
    "waist_yaw": rev(-0.8, 0.8, 6.0, 20.0),
    "head_yaw": rev(-1.0, 1.0, 6.0, 3.0),
    "head_pitch": rev(-0.5, 0.8, 6.0, 3.0),          # +: nod down (axis +y)
    "shoulder_pitch": rev(-3.0, 1.0, 10.0, 8.0),     # -: arm forward/up (axis +y)
    "shoulder_roll": rev(-0.3, 2.0, 10.0, 8.0),      # left +: abduction (axis +x); right mirrored
    "shoulder_yaw": rev(-1.5, 1.5, 10.0, 5.0),
    "elbow": rev(-2.4, 0.0, 10.0, 6.0),              # -: flexion (forearm forward; axis +y)
    "hip_pitch": rev(-1.5, 1.5, 8.0, 35.0),          # -: flexion (thigh forward; axis +y)
    "hip_roll": rev(-0.5, 0.5, 8.0, 25.0),
    "hip_yaw": rev(-0.8, 0.8, 8.0, 15.0),
    "knee": rev(0.0, 2.2, 10.0, 40.0),               # axis +y (written 0 2 0): + is flexion, foot backwards
    "ankle_pitch": rev(-0.8, 0.8, 10.0, 20.0),
    "ankle_roll": rev(-0.5, 0.5, 10.0, 12.0),
}
A_COLOURS = {"dark": "0.15 0.15 0.17 1", "grey": "0.70 0.72 0.75 1", "blue": "0.20 0.40 0.75 1",
             "orange": "0.85 0.45 0.10 1"}
# --- cad10: the "CAD export" deviations (ASSUMPTIONS, chosen to be about 0.3 %) ---
CAD_AXES_SIDE = (0.03, -0.02, 0.025)  # rad (rpy): principal axes of every side link turned by ~2 deg
CAD_AXES_CENTRE = (0.0, 0.03, 0.0)    # rad: centre links turn about y only, so they stay self-mirrored
CAD_MASS_DELTA = 0.002                # right link mass x (1 + 0.002)
CAD_PRINCIPAL_DELTAS = (0.0005, 0.001, 0.0015)  # right principal moments x (1 + mass delta + these)
CAD_COM_DELTA = 0.003                 # right COM moved by 0.3 % of max(|COM|, link size) ...
CAD_COM_DIRECTION = (0.6, -0.48, 0.64)  # ... along this unit vector


def build_atlas(name, cad=False):
    r = Robot(name, mesh_unit=1000, colours=A_COLOURS)
    m = A_M
    r.link("world")
    r.link("pelvis", [box(m["pelvis"], (0.0, 0.0, A_PELVIS_Z), A_PELVIS_SIZE)], "dark")
    r.link("torso", [box(m["torso"], (0.0, 0.0, A_TORSO_SIZE[2] / 2), A_TORSO_SIZE)], "blue")
    r.link("imu_link")
    r.link("neck", [cyl(m["neck"], (0.0, 0.0, A_NECK / 2), A_NECK_RADIUS, A_NECK)], "dark")
    r.link("head", [box(m["head"], (0.0, 0.0, A_HEAD_SIZE[2] / 2), A_HEAD_SIZE)], "grey")
    r.link("camera_link")
    r.joint("floating_base", "floating", "world", "pelvis", (0.0, 0.0, A_PELVIS_HEIGHT))
    r.joint("waist_yaw", "revolute", "pelvis", "torso", (0.0, 0.0, A_WAIST_Z), axis=(0, 0, 1),
            limit=A_LIMITS["waist_yaw"])
    r.joint("imu_joint", "fixed", "torso", "imu_link", (0.0, 0.0, A_IMU_Z))
    r.joint("head_yaw", "revolute", "torso", "neck", (0.0, 0.0, A_TORSO_SIZE[2]), axis=(0, 0, 1),
            limit=A_LIMITS["head_yaw"])
    r.joint("head_pitch", "revolute", "neck", "head", (0.0, 0.0, A_NECK), axis=(0, 1, 0),
            limit=A_LIMITS["head_pitch"])
    r.joint("camera_joint", "fixed", "head", "camera_link", (A_HEAD_SIZE[0] / 2, 0.0, A_HEAD_SIZE[2] / 2))
    # left arm
    r.link("l_shoulder_pitch_link", [cyl(m["shoulder_pitch_link"], (0.0, 0.0, 0.0), *A_SHOULDER_CYL, axis="y")], "dark")
    r.link("l_shoulder_roll_link", [box(m["shoulder_roll_link"], (0.0, 0.0, 0.0), A_SHOULDER_BOX)], "dark")
    r.link("l_upper_arm", [cyl(m["upper_arm"], (0.0, 0.0, -A_UPPER_ARM / 2), A_UPPER_ARM_RADIUS, A_UPPER_ARM)], "grey")
    r.link("l_forearm", [cyl(m["forearm"], (0.0, 0.0, -A_FOREARM / 2), A_FOREARM_RADIUS, A_FOREARM),
                         box(m["hand"], (0.0, 0.0, -A_FOREARM - A_HAND_SIZE[2] / 2), A_HAND_SIZE)], "grey")
    r.joint("l_shoulder_pitch", "revolute", "torso", "l_shoulder_pitch_link", (0.0, A_SHOULDER_Y, A_SHOULDER_Z),
            axis=(0, 1, 0), limit=A_LIMITS["shoulder_pitch"])
    r.joint("l_shoulder_roll", "revolute", "l_shoulder_pitch_link", "l_shoulder_roll_link", axis=(1, 0, 0),
            limit=A_LIMITS["shoulder_roll"])
    r.joint("l_shoulder_yaw", "revolute", "l_shoulder_roll_link", "l_upper_arm", axis=(0, 0, 1),
            limit=A_LIMITS["shoulder_yaw"])
    r.joint("l_elbow", "revolute", "l_upper_arm", "l_forearm", (0.0, 0.0, -A_UPPER_ARM), axis=(0, 1, 0),
            limit=A_LIMITS["elbow"])
    # left leg
    foot_centre = (A_FOOT_AHEAD, 0.0, -A_ANKLE_HEIGHT + A_FOOT_SIZE[2] / 2)
    foot = box(m["foot"], foot_centre, A_FOOT_SIZE)
    r.link("l_hip_pitch_link", [cyl(m["hip_pitch_link"], (0.0, 0.0, 0.0), *A_HIP_PITCH_CYL, axis="y")], "dark")
    r.link("l_hip_roll_link", [box(m["hip_roll_link"], (0.0, 0.0, 0.0), A_HIP_ROLL_BOX)], "dark")
    r.link("l_thigh", [cyl(m["thigh"], (0.0, 0.0, -A_THIGH / 2), A_THIGH_RADIUS, A_THIGH)], "grey")
    r.link("l_shin", [cyl(m["shin"], (0.0, 0.0, -A_SHIN / 2), A_SHIN_RADIUS, A_SHIN)], "grey")
    r.link("l_shin_imu")
    r.link("l_ankle_link", [box(m["ankle_link"], (0.0, 0.0, 0.0), A_ANKLE_BOX)], "dark")
    if cad:  # the collision is the foot box as a metre STL (no scale), not a primitive
        coll = [{"kind": "mesh", "xyz": (0.0, 0.0, 0.0), "rpy": (0.0, 0.0, 0.0), "file": "l_foot_collision.stl",
                 "tris": box_triangles(foot_centre, A_FOOT_SIZE)}]
    else:
        coll = None  # the box primitive, bottom face on the ground
    r.link("l_foot", [foot], "orange", collisions=coll)
    r.joint("l_hip_pitch", "revolute", "pelvis", "l_hip_pitch_link", (0.0, A_HIP_WIDTH / 2, -A_PELVIS_TO_HIP),
            axis=(0, 1, 0), limit=A_LIMITS["hip_pitch"])
    r.joint("l_hip_roll", "revolute", "l_hip_pitch_link", "l_hip_roll_link", axis=(1, 0, 0),
            limit=A_LIMITS["hip_roll"])
    r.joint("l_hip_yaw", "revolute", "l_hip_roll_link", "l_thigh", axis=(0, 0, 1), limit=A_LIMITS["hip_yaw"])
    r.joint("l_knee", "revolute", "l_thigh", "l_shin", (0.0, 0.0, -A_THIGH), axis=(0, 2, 0),  # non-unit axis
            limit=A_LIMITS["knee"])
    r.joint("l_shin_imu_joint", "fixed", "l_shin", "l_shin_imu", (A_SHIN_RADIUS, 0.0, -A_SHIN / 2))
    r.joint("l_ankle_pitch", "revolute", "l_shin", "l_ankle_link", (0.0, 0.0, -A_SHIN), axis=(0, 1, 0),
            limit=A_LIMITS["ankle_pitch"])
    r.joint("l_ankle_roll", "revolute", "l_ankle_link", "l_foot", axis=(1, 0, 0), limit=A_LIMITS["ankle_roll"])
    # the right side: the exact mirror, except the shin IMU (left shin only)
    r.mirror("l_", "r_")
    r.links.remove(r.link_named("r_shin_imu"))
    r.joints.remove(r.joint_named("r_shin_imu_joint"))
    if cad:
        cad_perturb(r)
    return r


def link_size(rec):
    """max(|COM|, half the largest extent of the drawn shapes): the scale of a COM offset."""
    ext = max(max(v[i] for t in rec["tris"] for v in t) - min(v[i] for t in rec["tris"] for v in t)
              for i in range(3))
    return max(math.sqrt(sum(c * c for c in rec["com"])), ext / 2)


def cad_perturb(r):
    """Products of inertia everywhere; the right side ~0.3 % off the mirror of the left."""
    for rec in r.links:
        if "mass" not in rec:
            continue
        side = rec["name"][:2] in ("l_", "r_")
        q = rpy_matrix(CAD_AXES_SIDE if side else CAD_AXES_CENTRE)
        if rec["name"].startswith("r_"):
            q = matmul(((1, 0, 0), (0, -1, 0), (0, 0, 1)), matmul(q, ((1, 0, 0), (0, -1, 0), (0, 0, 1))))
        # the nominal inertias are diagonal in the link frame: turn the principal axes by q
        principal = [rec["inertia"][i][i] for i in range(3)]
        if rec["name"].startswith("r_"):
            mass_f = 1.0 + CAD_MASS_DELTA
            principal = [p * (mass_f + d) for p, d in zip(principal, CAD_PRINCIPAL_DELTAS)]
            size = link_size(rec)
            rec["com"] = tuple(c + CAD_COM_DELTA * size * u for c, u in zip(rec["com"], CAD_COM_DIRECTION))
            rec["mass"] *= mass_f
        d = tuple(tuple(principal[i] if i == j else 0.0 for j in range(3)) for i in range(3))
        rec["inertia"] = matmul(q, matmul(d, transpose(q)))


# =============================================================================================
# valkyrie35: ~35 kg, root `base` with mass, oblique hip roll/yaw, sphere feet, OBJ + COLLADA
# =============================================================================================
# --- Kinematics (m, rad) ---
V_THIGH = 0.375           # hip centre -> knee axis
V_SHIN = 0.375            # knee axis -> ankle centre; leg length 0.75 m
V_ANKLE_HEIGHT = 0.09     # ankle axes above the ground
V_HIP_WIDTH = 0.18        # between the hip centres (0.04 m gap between the 0.14 m wide feet)
V_BASE_TO_HIP = 0.10      # hip centres below the base frame (ground at z = -0.94 in `base`)
V_HIP_TILT = math.pi / 4  # the hip roll and hip yaw axes are 45 deg from the vertical:
#   leftHipRoll  turns about Ry(45 deg) z = ( 0.707, 0,      0.707) (forward-up; the same on both legs)
#   leftHipYaw   turns about Rx(-45 deg) z = (0,     0.707,  0.707) (up-outward; the right leg mirrored)
#   leftHipPitch turns about y; the three hip axes intersect at the hip centre, det = -0.5
V_ROLL_FRAME = rot_y(V_HIP_TILT)    # leftHipRollLink's frame in `base` at the zero posture
V_YAW_FRAME = rot_x(-V_HIP_TILT)    # leftHipYawLink's frame in `base` at the zero posture
V_WAIST_Z = 0.08          # torso_pitch axis above the base frame
V_SHOULDER_Y = 0.215      # shoulder centre from the mid-plane (chest half-width 0.17 + arm radius)
V_SHOULDER_Z = 0.32       # shoulder centre above the torso_pitch axis
V_UPPER_ARM = 0.26        # shoulder centre -> elbow axis
V_FOREARM = 0.22          # elbow axis -> wrist yaw
V_WRIST_PITCH = 0.03      # wrist yaw -> wrist pitch (wrist roll on the same point)
V_FINGER_Y = 0.02         # finger joints either side of the palm mid-plane ...
V_FINGER_Z = 0.09         # ... below the wrist centre
V_FINGER_TRAVEL = 0.015   # prismatic stroke of each finger (closing)
V_CAMERA_AT = (0.035, 0.0, -0.15)  # wrist camera mount on the forearm's front face
V_NECK = 0.07             # neckYaw -> neckPitch
V_CHEST_TOP = 0.40        # neckYaw above the torso_pitch axis
# --- Shapes (m) ---
V_SOLE = (0.25, 0.14)     # contact rectangle (length, width): the sphere centres
V_SPHERE_RADIUS = 0.015   # contact spheres; their lowest points touch the ground
V_FOOT_AHEAD = 0.04       # sole centre ahead of the ankle
V_FOOT_PLATE = 0.035      # foot plate thickness, from the sphere centres up
V_BASE_SIZE = (0.20, 0.28, 0.16)
V_BASE_Z = -0.04          # base box centre below the base frame
V_CHEST_SIZE = (0.24, 0.34, 0.36)
V_CHEST_Z = 0.20          # chest box centre above torso_pitch
V_HEAD_SIZE = (0.18, 0.16, 0.20)
V_NECK_RADIUS = 0.03
V_HIP_ROLL_BOX = (0.12, 0.08, 0.08)  # around the hip centre, 0.02 above it
V_HIP_YAW_CYL = (0.05, 0.10)         # radius, length (vertical), 0.03 below the hip centre
V_THIGH_RADIUS = 0.06
V_SHIN_RADIUS = 0.05
V_ANKLE_BOX = (0.06, 0.06, 0.05)
V_SHOULDER_CYL = (0.045, 0.06)       # along y
V_SHOULDER_BOX = (0.08, 0.08, 0.08)
V_UPPER_ARM_RADIUS = 0.04
V_FOREARM_RADIUS = 0.035
V_WRIST_CYL = (0.03, 0.03)           # wrist yaw housing, along z
V_WRIST_BOX = (0.04, 0.04, 0.04)
V_PALM = (0.06, 0.05, 0.08)          # centred 0.05 below the wrist centre
V_PALM_Z = 0.05
V_FINGER = (0.02, 0.01, 0.05)
V_CAMERA_CYL = (0.015, 0.03)         # along x (the lens axis, which the right camera spins about)
# --- Masses (kg; ASSUMPTIONS, ~35 kg in all) ---
V_M = {"base": 5.0, "chest": 8.0, "neck": 0.3, "head": 1.5,
       "ShoulderPitchLink": 0.4, "ShoulderRollLink": 0.4, "UpperArm": 1.1, "Forearm": 0.9,
       "WristYawLink": 0.15, "WristPitchLink": 0.15, "Palm": 0.3, "Finger": 0.04, "WristCamera": 0.05,
       "HipRollLink": 0.5, "HipYawLink": 0.5, "Thigh": 2.8, "Shin": 1.6, "AnkleLink": 0.3, "Foot": 0.9}
# --- Limits: rad or m, rad/s or m/s, N m or N (ASSUMPTIONS: ~35 kg class; left-side ranges) ---
V_LIMITS = {
    "torso_pitch": rev(-0.2, 0.6, 5.0, 120.0),     # +: lean forward (axis +y)
    "neckYaw": rev(-1.0, 1.0, 5.0, 10.0),
    "neckPitch": rev(-0.5, 0.8, 5.0, 10.0),
    "ShoulderPitch": rev(-2.8, 1.5, 7.0, 60.0),    # -: arm forward/up
    "ShoulderRoll": rev(-0.3, 1.5, 7.0, 60.0),     # left +: abduction; right mirrored
    "ShoulderYaw": rev(-2.0, 2.0, 7.0, 40.0),
    "ElbowPitch": rev(-2.2, 0.0, 7.0, 50.0),       # -: flexion (forearm forward; axis +y)
    "WristYaw": rev(-2.0, 2.0, 10.0, 15.0),
    "WristPitch": rev(-0.6, 0.6, 10.0, 15.0),
    "WristRoll": rev(-0.6, 0.6, 10.0, 15.0),
    "GripperFinger": rev(0.0, V_FINGER_TRAVEL, 0.1, 40.0),    # m, m/s, N: + closes
    "GripperFingerMimic": rev(-V_FINGER_TRAVEL, 0.0, 0.1, 40.0),
    "WristCameraSpin": {"velocity": 6.0, "effort": 1.0},     # continuous: no range
    "HipRoll": rev(-0.5, 0.5, 7.0, 120.0),
    "HipYaw": rev(-0.8, 0.8, 6.0, 80.0),
    "HipPitch": rev(-1.5, 1.5, 7.0, 150.0),        # -: flexion (thigh forward; axis +y)
    "KneePitch": rev(0.0, 2.2, 9.0, 150.0),        # axis +y: + is flexion, foot backwards
    "AnklePitch": rev(-0.8, 0.8, 9.0, 100.0),
    "AnkleRoll": rev(-0.5, 0.5, 9.0, 60.0),
}
V_COLOURS = {"dark": "0.15 0.15 0.17 1", "white": "0.92 0.92 0.90 1", "red": "0.70 0.15 0.12 1",
             "gold": "0.80 0.65 0.20 1"}
V_OBJ_LINKS = ("chest", "head", "UpperArm", "Forearm", "Palm", "Thigh", "Foot")  # the rest are .dae


def build_valkyrie(name):
    r = Robot(name, mesh_unit=1, colours=V_COLOURS)
    m = V_M
    fmtof = lambda link: "obj" if any(link.endswith(s) for s in V_OBJ_LINKS) else "dae"
    L = lambda link, parts, colour, **kw: r.link(link, parts, colour, mesh=fmtof(link), **kw)
    L("base", [box(m["base"], (0.0, 0.0, V_BASE_Z), V_BASE_SIZE)], "dark")
    L("chest", [box(m["chest"], (0.0, 0.0, V_CHEST_Z), V_CHEST_SIZE)], "white")
    L("neck", [cyl(m["neck"], (0.0, 0.0, V_NECK / 2), V_NECK_RADIUS, V_NECK)], "dark")
    L("head", [box(m["head"], (0.0, 0.0, V_HEAD_SIZE[2] / 2), V_HEAD_SIZE)], "white")
    r.joint("torso_pitch", "revolute", "base", "chest", (0.0, 0.0, V_WAIST_Z), axis=(0, 1, 0),
            limit=V_LIMITS["torso_pitch"])
    r.joint("neckYaw", "revolute", "chest", "neck", (0.0, 0.0, V_CHEST_TOP), axis=(0, 0, 1),
            limit=V_LIMITS["neckYaw"])
    r.joint("neckPitch", "revolute", "neck", "head", (0.0, 0.0, V_NECK), axis=(0, 1, 0),
            limit=V_LIMITS["neckPitch"])
    # left arm
    L("leftShoulderPitchLink", [cyl(m["ShoulderPitchLink"], (0.0, 0.0, 0.0), *V_SHOULDER_CYL, axis="y")], "dark")
    L("leftShoulderRollLink", [box(m["ShoulderRollLink"], (0.0, 0.0, 0.0), V_SHOULDER_BOX)], "dark")
    L("leftUpperArm", [cyl(m["UpperArm"], (0.0, 0.0, -V_UPPER_ARM / 2), V_UPPER_ARM_RADIUS, V_UPPER_ARM)], "white")
    L("leftForearm", [cyl(m["Forearm"], (0.0, 0.0, -V_FOREARM / 2), V_FOREARM_RADIUS, V_FOREARM)], "white")
    L("leftWristCamera", [cyl(m["WristCamera"], (V_CAMERA_CYL[1] / 2, 0.0, 0.0), *V_CAMERA_CYL, axis="x")], "dark")
    L("leftWristYawLink", [cyl(m["WristYawLink"], (0.0, 0.0, -V_WRIST_CYL[1] / 2), *V_WRIST_CYL)], "dark")
    L("leftWristPitchLink", [box(m["WristPitchLink"], (0.0, 0.0, 0.0), V_WRIST_BOX)], "dark")
    L("leftPalm", [box(m["Palm"], (0.0, 0.0, -V_PALM_Z), V_PALM)], "red")
    L("leftFingerA", [box(m["Finger"], (0.0, 0.0, -V_FINGER[2] / 2), V_FINGER)], "dark")
    L("leftFingerB", [box(m["Finger"], (0.0, 0.0, -V_FINGER[2] / 2), V_FINGER)], "dark")
    lim = lambda k: V_LIMITS[k]
    r.joint("leftShoulderPitch", "revolute", "chest", "leftShoulderPitchLink", (0.0, V_SHOULDER_Y, V_SHOULDER_Z),
            axis=(0, 1, 0), limit=lim("ShoulderPitch"))
    r.joint("leftShoulderRoll", "revolute", "leftShoulderPitchLink", "leftShoulderRollLink", axis=(1, 0, 0),
            limit=lim("ShoulderRoll"))
    r.joint("leftShoulderYaw", "revolute", "leftShoulderRollLink", "leftUpperArm", axis=(0, 0, 1),
            limit=lim("ShoulderYaw"))
    r.joint("leftElbowPitch", "revolute", "leftUpperArm", "leftForearm", (0.0, 0.0, -V_UPPER_ARM),
            axis=(0, 1, 0), limit=lim("ElbowPitch"))
    # the left camera is bolted on (fixed); the right one spins (continuous), set below
    r.joint("leftWristCameraMount", "fixed", "leftForearm", "leftWristCamera", V_CAMERA_AT)
    r.joint("leftWristYaw", "revolute", "leftForearm", "leftWristYawLink", (0.0, 0.0, -V_FOREARM),
            axis=(0, 0, 1), limit=lim("WristYaw"))
    r.joint("leftWristPitch", "revolute", "leftWristYawLink", "leftWristPitchLink", (0.0, 0.0, -V_WRIST_PITCH),
            axis=(0, 1, 0), limit=lim("WristPitch"))
    r.joint("leftWristRoll", "revolute", "leftWristPitchLink", "leftPalm", axis=(1, 0, 0), limit=lim("WristRoll"))
    # finger A on the outer (+y) side closes towards -y; finger B mirrors it across the palm
    r.joint("leftGripperFinger", "prismatic", "leftPalm", "leftFingerA", (0.0, V_FINGER_Y, -V_FINGER_Z),
            axis=(0, -1, 0), limit=lim("GripperFinger"))
    r.joint("leftGripperFingerMimic", "prismatic", "leftPalm", "leftFingerB", (0.0, -V_FINGER_Y, -V_FINGER_Z),
            axis=(0, -1, 0), limit=lim("GripperFingerMimic"),
            mimic={"joint": "leftGripperFinger", "multiplier": -1.0})
    # left leg; the hip roll and yaw links carry turned frames, so their parts are turned into them
    sole_z = -V_ANKLE_HEIGHT + V_SPHERE_RADIUS
    spheres = [{"kind": "sphere", "radius": V_SPHERE_RADIUS, "rpy": (0.0, 0.0, 0.0),
                "xyz": (V_FOOT_AHEAD + sx * V_SOLE[0] / 2, sy * V_SOLE[1] / 2, sole_z)}
               for sx in (1, -1) for sy in (1, -1)]
    L("leftHipRollLink", [box(m["HipRollLink"], (0.0, 0.0, 0.02), V_HIP_ROLL_BOX)], "dark", frame=V_ROLL_FRAME)
    L("leftHipYawLink", [cyl(m["HipYawLink"], (0.0, 0.0, -0.03), *V_HIP_YAW_CYL)], "dark", frame=V_YAW_FRAME)
    L("leftThigh", [cyl(m["Thigh"], (0.0, 0.0, -V_THIGH / 2), V_THIGH_RADIUS, V_THIGH)], "white")
    L("leftShin", [cyl(m["Shin"], (0.0, 0.0, -V_SHIN / 2), V_SHIN_RADIUS, V_SHIN)], "white")
    L("leftAnkleLink", [box(m["AnkleLink"], (0.0, 0.0, 0.0), V_ANKLE_BOX)], "dark")
    L("leftFoot", [box(m["Foot"], (V_FOOT_AHEAD, 0.0, sole_z + V_FOOT_PLATE / 2), V_SOLE + (V_FOOT_PLATE,))],
      "gold", collisions=spheres)
    r.joint("leftHipRoll", "revolute", "base", "leftHipRollLink", (0.0, V_HIP_WIDTH / 2, -V_BASE_TO_HIP),
            matrix_rpy(V_ROLL_FRAME), axis=(0, 0, 1), limit=lim("HipRoll"))
    r.joint("leftHipYaw", "revolute", "leftHipRollLink", "leftHipYawLink",
            rpy=matrix_rpy(matmul(transpose(V_ROLL_FRAME), V_YAW_FRAME)), axis=(0, 0, 1), limit=lim("HipYaw"))
    r.joint("leftHipPitch", "revolute", "leftHipYawLink", "leftThigh", rpy=matrix_rpy(transpose(V_YAW_FRAME)),
            axis=(0, 1, 0), limit=lim("HipPitch"))
    r.joint("leftKneePitch", "revolute", "leftThigh", "leftShin", (0.0, 0.0, -V_THIGH), axis=(0, 1, 0),
            limit=lim("KneePitch"))
    r.joint("leftAnklePitch", "revolute", "leftShin", "leftAnkleLink", (0.0, 0.0, -V_SHIN), axis=(0, 1, 0),
            limit=lim("AnklePitch"))
    r.joint("leftAnkleRoll", "revolute", "leftAnkleLink", "leftFoot", axis=(1, 0, 0), limit=lim("AnkleRoll"))
    r.mirror("left", "right")
    cam = r.joint_named("rightWristCameraMount")
    cam.update(name="rightWristCameraSpin", type="continuous", axis=(1, 0, 0), limit=lim("WristCameraSpin"))
    return r


def main():
    build_atlas("atlas10").write("atlas10: ~10 kg test humanoid; root `world` + floating_base; mm meshes. "
                                 "See models/humanoids/README.md")
    build_valkyrie("valkyrie35").write("valkyrie35: ~35 kg test humanoid; root `base` with mass; oblique hips; "
                                       "OBJ + COLLADA meshes. See models/humanoids/README.md")
    build_atlas("cad10", cad=True).write("cad10: atlas10 as if exported from CAD (products of inertia, right side "
                                         "~0.3 % off the mirror). See models/humanoids/README.md")


if __name__ == "__main__":
    main()
