#!/usr/bin/env python3
"""Generate the simple binary-STL link meshes used by the HapticTwin robot models.

Every mesh is built from a few convex primitives (cylinders with 24 segments, boxes, beams,
extruded convex polygons, low-poly spheres) and written as binary STL to
``meshes/<robot>/<link>.stl``. The coordinates are given in the link's OWN frame (the frame the
URDF attaches the link to, i.e. the child frame of the link's parent joint), so the URDF visuals
use an identity <origin>. Units are metres. Each shape roughly spans the segment from the link's
joint to the next joint, so a viewer shows a recognisable arm; the shapes are not the real
vendor geometry.

The robots are the ones in models/: panda, scara, excavator, ur16e. The link-frame coordinates
below are derived from the joint origins in those URDFs (see docs/models.md); if you move a joint
there, update the matching shape here and re-run this script.

Usage (standard library only, deterministic output):
    /usr/bin/python3 tools/make_meshes.py            # (re)write meshes/ next to tools/
    /usr/bin/python3 tools/make_meshes.py --check    # exit 1 if a file on disk differs
    /usr/bin/python3 tools/make_meshes.py --outdir /tmp/meshes
"""

import argparse
import math
import os
import struct
import sys

SEGMENTS = 24  # facets around a cylinder
MAX_BYTES = 50 * 1024  # every file must stay below this

# ---------------------------------------------------------------------------------------------
# Small vector helpers (tuples of three floats).


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    n = norm(a)
    if n == 0.0:
        raise ValueError("zero-length vector")
    return scale(a, 1.0 / n)


def perpendicular_basis(axis):
    """Two unit vectors u, v with (u, v, axis) right-handed and orthonormal."""
    w = unit(axis)
    ref = (1.0, 0.0, 0.0) if abs(w[0]) < 0.9 else (0.0, 1.0, 0.0)
    u = unit(cross(ref, w))
    v = cross(w, u)
    return u, v


# ---------------------------------------------------------------------------------------------
# Primitives. Each returns a list of triangles (v0, v1, v2). Every primitive is convex, so the
# winding is fixed afterwards by orienting each facet away from the primitive's centroid.


def _oriented(tris, centre):
    out = []
    for t in tris:
        n = cross(sub(t[1], t[0]), sub(t[2], t[0]))
        if norm(n) < 1e-15:
            continue  # degenerate facet
        c = scale(add(add(t[0], t[1]), t[2]), 1.0 / 3.0)
        if dot(n, sub(c, centre)) < 0.0:
            t = (t[0], t[2], t[1])
        out.append(t)
    return out


def _hull_from_rings(ring0, ring1):
    """Closed convex solid between two parallel polygons with matching vertex order."""
    n = len(ring0)
    tris = []
    for i in range(1, n - 1):
        tris.append((ring0[0], ring0[i], ring0[i + 1]))
        tris.append((ring1[0], ring1[i + 1], ring1[i]))
    for i in range(n):
        j = (i + 1) % n
        tris.append((ring0[i], ring0[j], ring1[j]))
        tris.append((ring0[i], ring1[j], ring1[i]))
    pts = ring0 + ring1
    centre = scale(
        (sum(p[0] for p in pts), sum(p[1] for p in pts), sum(p[2] for p in pts)), 1.0 / len(pts)
    )
    return _oriented(tris, centre)


def cylinder(p0, p1, r, segments=SEGMENTS):
    """Solid cylinder of radius r whose axis runs from p0 to p1."""
    u, v = perpendicular_basis(sub(p1, p0))
    ring0, ring1 = [], []
    for k in range(segments):
        a = 2.0 * math.pi * k / segments
        off = add(scale(u, r * math.cos(a)), scale(v, r * math.sin(a)))
        ring0.append(add(p0, off))
        ring1.append(add(p1, off))
    return _hull_from_rings(ring0, ring1)


def box(lo, hi):
    """Axis-aligned box between corners lo and hi."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    ring0 = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0)]
    ring1 = [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    return _hull_from_rings(ring0, ring1)


def beam(p0, p1, width, height, side=(0.0, 1.0, 0.0)):
    """Box of cross-section width x height running from p0 to p1; width is measured along
    `side` (made orthogonal to the beam), height along the remaining direction."""
    a = unit(sub(p1, p0))
    s = sub(side, scale(a, dot(side, a)))
    s = unit(s)
    h = cross(a, s)
    corners = []
    for ss, hh in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        corners.append(add(scale(s, 0.5 * width * ss), scale(h, 0.5 * height * hh)))
    ring0 = [add(p0, c) for c in corners]
    ring1 = [add(p1, c) for c in corners]
    return _hull_from_rings(ring0, ring1)


def prism_xz(poly, y0, y1):
    """Convex polygon given as (x, z) points, extruded along y from y0 to y1."""
    ring0 = [(x, y0, z) for x, z in poly]
    ring1 = [(x, y1, z) for x, z in poly]
    return _hull_from_rings(ring0, ring1)


def sphere(c, r, segments=16, rings=8):
    """Low-poly UV sphere."""
    tris = []

    def pt(i, j):
        if i == 0:
            return (c[0], c[1], c[2] + r)
        if i == rings:
            return (c[0], c[1], c[2] - r)
        th = math.pi * i / rings
        ph = 2.0 * math.pi * (j % segments) / segments
        return (
            c[0] + r * math.sin(th) * math.cos(ph),
            c[1] + r * math.sin(th) * math.sin(ph),
            c[2] + r * math.cos(th),
        )

    for i in range(rings):
        for j in range(segments):
            a, b = pt(i, j), pt(i, j + 1)
            d, e = pt(i + 1, j), pt(i + 1, j + 1)
            if i != 0:
                tris.append((a, b, e))
            if i != rings - 1:
                tris.append((a, e, d))
    return _oriented(tris, c)


def X(x0, x1, r, y=0.0, z=0.0):
    """Cylinder along the link's x axis."""
    return cylinder((x0, y, z), (x1, y, z), r)


def Y(y0, y1, r, x=0.0, z=0.0):
    """Cylinder along the link's y axis."""
    return cylinder((x, y0, z), (x, y1, z), r)


def Z(z0, z1, r, x=0.0, y=0.0):
    """Cylinder along the link's z axis."""
    return cylinder((x, y, z0), (x, y, z1), r)


# ---------------------------------------------------------------------------------------------
# The robots. Each entry: link name -> list of primitives, in that link's frame.


def panda():
    # Link frames at q = 0 (see models/panda.urdf): link1 sits 0.333 m above link0 with z up;
    # joint2 axis = link1 y; upper arm runs along link2 -y and link3 z; elbow offset 0.0825
    # along link3 x; forearm along link4 +y (from x = -0.0825) and link5 -z; the wrist offset
    # 0.088 along link6 x; link7 z points from joint7 to the flange (0.107 m).
    return {
        "panda_link0": [
            Z(0.0, 0.14, 0.10),
            box((-0.17, -0.07, 0.0), (-0.05, 0.07, 0.10)),
        ],
        "panda_link1": [
            Z(-0.19, 0.0, 0.065),
            Y(-0.07, 0.07, 0.065),
        ],
        "panda_link2": [
            Z(-0.07, 0.07, 0.065),
            Y(0.0, -0.17, 0.06),
        ],
        "panda_link3": [
            Z(-0.16, 0.0, 0.06),
            X(0.0, 0.0825, 0.05),
            Y(-0.065, 0.065, 0.06, x=0.0825),
        ],
        "panda_link4": [
            Z(-0.065, 0.065, 0.06),
            X(0.0, -0.0825, 0.05),
            Y(0.0, 0.14, 0.055, x=-0.0825),
        ],
        "panda_link5": [
            Z(-0.245, 0.0, 0.055),
            box((-0.03, -0.05, -0.20), (0.03, 0.05, -0.05)),
        ],
        "panda_link6": [
            Z(-0.06, 0.06, 0.055),
            X(0.0, 0.088, 0.045),
            Y(0.05, -0.02, 0.045, x=0.088),
        ],
        "panda_link7": [
            Z(0.0, 0.10, 0.045),
            Z(0.10, 0.107, 0.0315),
        ],
        "panda_link8": [
            Z(-0.004, 0.0, 0.0315),
        ],
        "panda_hand": [
            box((-0.025, -0.10, 0.0), (0.025, 0.10, 0.066)),
            box((-0.01, 0.008, 0.058), (0.01, 0.026, 0.112)),
            box((-0.01, -0.026, 0.058), (0.01, -0.008, 0.112)),
        ],
        "panda_handle": [
            sphere((0.0, 0.0, 0.0), 0.02),
            Z(-0.045, 0.0, 0.012),
        ],
    }


def scara():
    # scara_link1 frame 0.40 m above the floor; link1 0.40 m along x; link2 0.30 m along x
    # (drawn one level higher, stacked on link1); the quill (scara_link3) is the vertical spline
    # shaft at the end of link2; scara_link4 (tool roll) is 0.15 m below the quill frame and
    # scara_tool a further 0.05 m below.
    return {
        "scara_base": [
            box((-0.15, -0.15, 0.0), (0.15, 0.15, 0.03)),
            Z(0.03, 0.36, 0.10),
        ],
        "scara_link1": [
            Z(-0.04, 0.04, 0.08),
            box((0.0, -0.06, -0.04), (0.40, 0.06, 0.04)),
            Z(-0.04, 0.04, 0.06, x=0.40),
        ],
        "scara_link2": [
            Z(0.04, 0.12, 0.065),
            box((0.0, -0.05, 0.04), (0.30, 0.05, 0.12)),
            Z(0.04, 0.20, 0.055, x=0.30),
        ],
        "scara_link3": [
            Z(-0.15, 0.25, 0.016),
        ],
        "scara_link4": [
            Z(-0.012, 0.0, 0.032),
            Z(-0.05, -0.012, 0.018),
        ],
        "scara_tool": [
            Z(-0.006, 0.006, 0.008),
        ],
    }


def excavator():
    # excavator_base at the ground below the swing axis (x forward, z up); excavator_upper is the
    # slewing upper carriage, frame on the swing axis 1.0 m above ground; the boom pivot is at
    # (0.2, 0, 1.0) in excavator_upper (2.0 m above ground). Boom, stick and bucket frames have
    # x along the link chord (pivot -> next pivot / bucket tip) at q = 0.
    bucket_profile = [(0.3, -0.2), (0.0, 0.0), (0.5, 0.55), (1.1, 0.5), (1.5, 0.0)]
    return {
        "excavator_base": [
            box((-2.2, 0.7, 0.0), (2.2, 1.3, 0.9)),  # left track
            box((-2.2, -1.3, 0.0), (2.2, -0.7, 0.9)),  # right track
            box((-1.0, -0.7, 0.4), (1.0, 0.7, 0.9)),  # car body
            Z(0.9, 1.0, 0.8),  # slewing ring
        ],
        "excavator_upper": [
            box((-2.9, -1.25, 0.05), (-0.3, 1.25, 1.3)),  # engine hood + counterweight
            box((-0.3, -1.25, 0.05), (1.0, 1.25, 0.45)),  # front deck
            box((-0.3, 0.35, 0.45), (1.3, 1.25, 2.0)),  # cab (left of the boom)
            box((-0.2, -0.35, 0.45), (0.5, 0.35, 1.15)),  # boom foot bracket
        ],
        "excavator_boom_link": [
            Y(-0.35, 0.35, 0.3),
            beam((0.0, 0.0, 0.0), (2.9, 0.0, 0.75), 0.7, 0.6),
            beam((2.9, 0.0, 0.75), (5.7, 0.0, 0.0), 0.6, 0.5),
            Y(-0.3, 0.3, 0.28, x=2.9, z=0.75),
            Y(-0.3, 0.3, 0.25, x=5.7),
        ],
        "excavator_stick_link": [
            Y(-0.3, 0.3, 0.25),
            beam((-0.55, 0.0, 0.0), (2.9, 0.0, 0.0), 0.45, 0.55),
            Y(-0.25, 0.25, 0.18, x=2.9),
        ],
        "excavator_bucket_link": [
            Y(-0.25, 0.25, 0.15),
            prism_xz(bucket_profile, 0.56, 0.6),
            prism_xz(bucket_profile, -0.6, -0.56),
            beam((0.0, 0.0, 0.0), (0.5, 0.0, 0.55), 1.2, 0.04),
            beam((0.5, 0.0, 0.55), (1.1, 0.0, 0.5), 1.2, 0.04),
            beam((1.1, 0.0, 0.5), (1.5, 0.0, 0.0), 1.2, 0.04),
        ],
        "excavator_bucket_tip": [
            box((-0.05, -0.55, -0.03), (0.12, 0.55, 0.03)),  # tooth bar at the cutting edge
        ],
    }


def ur16e():
    # Frames from the DH table (models/ur16e.urdf): shoulder_link 0.1807 m above base_link;
    # upper_arm_link / forearm_link have x pointing from the elbow back to the shoulder
    # (a2, a3 < 0) and z along the lift axis, the upper arm tube is drawn at the ~0.176 m
    # shoulder offset and the forearm at ~0.04 m (their difference plus d4 = 0.17415 give the
    # wrist position); wrist_2 is 0.11985 m along wrist_1 -y, wrist_3 (the flange frame,
    # = tool0) 0.11655 m along wrist_2 +y.
    return {
        "base_link": [
            Z(0.0, 0.09, 0.075),
        ],
        "shoulder_link": [
            Z(-0.09, 0.06, 0.075),
            Y(0.06, -0.10, 0.075),
        ],
        "upper_arm_link": [
            Z(0.10, 0.25, 0.075),
            X(0.0, -0.4784, 0.06, z=0.176),
            Z(0.10, 0.25, 0.065, x=-0.4784),
        ],
        "forearm_link": [
            Z(-0.01, 0.10, 0.06),
            X(0.0, -0.36, 0.045, z=0.039),
            Z(0.0, 0.12, 0.045, x=-0.36),
        ],
        "wrist_1_link": [
            Z(-0.055, 0.045, 0.045),
            Y(0.0, -0.075, 0.045),
        ],
        "wrist_2_link": [
            Z(-0.045, 0.045, 0.045),
            Y(0.0, 0.075, 0.045),
        ],
        "wrist_3_link": [
            Z(-0.07, -0.01, 0.045),
            Z(-0.01, 0.0, 0.0315),
        ],
        "tool0": [
            Z(0.0, 0.01, 0.008),
        ],
    }


ROBOTS = {"panda": panda, "scara": scara, "excavator": excavator, "ur16e": ur16e}

# ---------------------------------------------------------------------------------------------
# Binary STL writer.


def stl_bytes(name, tris):
    header = ("HapticTwin make_meshes.py %s" % name).encode("ascii")[:80].ljust(80, b" ")
    out = [header, struct.pack("<I", len(tris))]
    for t in tris:
        n = unit(cross(sub(t[1], t[0]), sub(t[2], t[0])))
        out.append(struct.pack("<12fH", *n, *t[0], *t[1], *t[2], 0))
    return b"".join(out)


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--outdir",
        default=os.path.join(os.path.dirname(here), "meshes"),
        help="output directory (default: <repo>/meshes)",
    )
    parser.add_argument(
        "--check", action="store_true", help="do not write; fail if any file is missing or differs"
    )
    args = parser.parse_args(argv)

    stale = []
    for robot in sorted(ROBOTS):
        links = ROBOTS[robot]()
        rdir = os.path.join(args.outdir, robot)
        if not args.check:
            os.makedirs(rdir, exist_ok=True)
        for link in sorted(links):
            tris = [t for prim in links[link] for t in prim]
            data = stl_bytes("%s/%s" % (robot, link), tris)
            if len(data) >= MAX_BYTES:
                raise SystemExit("%s/%s: %d bytes exceeds the limit" % (robot, link, len(data)))
            path = os.path.join(rdir, link + ".stl")
            if args.check:
                try:
                    with open(path, "rb") as f:
                        same = f.read() == data
                except OSError:
                    same = False
                if not same:
                    stale.append(path)
                continue
            with open(path, "wb") as f:
                f.write(data)
            print("%-45s %5d triangles %7d bytes" % (os.path.relpath(path), len(tris), len(data)))
    if args.check:
        if stale:
            print("out of date:\n  " + "\n  ".join(stale))
            return 1
        print("all meshes up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())
