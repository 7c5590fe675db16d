#!/usr/bin/env python3
"""measure_hulls.py - measure STL meshes to size the primitive geometry of
models/centauro/centauro_upper_body.urdf (standard library only, no numpy).

Not needed at build time.  It reads the reference meshes in ../shared/assets
(relative to the repository root) and prints, per mesh:
  * the axis-aligned bounding box in the link frame (after the URDF scale),
  * the principal axes / extents (PCA of the vertices),
  * a covering capsule for a chosen axis (every vertex inside) and the
    covering box in the link frame.

Usage
  python3 tools/measure_hulls.py                 # all meshes used by the model
  python3 tools/measure_hulls.py FILE.stl [sx sy sz]   # one mesh, optional scale
  python3 tools/measure_hulls.py --inertia URDF  # solid-primitive inertias vs. the URDF
  python3 tools/measure_hulls.py --fit           # 1/2/3-capsule covers of the hulls
  python3 tools/measure_hulls.py --heri-fit      # linear fits of HERI II couplings
  python3 tools/measure_hulls.py --check models/centauro/centauro_upper_body.urdf

Capsule convention (as in the URDF): radius r, cylinder length l along the axis,
total length l + 2 r.
"""
import math
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ASSETS = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "assets", "robot"))
if not os.path.isdir(ASSETS):
    ASSETS = os.path.normpath(os.path.join(HERE, "..", "shared", "assets", "robot"))
CH = os.path.join(ASSETS, "centauro", "meshes", "convex_hull")
SVH = os.path.join(ASSETS, "centauro", "meshes", "schunk_hand_stl")
HERI = os.path.join(ASSETS, "heri_II", "meshes")


# ----------------------------------------------------------------- STL I/O
def read_stl(path, scale=(1.0, 1.0, 1.0)):
    """Return the list of unique vertices (scaled) of a binary or ASCII STL."""
    with open(path, "rb") as f:
        data = f.read()
    pts = []
    is_binary = True
    if len(data) >= 84:
        n = struct.unpack("<I", data[80:84])[0]
        if 84 + 50 * n != len(data):
            is_binary = False
    else:
        is_binary = False
    if is_binary:
        for i in range(n):
            off = 84 + 50 * i + 12
            v = struct.unpack("<9f", data[off:off + 36])
            pts.extend([v[0:3], v[3:6], v[6:9]])
    else:
        for line in data.decode("ascii", "replace").splitlines():
            t = line.split()
            if len(t) == 4 and t[0] == "vertex":
                pts.append(tuple(float(x) for x in t[1:]))
    uniq = {}
    for p in pts:
        q = (p[0] * scale[0], p[1] * scale[1], p[2] * scale[2])
        uniq[(round(q[0], 7), round(q[1], 7), round(q[2], 7))] = q
    return list(uniq.values())


# ----------------------------------------------------------------- linear algebra
def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def transform(pts, xyz=(0, 0, 0), rpy=(0, 0, 0)):
    R = rpy_matrix(*rpy)
    return [tuple(sum(R[i][k] * p[k] for k in range(3)) + xyz[i] for i in range(3)) for p in pts]


def jacobi_eig(A):
    """Eigen-decomposition of a symmetric 3x3 matrix; returns (values, vectors as columns)."""
    a = [row[:] for row in A]
    v = [[1.0 if i == j else 0.0 for j in range(3)] for i in range(3)]
    for _ in range(100):
        off = sum(a[i][j] ** 2 for i in range(3) for j in range(3) if i != j)
        if off < 1e-30:
            break
        for p in range(3):
            for q in range(p + 1, 3):
                if abs(a[p][q]) < 1e-300:
                    continue
                th = (a[q][q] - a[p][p]) / (2 * a[p][q])
                t = (1.0 if th >= 0 else -1.0) / (abs(th) + math.sqrt(th * th + 1))
                c = 1 / math.sqrt(t * t + 1)
                s = t * c
                for k in range(3):
                    akp, akq = a[k][p], a[k][q]
                    a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(3):
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
                for k in range(3):
                    vkp, vkq = v[k][p], v[k][q]
                    v[k][p], v[k][q] = c * vkp - s * vkq, s * vkp + c * vkq
    return [a[i][i] for i in range(3)], v


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def bbox(pts):
    lo = [min(p[i] for p in pts) for i in range(3)]
    hi = [max(p[i] for p in pts) for i in range(3)]
    return lo, hi


def pca(pts):
    n = len(pts)
    c = [sum(p[i] for p in pts) / n for i in range(3)]
    C = [[sum((p[i] - c[i]) * (p[j] - c[j]) for p in pts) / n for j in range(3)] for i in range(3)]
    w, v = jacobi_eig(C)
    order = sorted(range(3), key=lambda k: -w[k])
    axes = [[v[0][k], v[1][k], v[2][k]] for k in order]
    ext = []
    for ax in axes:
        pr = [dot(p, ax) for p in pts]
        ext.append((min(pr), max(pr)))
    return c, axes, ext


def covering_capsule(pts, axis, point=None, r=None):
    """Capsule along unit 'axis' through 'point' containing every vertex.
    Returns (radius, p0, p1) (segment end points)."""
    n = math.sqrt(dot(axis, axis))
    axis = [a / n for a in axis]
    if point is None:
        # centre the line on the bbox centre of the projection onto the plane normal to axis
        # (start at the centroid then refine with the mid-range in two perpendicular dirs)
        c = [sum(p[i] for p in pts) / len(pts) for i in range(3)]
        u = [1, 0, 0] if abs(axis[0]) < 0.9 else [0, 1, 0]
        u = [u[i] - dot(u, axis) * axis[i] for i in range(3)]
        nu = math.sqrt(dot(u, u)); u = [x / nu for x in u]
        w = [axis[1] * u[2] - axis[2] * u[1], axis[2] * u[0] - axis[0] * u[2], axis[0] * u[1] - axis[1] * u[0]]
        pu = [dot(p, u) for p in pts]; pw = [dot(p, w) for p in pts]
        mu, mw = (min(pu) + max(pu)) / 2, (min(pw) + max(pw)) / 2
        ca = dot(c, axis)
        point = [ca * axis[i] + mu * u[i] + mw * w[i] for i in range(3)]
    ts, ds = [], []
    for p in pts:
        d = [p[i] - point[i] for i in range(3)]
        t = dot(d, axis)
        perp = [d[i] - t * axis[i] for i in range(3)]
        ts.append(t); ds.append(math.sqrt(dot(perp, perp)))
    if r is None:
        r = max(ds)
    t0 = min(t + math.sqrt(max(r * r - d * d, 0.0)) for t, d in zip(ts, ds))
    t1 = max(t - math.sqrt(max(r * r - d * d, 0.0)) for t, d in zip(ts, ds))
    if t1 < t0:
        t0 = t1 = (t0 + t1) / 2
    p0 = [point[i] + t0 * axis[i] for i in range(3)]
    p1 = [point[i] + t1 * axis[i] for i in range(3)]
    return r, p0, p1


def capsule_volume(r, l):
    return math.pi * r * r * l + 4.0 / 3.0 * math.pi * r ** 3


def fmt(v, n=4):
    return "(" + ", ".join("%.*f" % (n, x) for x in v) + ")"


def report(name, pts):
    lo, hi = bbox(pts)
    size = [hi[i] - lo[i] for i in range(3)]
    ctr = [(hi[i] + lo[i]) / 2 for i in range(3)]
    print("== %s  (%d vertices)" % (name, len(pts)))
    print("   bbox lo %s hi %s" % (fmt(lo), fmt(hi)))
    print("   bbox size %s centre %s" % (fmt(size), fmt(ctr)))
    c, axes, ext = pca(pts)
    for ax, (a, b) in zip(axes, ext):
        print("   PCA axis %s extent %.4f" % (fmt(ax, 3), b - a))
    best = None
    for label, ax in [("x", [1, 0, 0]), ("y", [0, 1, 0]), ("z", [0, 0, 1]), ("pca0", axes[0])]:
        r, p0, p1 = covering_capsule(pts, ax)
        l = math.sqrt(sum((p1[i] - p0[i]) ** 2 for i in range(3)))
        vol = capsule_volume(r, l)
        mid = [(p0[i] + p1[i]) / 2 for i in range(3)]
        print("   capsule along %-4s r %.4f l %.4f centre %s  vol %.6f" % (label, r, l, fmt(mid), vol))
        if best is None or vol < best[0]:
            best = (vol, label)
    print("   box volume %.6f ; smallest capsule: %s" % (size[0] * size[1] * size[2], best[1]))


# ----------------------------------------------------------------- mesh list
M = 0.001
MESHES = [
    # (label, file, scale, (xyz, rpy) of the visual origin in the link frame)
    ("pelvis", os.path.join(CH, "pelvis.stl"), (M, M, M)),
    ("torso_2 (link1)", os.path.join(CH, "link1.stl"), (M, M, M)),
    ("neck_1 (neck_yaw)", os.path.join(CH, "neck_yaw.stl"), (M, M, M)),
    ("neck_2 (neck_pitch)", os.path.join(CH, "neck_pitch.stl"), (M, M, M)),
    ("neck_3 (velodyne)", os.path.join(CH, "velodyne.stl"), (M, M, M)),
] + [("arm2_%d (link%d, right)" % (i - 1, i), os.path.join(CH, "link%d.stl" % i), (M, M, M)) for i in range(2, 9)] \
  + [("arm1_%d (link%d, left, mirrored)" % (i - 1, i), os.path.join(CH, "link%d.stl" % i), (M, -M, M)) for i in range(2, 9)] \
  + [("arm1_8 (heri.stl rigid HERI)", os.path.join(CH, "heri.stl"), (M, -M, -M))] \
  + [("svh " + f[:-4], os.path.join(SVH, f), (1, 1, 1)) for f in sorted(os.listdir(SVH))] if os.path.isdir(SVH) else []
HERI_MESHES = ["base_heri_ii", "SFB1", "SFB1_1", "SFP1_2", "LFB1", "LFP1_1", "LFP1_2", "LFP1_3"]


# ----------------------------------------------------------------- inertia of primitives
def box_inertia(m, sx, sy, sz):
    return (m / 12 * (sy * sy + sz * sz), m / 12 * (sx * sx + sz * sz), m / 12 * (sx * sx + sy * sy))


def cyl_inertia(m, r, l):
    """solid cylinder, axis z"""
    ixx = m * (3 * r * r + l * l) / 12
    return (ixx, ixx, m * r * r / 2)


def capsule_inertia(m, r, l):
    """solid capsule (cylinder length l + two hemispheres radius r), axis z, about its centre"""
    vc = math.pi * r * r * l
    vs = 4.0 / 3.0 * math.pi * r ** 3
    mc = m * vc / (vc + vs)
    ms = m * vs / (vc + vs)
    izz = mc * r * r / 2 + ms * 2 * r * r / 5
    ixx = mc * (3 * r * r + l * l) / 12 + ms * (2 * r * r / 5 + l * l / 4 + 3 * l * r / 8)
    return (ixx, ixx, izz)


def print_inertias(path):
    """For every link with one primitive whose inertial sits at that primitive's centre, recompute the
    solid-primitive inertia for the link's mass and compare it with the URDF (SVH, Kinect)."""
    import xml.etree.ElementTree as ET
    root = ET.parse(path).getroot()
    print("# link: primitive, mass -> ixx iyy izz (computed) | (in URDF)")
    for l in root.findall("link"):
        i = l.find("inertial"); cs = l.findall("collision")
        if i is None or len(cs) != 1:
            continue
        c = cs[0]; g = c.find("geometry")[0]
        if (c.find("origin").get("xyz"), c.find("origin").get("rpy")) != (i.find("origin").get("xyz"), i.find("origin").get("rpy")):
            continue
        mass = float(i.find("mass").get("value"))
        if g.tag == "box":
            I = box_inertia(mass, *[float(x) for x in g.get("size").split()]); kind = "box " + g.get("size")
        elif g.tag == "cylinder" and (c.get("name") or "").endswith("_capsule"):
            I = capsule_inertia(mass, float(g.get("radius")), float(g.get("length"))); kind = "capsule r %s l %s" % (g.get("radius"), g.get("length"))
        elif g.tag == "cylinder":
            I = cyl_inertia(mass, float(g.get("radius")), float(g.get("length"))); kind = "cylinder r %s l %s" % (g.get("radius"), g.get("length"))
        else:
            r = float(g.get("radius")); I = (0.4 * mass * r * r,) * 3; kind = "sphere r %s" % g.get("radius")
        u = i.find("inertia")
        print("%-26s %-30s m %-6g -> %.4e %.4e %.4e | %s %s %s" % (l.get("name"), kind, mass, I[0], I[1], I[2],
              u.get("ixx"), u.get("iyy"), u.get("izz")))


# ----------------------------------------------------------------- HERI II coupling fits
HERI_FUNCS = {
    "finger proximal (LFBk__LFPk_1)": (lambda x: 0.08519 * math.exp(-((x - 0.9172) / 0.1817) ** 2)
                                       + 21500000000000 * math.exp(-((x - 32.2) / 5.513) ** 2)
                                       - 714900 * math.exp(-((x + 17.93) / 4.61) ** 2)
                                       + 0.2555 * math.exp(-((x - 0.7317) / 1.105) ** 2), 2.5, (-0.1, 0.56)),
    "finger middle (LFPk_1__LFPk_2)": (lambda x: -0.1028 * x ** 4 + 0.4311 * x ** 3 - 0.6019 * x ** 2 + 0.9364 * x - 0.01132, 2.5, (-0.1, 1.22)),
    "finger distal (LFPk_2__LFPk_3)": (lambda x: -0.06965 * x ** 5 + 0.4258 * x ** 4 - 0.7659 * x ** 3 + 0.3528 * x ** 2 + 0.4078 * x + 0.007414, 2.5, (-0.1, 1.22)),
    "thumb proximal (SFB1__SFP1_1)": (lambda x: 0.3378 * x ** 4 - 1.179 * x ** 3 + 1.103 * x ** 2 + 0.7363 * x + 0.01468, 2.0, (-0.1, 1.22)),
    "thumb distal (SFP1_1__SFP1_2)": (lambda x: -0.3366 * x ** 4 + 1.674 * x ** 3 - 2.506 * x ** 2 + 1.552 * x - 0.02812, 2.0, (-0.1, 1.22)),
}


def heri_fit():
    """Least-squares line q = a*m + b over the motor range (201 samples).
    The reference functions are clamped to the reference joint limits first
    (the proximal finger function leaves its 0.56 rad limit for motor > ~1.1 rad,
    the thumb proximal its 1.22 rad limit for motor > ~1.6 rad)."""
    print("# HERI II nonlinear couplings (clamped to the joint limits) -> linear mimic q = a*motor + b")
    out = {}
    for name, (f, hi, (qlo, qhi)) in HERI_FUNCS.items():
        xs = [hi * i / 200 for i in range(201)]
        ys = [min(max(f(x), qlo), qhi) for x in xs]
        n = len(xs); sx = sum(xs); sy = sum(ys)
        sxx = sum(x * x for x in xs); sxy = sum(x * y for x, y in zip(xs, ys))
        # (1) free least-squares line, (2) line through the origin (offset 0: motor 0 = open hand);
        # the URDF uses (2) so that the open hand has straight fingers.
        a1 = (n * sxy - sx * sy) / (n * sxx - sx * sx)
        b1 = (sy - a1 * sx) / n
        a2 = sxy / sxx
        for tag, a, b in (("free  ", a1, b1), ("offset0", a2, 0.0)):
            err = [y - (a * x + b) for x, y in zip(xs, ys)]
            rms = math.sqrt(sum(e * e for e in err) / n)
            mx = max(abs(e) for e in err)
            print("%-32s %s motor [0,%.1f]: q(0)=%.3f q(max)=%.3f  a=%.4f b=%.4f  rms %.3f max %.3f rad;"
                  " line spans [%.3f, %.3f]" % (name, tag, hi, ys[0], ys[-1], a, b, rms, mx, b, a * hi + b))
        out[name] = (a2, 0.0, min(ys), max(ys))
    return out


# ----------------------------------------------------------------- primitive fitting
def axis_rpy(a):
    """rpy (0, pitch, yaw) of a frame whose z axis is the unit vector a."""
    n = math.sqrt(dot(a, a)); a = [x / n for x in a]
    if a[2] < 0:
        a = [-x for x in a]
    return (0.0, math.atan2(math.hypot(a[0], a[1]), a[2]), math.atan2(a[1], a[0]))


def best_capsule(pts):
    """Smallest covering capsule over the candidate axes x, y, z and the PCA axes."""
    _, axes, _ = pca(pts)
    best = None
    for ax in [[1, 0, 0], [0, 1, 0], [0, 0, 1]] + axes:
        r, p0, p1 = covering_capsule(pts, ax)
        l = math.sqrt(sum((p1[i] - p0[i]) ** 2 for i in range(3)))
        v = capsule_volume(r, l)
        if best is None or v < best[0] - 1e-9:
            mid = [(p0[i] + p1[i]) / 2 for i in range(3)]
            d = [p1[i] - p0[i] for i in range(3)] if l > 1e-9 else ax
            best = (v, r, l, mid, axis_rpy(d))
    return best


def split_fit(pts, n_parts=2, overlap=0.008):
    """Cover the vertices with n_parts capsules: split along x/y/z/PCA axes at several
    quantiles (points within 'overlap' of the cut go to both parts), keep the split
    with the smallest summed volume.  Returns (volume, [capsules])."""
    one = best_capsule(pts)
    if n_parts <= 1 or len(pts) < 20:
        return one[0], [one]
    _, axes, _ = pca(pts)
    best = (one[0], [one])
    for d in [[1, 0, 0], [0, 1, 0], [0, 0, 1]] + axes[:2]:
        pr = sorted(dot(p, d) for p in pts)
        for q in (0.15, 0.25, 0.35, 0.5, 0.65, 0.75, 0.85):
            cut = pr[int(q * (len(pr) - 1))]
            a = [p for p in pts if dot(p, d) <= cut + overlap]
            b = [p for p in pts if dot(p, d) >= cut - overlap]
            if len(a) < 10 or len(b) < 10:
                continue
            va, ca = split_fit(a, n_parts - 1, overlap) if n_parts > 2 else (best_capsule(a)[0], [best_capsule(a)])
            cb = best_capsule(b)
            v = va + cb[0]
            if v < best[0] - 1e-9:
                best = (v, ca + [cb])
    return best


def mesh_volume(path, scale):
    """Signed volume of a closed triangle mesh (divergence theorem)."""
    with open(path, "rb") as f:
        data = f.read()
    n = struct.unpack("<I", data[80:84])[0]
    vol = 0.0
    for i in range(n):
        v = struct.unpack("<9f", data[84 + 50 * i + 12:84 + 50 * i + 48])
        a = [v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]]
        b = [v[3] * scale[0], v[4] * scale[1], v[5] * scale[2]]
        c = [v[6] * scale[0], v[7] * scale[1], v[8] * scale[2]]
        vol += dot(a, [b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]]) / 6
    return abs(vol)


def slices(pts, axis=2, n=8):
    """Bounding box of the vertices in n slabs along one link axis."""
    lo, hi = bbox(pts)
    out = []
    for k in range(n):
        a = lo[axis] + (hi[axis] - lo[axis]) * k / n
        b = lo[axis] + (hi[axis] - lo[axis]) * (k + 1) / n
        sel = [p for p in pts if a <= p[axis] <= b]
        if sel:
            l2, h2 = bbox(sel)
            out.append((a, b, l2, h2))
    return out


def print_fits():
    print("# covering capsules (r, cylinder length l, centre, rpy of the capsule z axis)")
    for label, path, sc in MESHES:
        if not os.path.exists(path) or label.startswith("svh"):
            continue
        pts = read_stl(path, sc)
        hv = mesh_volume(path, sc)
        print("== %s  hull volume %.6f m^3" % (label, hv))
        for k in (1, 2, 3):
            v, caps = split_fit(pts, k)
            print("   %d capsule(s): volume %.6f (x%.2f of hull)" % (k, v, v / hv))
            for (cv, r, l, mid, rpy) in caps:
                print("      r %.4f l %.4f xyz %s rpy %s" % (r, l, fmt(mid), fmt(rpy)))
        if label.startswith(("pelvis", "torso")):
            for a, b, l2, h2 in slices(pts, 2, 10):
                print("   z slab [%.3f, %.3f]: x [%.3f, %.3f] y [%.3f, %.3f]" % (a, b, l2[0], h2[0], l2[1], h2[1]))


# ----------------------------------------------------------------- URDF checks
def check_urdf(path):
    """Consistency checks of the project URDF (names, mimics, limits, inertias, capsule naming),
    plus the Kinect v2 view in the zero pose."""
    import xml.etree.ElementTree as ET
    root = ET.parse(path).getroot()
    links = {l.get("name"): l for l in root.findall("link")}
    joints = root.findall("joint")
    names = [j.get("name") for j in joints]
    ok = True

    def bad(msg):
        nonlocal ok
        ok = False
        print("ERROR:", msg)
    if len(names) != len(set(names)):
        bad("duplicate joint names")
    if len(links) != len(root.findall("link")):
        bad("duplicate link names")
    J = {j.get("name"): j for j in joints}
    kinds = {}
    children = {}
    for j in joints:
        t = j.get("type"); mm = j.find("mimic")
        key = t if t == "fixed" else ("mimic" if mm is not None else "actuated")
        kinds.setdefault(key, []).append(j.get("name"))
        children[j.find("child").get("link")] = j
        if t in ("revolute", "prismatic"):
            lim = j.find("limit")
            if lim is None or any(lim.get(a) is None for a in ("lower", "upper", "effort", "velocity")):
                bad("joint %s: incomplete <limit>" % j.get("name"))
            if mm is not None:
                master = J.get(mm.get("joint"))
                if master is None:
                    bad("mimic master %s of %s missing" % (mm.get("joint"), j.get("name")))
                    continue
                if master.find("mimic") is not None:
                    bad("mimic master %s is itself a mimic" % mm.get("joint"))
                ml = master.find("limit")
                a = float(mm.get("multiplier", "1")); b = float(mm.get("offset", "0"))
                e = [a * float(ml.get("lower")) + b, a * float(ml.get("upper")) + b]
                if min(e) < float(lim.get("lower")) - 1e-9 or max(e) > float(lim.get("upper")) + 1e-9:
                    bad("mimic %s limits [%s, %s] do not cover %s" % (j.get("name"), lim.get("lower"), lim.get("upper"), e))
    moving = set()
    for ln in links:
        c = ln
        while c in children:
            if children[c].get("type") != "fixed":
                moving.add(ln); break
            c = children[c].find("parent").get("link")
    for ln, l in links.items():
        i = l.find("inertial")
        if i is not None:
            mass = float(i.find("mass").get("value"))
            I = {k: float(v) for k, v in i.find("inertia").attrib.items()}
            M3 = [[I["ixx"], I["ixy"], I["ixz"]], [I["ixy"], I["iyy"], I["iyz"]], [I["ixz"], I["iyz"], I["izz"]]]
            w, _ = jacobi_eig(M3)
            w = sorted(w)
            if mass <= 0 or w[0] <= 0:
                bad("link %s: mass %g, inertia eigenvalues %s" % (ln, mass, w))
            elif w[0] + w[1] < w[2] * (1 - 1e-6):
                bad("link %s: inertia violates the triangle inequality %s" % (ln, w))
        elif ln in moving and (l.find("collision") is not None):
            bad("link %s has geometry on a moving chain but no inertial" % ln)
        if l.find(".//mesh") is not None:
            bad("link %s uses a mesh" % ln)
        vis = {v.get("name"): v for v in l.findall("visual")}
        for c in l.findall("collision"):
            n = c.get("name") or ""
            v = vis.get(n)
            if v is None:
                bad("collision %s of %s has no matching visual" % (n, ln)); continue
            sig = lambda e: ([(g.tag, sorted(g.attrib.items())) for g in e.find("geometry")],
                             sorted(e.find("origin").attrib.items()) if e.find("origin") is not None else None)
            if sig(v) != sig(c):
                bad("visual/collision %s of %s differ" % (n, ln))
            if n.endswith("_capsule") and c.find("geometry/cylinder") is None:
                bad("capsule %s is not written as a cylinder" % n)
    for tag in ("transmission", "gazebo", "mujoco"):
        if root.find(tag) is not None:
            bad("<%s> present" % tag)
    for k in ("actuated", "mimic", "fixed"):
        print("%-9s %3d joints" % (k, len(kinds.get(k, []))))
    pre = lambda p: [n for n in kinds.get("actuated", []) if n.startswith(p)]
    print("  actuated: torso %d, arm1 %d, arm2 %d, SVH %d, HERI motors %d" % (
        len(pre("torso")), len(pre("j_arm1")), len(pre("j_arm2")), len(pre("right_hand_")), len(pre("left_hand_"))))
    mim = kinds.get("mimic", [])
    print("  mimic: SVH %d, HERI %d" % (len([n for n in mim if n.startswith("right_hand_")]),
                                         len([n for n in mim if n.startswith("left_hand_")])))
    total = sum(float(l.find("inertial/mass").get("value")) for l in links.values() if l.find("inertial") is not None)
    print("  total mass %.3f kg" % total)

    # ---- forward kinematics in the zero pose
    def ftf(j):
        o = j.find("origin")
        xyz = [float(x) for x in o.get("xyz", "0 0 0").split()]
        rpy = [float(x) for x in o.get("rpy", "0 0 0").split()]
        return rpy_matrix(*rpy), xyz

    def mul(A, B):
        R1, p1 = A; R2, p2 = B
        return ([[sum(R1[i][k] * R2[k][j] for k in range(3)) for j in range(3)] for i in range(3)],
                [sum(R1[i][k] * p2[k] for k in range(3)) + p1[i] for i in range(3)])
    cache = {}

    def fk(ln):
        if ln in cache:
            return cache[ln]
        if ln not in children:
            r = ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0, 0, 0])
        else:
            j = children[ln]
            r = mul(fk(j.find("parent").get("link")), ftf(j))
        cache[ln] = r
        return r
    for ln in ("kinect2_link", "kinect2_depth_optical_frame", "left_hand_palm", "right_hand_palm"):
        if ln in links:
            R, p = fk(ln)
            print("  %-28s world xyz %s  z-axis %s  x-axis %s" % (ln, fmt(p, 3), fmt([R[0][2], R[1][2], R[2][2]], 3),
                                                               fmt([R[0][0], R[1][0], R[2][0]], 3)))
    if "kinect2_depth_optical_frame" in links:
        R, p = fk("kinect2_depth_optical_frame")
        z = [R[0][2], R[1][2], R[2][2]]
        print("  optical axis pitch %.1f deg down; hits z=0.80 at x=%.3f" % (
            math.degrees(math.asin(-z[2])), p[0] + z[0] * (p[2] - 0.80) / -z[2]))
        # which collision primitives (their centres) are inside the depth frustum (70.6 x 60 deg, 0.5-4.5 m)?
        tx, ty = math.tan(math.radians(35.3)), math.tan(math.radians(30.0))
        seen = []
        for ln, l in links.items():
            for c in l.findall("collision"):
                A = mul(fk(ln), ftf(c)) if c.find("origin") is not None else fk(ln)
                q = [A[1][i] - p[i] for i in range(3)]
                cx, cy, cz = (sum(R[k][i] * q[k] for k in range(3)) for i in range(3))
                if cz > 0.05 and abs(cx) < tx * cz and abs(cy) < ty * cz:
                    seen.append("%s (%.2f m)" % (c.get("name"), cz))
        print("  primitive centres inside the depth frustum (zero pose): %s" % (", ".join(seen) or "none"))
    print("CHECK", "OK" if ok else "FAILED")
    return ok


def main(argv):
    if len(argv) > 2 and argv[1] == "--inertia":
        print_inertias(argv[2]); return
    if len(argv) > 2 and argv[1] == "--check":
        sys.exit(0 if check_urdf(argv[2]) else 1)
    if len(argv) > 1 and argv[1] == "--fit":
        print_fits(); return
    if len(argv) > 1 and argv[1] == "--heri-fit":
        heri_fit(); return
    if len(argv) > 1:
        sc = tuple(float(s) for s in argv[2:5]) if len(argv) >= 5 else (1.0, 1.0, 1.0)
        report(argv[1], read_stl(argv[1], sc)); return
    print("assets:", ASSETS)
    for label, path, sc in MESHES:
        if os.path.exists(path):
            report(label, read_stl(path, sc))
    for h in HERI_MESHES:
        p = os.path.join(HERI, h + ".STL")
        if os.path.exists(p):
            report("heri_II " + h, read_stl(p))


if __name__ == "__main__":
    main(sys.argv)
