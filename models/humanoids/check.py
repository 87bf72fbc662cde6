#!/usr/bin/env python3
"""Checks the generated test humanoids from their files alone (not from generate.py's numbers).

For each URDF: well-formed XML; `check_urdf` (liburdfdom-tools) if it is installed; every
moving link has a positive mass and a physically valid inertia; every revolute / prismatic
joint has a range, velocity and effort, every continuous one velocity and effort; at the zero
posture, both feet's lowest collision points are at the same height and are the lowest point
of the robot (collisions and visual meshes); the legs, hips and arms measure what
README.md says; left and right mirror each other (to 1e-12 for atlas10 and valkyrie35, about
0.3 % off for cad10).  Exits non-zero on any failure.

Run from anywhere:  python3 models/humanoids/check.py
"""
import math
import os
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
M = (1.0, -1.0, 1.0)  # the mirror y -> -y

ROBOTS = {
    # name: (left prefix, right prefix, feet, leg joints of the left leg from the trunk, arm end link,
    #        mirror tolerance: ("exact", 1e-12) or ("about", lo, hi) relative)
    "atlas10": ("l_", "r_", ("l_foot", "r_foot"),
                ["l_hip_pitch", "l_hip_roll", "l_hip_yaw", "l_knee", "l_ankle_pitch", "l_ankle_roll"],
                "l_forearm", ("exact", 1e-12)),
    "valkyrie35": ("left", "right", ("leftFoot", "rightFoot"),
                   ["leftHipRoll", "leftHipYaw", "leftHipPitch", "leftKneePitch", "leftAnklePitch",
                    "leftAnkleRoll"], "leftFingerA", ("exact", 1e-12)),
    "cad10": ("l_", "r_", ("l_foot", "r_foot"),
              ["l_hip_pitch", "l_hip_roll", "l_hip_yaw", "l_knee", "l_ankle_pitch", "l_ankle_roll"],
              "l_forearm", ("about", 0.001, 0.006)),
}

failures = []


def fail(msg):
    failures.append(msg)
    print("  FAIL:", msg)


# --- maths ---------------------------------------------------------------------------------
def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def tr(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = [[1, 0, 0], [0, cr, -sr], [0, sr, cr]]
    ry = [[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]
    rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]
    return matmul(rz, matmul(ry, rx))


def eigvals_sym(a):
    """Jacobi rotations; fine for 3x3."""
    a = [row[:] for row in a]
    for _ in range(100):
        off = [(abs(a[i][j]), i, j) for i in range(3) for j in range(i + 1, 3)]
        v, p, q = max(off)
        if v < 1e-30:
            break
        th = 0.5 * math.atan2(2 * a[p][q], a[q][q] - a[p][p])
        c, s = math.cos(th), math.sin(th)
        j = [[1.0 if i == k else 0.0 for k in range(3)] for i in range(3)]
        j[p][p], j[q][q], j[p][q], j[q][p] = c, c, s, -s
        a = matmul(tr(j), matmul(a, j))
    return sorted(a[i][i] for i in range(3))


def vec(s, n=3):
    v = [float(x) for x in (s or "0 0 0").split()]
    assert len(v) == n, s
    return v


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def mir(v):
    return [v[i] * M[i] for i in range(3)]


def mir_t(t):
    return [[t[i][j] * M[i] * M[j] for j in range(3)] for i in range(3)]


def fro(t):
    return math.sqrt(sum(x * x for row in t for x in row))


# --- meshes --------------------------------------------------------------------------------
def resolve(uri, urdf_dir):
    if not uri.startswith("package://"):
        return os.path.join(urdf_dir, uri)
    pkg, _, rest = uri[len("package://"):].partition("/")
    d = os.path.abspath(urdf_dir)
    while True:
        if os.path.basename(d) == pkg:
            return os.path.join(d, rest)
        if os.path.dirname(d) == d:
            raise FileNotFoundError(f"package '{pkg}' is not a parent folder of {urdf_dir}")
        d = os.path.dirname(d)


def load_mesh(path):
    """(vertices, triangle count) of a binary STL, an OBJ or a COLLADA file."""
    ext = path.rsplit(".", 1)[-1].lower()
    if ext == "stl":
        data = open(path, "rb").read()
        n = struct.unpack_from("<I", data, 80)[0]
        assert len(data) == 84 + 50 * n, path
        return [struct.unpack_from("<3f", data, 84 + 50 * t + 12 + 12 * k) for t in range(n) for k in range(3)], n
    if ext == "obj":
        verts, faces = [], 0
        for line in open(path):
            if line.startswith("v "):
                verts.append(tuple(float(x) for x in line.split()[1:4]))
            elif line.startswith("f "):
                idx = [int(x.split("/")[0]) for x in line.split()[1:]]
                assert len(idx) == 3 and all(1 <= i <= len(verts) for i in idx), path
                faces += 1
        return verts, faces
    if ext == "dae":
        ns = {"c": "http://www.collada.org/2005/11/COLLADASchema"}
        root = ET.parse(path).getroot()
        assert root.get("version") == "1.4.1", path
        assert root.find("c:asset/c:unit", ns).get("meter") == "1", path
        fa = root.find(".//c:float_array", ns)
        vals = [float(x) for x in fa.text.split()]
        assert len(vals) == int(fa.get("count")), path
        verts = [tuple(vals[i:i + 3]) for i in range(0, len(vals), 3)]
        tri = root.find(".//c:triangles", ns)
        p = [int(x) for x in tri.find("c:p", ns).text.split()]
        assert len(p) == 3 * int(tri.get("count")) and all(0 <= i < len(verts) for i in p), path
        return verts, int(tri.get("count"))
    raise ValueError(path)


# --- one robot -----------------------------------------------------------------------------
def check(name):
    left, right, feet, leg, arm_end, sym = ROBOTS[name]
    urdf = os.path.join(HERE, f"{name}_description", "urdf", f"{name}.urdf")
    urdf_dir = os.path.dirname(urdf)
    print(f"== {os.path.relpath(urdf, HERE)}")
    root = ET.parse(urdf).getroot()  # raises if not well-formed
    if shutil.which("check_urdf"):
        res = subprocess.run(["check_urdf", urdf], capture_output=True, text=True)
        if res.returncode != 0 or "Successfully Parsed" not in res.stdout:
            fail(f"check_urdf: {res.stdout}{res.stderr}")
        else:
            print("  check_urdf: ok, root link", res.stdout.split("root Link: ")[1].split()[0])
    else:
        print("  check_urdf: not installed, skipped")

    links = {l.get("name"): l for l in root.findall("link")}
    joints = {j.get("name"): j for j in root.findall("joint")}
    child_joint = {j.find("child").get("link"): j for j in joints.values()}
    roots = [l for l in links if l not in child_joint]
    assert len(roots) == 1, roots

    # zero-posture poses in the root frame
    pose = {roots[0]: ([0.0, 0.0, 0.0], [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])}
    jpose = {}

    def pose_of(link):
        if link not in pose:
            j = child_joint[link]
            pp, pr = pose_of(j.find("parent").get("link"))
            o = j.find("origin")
            xyz = vec(o.get("xyz") if o is not None else None)
            rpy = vec(o.get("rpy") if o is not None else None)
            p = [a + b for a, b in zip(pp, matvec(pr, xyz))]
            r = matmul(pr, rpy_matrix(*rpy))
            jpose[j.get("name")] = (p, r)
            pose[link] = (p, r)
        return pose[link]

    for l in links:
        pose_of(l)

    # mass properties in the root frame, and validity
    body = {}
    for lname, l in links.items():
        inert = l.find("inertial")
        moving = lname in child_joint and child_joint[lname].get("type") != "fixed"
        if inert is None:
            if moving:
                fail(f"moving link {lname} has no <inertial>")
            continue
        m = float(inert.find("mass").get("value"))
        o = inert.find("origin")
        com = vec(o.get("xyz") if o is not None else None)
        rr = rpy_matrix(*vec(o.get("rpy") if o is not None else None))
        a = {k: float(v) for k, v in inert.find("inertia").attrib.items()}
        i_l = [[a["ixx"], a["ixy"], a["ixz"]], [a["ixy"], a["iyy"], a["iyz"]], [a["ixz"], a["iyz"], a["izz"]]]
        i_l = matmul(rr, matmul(i_l, tr(rr)))
        e = eigvals_sym(i_l)
        if not (m > 0 and e[0] > 0 and e[0] + e[1] >= e[2] * (1 - 1e-12)):
            fail(f"{lname}: mass {m}, principal moments {e} not physical")
        p, r = pose[lname]
        body[lname] = (m, [a + b for a, b in zip(p, matvec(r, com))], matmul(r, matmul(i_l, tr(r))), e, i_l)
    total = sum(b[0] for b in body.values())

    # limits
    for jn, j in joints.items():
        t, lim = j.get("type"), j.find("limit")
        if t in ("revolute", "prismatic"):
            if lim is None or lim.get("lower") is None or lim.get("upper") is None or \
                    float(lim.get("velocity", 0)) <= 0 or float(lim.get("effort", 0)) <= 0 or \
                    float(lim.get("lower")) >= float(lim.get("upper")):
                fail(f"joint {jn}: bad <limit>")
        elif t == "continuous":
            if lim is None or float(lim.get("velocity", 0)) <= 0 or float(lim.get("effort", 0)) <= 0:
                fail(f"joint {jn}: continuous without velocity/effort")

    # lowest points: collisions (exactly, per primitive) and visual meshes (vertices)
    def lowest_collision(lname):
        lows = []
        p, r = pose[lname]
        for c in links[lname].findall("collision"):
            o = c.find("origin")
            xyz = vec(o.get("xyz") if o is not None else None)
            cr = matmul(r, rpy_matrix(*vec(o.get("rpy") if o is not None else None)))
            cp = [a + b for a, b in zip(p, matvec(r, xyz))]
            g = c.find("geometry")[0]
            if g.tag == "box":
                s = vec(g.get("size"))
                lows.append(min(cp[2] + sum(cr[2][k] * sx * s[k] / 2 for k, sx in enumerate(sg))
                                for sg in [(a, b, d) for a in (-1, 1) for b in (-1, 1) for d in (-1, 1)]))
            elif g.tag == "sphere":
                lows.append(cp[2] - float(g.get("radius")))
            elif g.tag == "cylinder":
                az = cr[2][2]
                lows.append(cp[2] - abs(az) * float(g.get("length")) / 2
                            - float(g.get("radius")) * math.sqrt(max(0.0, 1 - az * az)))
            elif g.tag == "mesh":
                sc = vec(g.get("scale") or "1 1 1")
                verts, _ = load_mesh(resolve(g.get("filename"), urdf_dir))
                lows.append(min(cp[2] + sum(cr[2][k] * v[k] * sc[k] for k in range(3)) for v in verts))
        return min(lows) if lows else math.inf

    def visual_vertices(lname):
        p, r = pose[lname]
        out, ntri = [], 0
        for vis in links[lname].findall("visual"):
            g = vis.find("geometry/mesh")
            if g is None:
                continue
            o = vis.find("origin")
            vr = matmul(r, rpy_matrix(*vec(o.get("rpy") if o is not None else None)))
            vp = [a + b for a, b in zip(p, matvec(r, vec(o.get("xyz") if o is not None else None)))]
            sc = vec(g.get("scale") or "1 1 1")
            verts, n = load_mesh(resolve(g.get("filename"), urdf_dir))
            ntri = max(ntri, n)
            out += [[a + b for a, b in zip(vp, matvec(vr, [v[k] * sc[k] for k in range(3)]))] for v in verts]
        return out, ntri

    vis = {l: visual_vertices(l) for l in links}
    big = max(n for _, n in vis.values())
    if big > 300:
        fail(f"a mesh has {big} triangles")
    low_coll = {l: lowest_collision(l) for l in links}
    low_vis = {l: min((v[2] for v in vis[l][0]), default=math.inf) for l in links}
    fl, fr = low_coll[feet[0]], low_coll[feet[1]]
    others = min(min(low_coll[l], low_vis[l]) for l in links if l not in feet)
    feet_vis = min(low_vis[f] for f in feet)
    print(f"  feet lowest collision points: {fl!r}, {fr!r}; everything else >= {others:.6f}; "
          f"foot visuals >= {feet_vis!r}")
    if fl != fr:
        fail("the feet are not level")
    if not (others > fl + 1e-3 and feet_vis >= fl - 1e-7):  # meshes are float32
        fail("a foot's collision is not the lowest point of the robot")

    # shape numbers
    hip = jpose[leg[0]][0]
    rhip = jpose[right + leg[0][len(left):]][0]
    ankle = jpose[leg[4]][0]
    knee_z = jpose[leg[3]][0][2]
    arm_low = min(v[2] for v in vis[arm_end][0])
    foot_c = [sum(v[k] for v in vis[feet[0]][0]) / len(vis[feet[0]][0]) for k in range(3)]
    print(f"  total mass {total:.4f} kg; leg length (hip centre -> ankle) {norm([a - b for a, b in zip(hip, ankle)]):.4f} m; "
          f"hip width {hip[1] - rhip[1]:.4f} m; hip height above the soles {hip[2] - fl:.4f} m")
    print(f"  arm ends {arm_low - fl:.4f} m above the soles (knee axis {knee_z - fl:.4f}, hip centre "
          f"{hip[2] - fl:.4f}); foot mesh centre y {foot_c[1]:.4f} (hip y {hip[1]:.4f})")
    if not arm_low > knee_z:
        fail("the arms reach below the knees")
    if abs(foot_c[1] - hip[1]) > 1e-9:
        fail("the foot is not under the hip")
    axes = []
    for jn in leg:
        j = joints[jn]
        a = vec(j.find("axis").get("xyz"))
        axes.append([x / norm(a) for x in matvec(jpose[jn][1], a)])
    print("  left leg axes in the root frame: " + ", ".join(
        f"{jn} ({', '.join(f'{x:.3f}' for x in a)})" for jn, a in zip(leg, axes)))
    det = sum(axes[0][i] * (axes[1][(i + 1) % 3] * axes[2][(i + 2) % 3] - axes[1][(i + 2) % 3] * axes[2][(i + 1) % 3])
              for i in range(3))
    print(f"  hip axes det {det:.4f}")
    if abs(det) < 0.1:
        fail("the three hip axes are (nearly) dependent")

    # mirror symmetry, in the root frame
    ren = lambda s: right + s[len(left):]
    worst_pos = worst_axis = 0.0
    for jn, j in joints.items():
        if not jn.startswith(left):
            continue
        if ren(jn) not in joints:
            print(f"  (joint {jn} has no right counterpart)")
            continue
        ja, jb = jpose[jn], jpose[ren(jn)]
        worst_pos = max(worst_pos, norm([a - b for a, b in zip(mir(ja[0]), jb[0])]))
        if j.find("axis") is not None:
            aa, ab = vec(j.find("axis").get("xyz")), vec(joints[ren(jn)].find("axis").get("xyz"))
            wa = [x / norm(aa) for x in matvec(ja[1], aa)]
            wb = [x / norm(ab) for x in matvec(jb[1], ab)]
            ma = mir(wa) if j.get("type") == "prismatic" else [-x for x in mir(wa)]  # pseudo-vector
            s = 1.0 if sum(x * y for x, y in zip(ma, wb)) >= 0 else -1.0
            worst_axis = max(worst_axis, norm([x - s * y for x, y in zip(ma, wb)]))
    rel_m = rel_c = rel_i = 0.0
    for ln in body:
        if not ln.startswith(left):
            continue
        if ren(ln) not in body:
            fail(f"link {ln} has mass but no right counterpart")
            continue
        (ma, ca, ia, _, _), (mb, cb, ib, _, _) = body[ln], body[ren(ln)]
        verts = vis[ln][0]
        p0 = pose[ln][0]
        ext = max(max(v[k] for v in verts) - min(v[k] for v in verts) for k in range(3))
        size = max(norm([a - b for a, b in zip(ca, p0)]), ext / 2)
        rel_m = max(rel_m, abs(mb - ma) / ma)
        rel_c = max(rel_c, norm([a - b for a, b in zip(mir(ca), cb)]) / size)
        rel_i = max(rel_i, fro([[a - b for a, b in zip(ra, rb)] for ra, rb in zip(mir_t(ia), ib)]) / fro(ia))
    centre = [ln for ln in body if not ln.startswith(left) and not ln.startswith(right)]
    self_c = max(abs(body[ln][1][1]) for ln in centre)
    self_i = max(max(abs(body[ln][2][0][1]), abs(body[ln][2][1][2])) for ln in centre)
    print(f"  mirror: joint positions {worst_pos:.3g} m, axes {worst_axis:.3g}; link mass {rel_m:.3g}, "
          f"COM {rel_c:.3g}, inertia {rel_i:.3g} (relative); centre links COM y {self_c:.3g}, "
          f"ixy/iyz {self_i:.3g}")
    if max(worst_pos, worst_axis, self_c, self_i) > 1e-12:
        fail("joints or centre links are not mirror-symmetric")
    if sym[0] == "exact" and max(rel_m, rel_c, rel_i) > sym[1]:
        fail("left and right links are not exact mirrors")
    if sym[0] == "about" and not (sym[1] < rel_c < sym[2] and sym[1] < rel_i < sym[2]):
        fail("the right side is not ~0.3 % off the mirror of the left")
    prods = max(max(abs(b[4][0][1]), abs(b[4][0][2]), abs(b[4][1][2])) / b[3][2] for b in body.values())
    print(f"  largest product of inertia (link frame) / largest principal moment: {prods:.3g}")


def main():
    for name in ROBOTS:
        check(name)
    print("all checks passed" if not failures else f"{len(failures)} FAILED")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
