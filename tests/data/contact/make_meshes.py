#!/usr/bin/env python3
"""Writes the contact tests' mesh files into meshes/ (run from anywhere; committed output).

box.stl      ASCII STL, 0.2 x 0.1 x 0.05 m box centred at the origin, 12 facets (each vertex
             repeated per facet, as STL does: the loader must merge them).
open_box.stl the same box with its last facet missing (an open mesh).
sphere.stl   binary STL, radius 0.05 m, icosahedron subdivided twice (320 facets), projected.
box.dae      COLLADA, the same box written in millimetres with <unit meter="0.001"/>, Z_UP.
sphere.dae   COLLADA, the same sphere as sphere.stl, in metres, two <geometry> nodes (two halves
             of the faces) so that vertices must be merged across meshes.
"""
import math
import os
import struct

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "meshes")


def box(sx, sy, sz):
    hx, hy, hz = sx / 2, sy / 2, sz / 2
    v = [(x, y, z) for z in (-hz, hz) for y in (-hy, hy) for x in (-hx, hx)]
    # index = x + 2 y + 4 z (bits); faces counter-clockwise seen from outside
    f = [(0, 2, 3), (0, 3, 1), (4, 5, 7), (4, 7, 6), (0, 1, 5), (0, 5, 4),
         (2, 6, 7), (2, 7, 3), (0, 4, 6), (0, 6, 2), (1, 3, 7), (1, 7, 5)]
    return v, f


def icosphere(r, levels):
    g = (1 + math.sqrt(5)) / 2
    v = [(-1, g, 0), (1, g, 0), (-1, -g, 0), (1, -g, 0), (0, -1, g), (0, 1, g),
         (0, -1, -g), (0, 1, -g), (g, 0, -1), (g, 0, 1), (-g, 0, -1), (-g, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    norm = lambda p: tuple(c / math.sqrt(sum(x * x for x in p)) for c in p)
    v = [norm(p) for p in v]
    for _ in range(levels):
        mid = {}

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                mid[key] = len(v)
                v.append(norm(tuple((v[a][k] + v[b][k]) / 2 for k in range(3))))
            return mid[key]

        nf = []
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            nf += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        f = nf
    return [tuple(r * c for c in p) for p in v], f


def normal(v, f):
    a, b, c = (v[i] for i in f)
    u = [b[k] - a[k] for k in range(3)]
    w = [c[k] - a[k] for k in range(3)]
    n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
    s = math.sqrt(sum(x * x for x in n))
    return tuple(x / s for x in n)


def ascii_stl(path, v, faces):
    with open(path, "w") as out:
        out.write("solid box\n")
        for f in faces:
            out.write("  facet normal %.9g %.9g %.9g\n    outer loop\n" % normal(v, f))
            for i in f:
                out.write("      vertex %.9g %.9g %.9g\n" % v[i])
            out.write("    endloop\n  endfacet\n")
        out.write("endsolid box\n")


def binary_stl(path, v, faces):
    with open(path, "wb") as out:
        out.write(b"haptictwin contact test sphere".ljust(80, b" "))
        out.write(struct.pack("<I", len(faces)))
        for f in faces:
            out.write(struct.pack("<3f", *normal(v, f)))
            for i in f:
                out.write(struct.pack("<3f", *v[i]))
            out.write(b"\0\0")


def dae(path, v, face_groups, unit_meter, scale):
    geoms, nodes = [], []
    for gi, faces in enumerate(face_groups):
        gid = "g%d" % gi
        pos = " ".join("%.9g" % (c * scale) for p in v for c in p)
        idx = " ".join(str(i) for f in faces for i in f)
        geoms.append(f"""    <geometry id="{gid}" name="{gid}">
      <mesh>
        <source id="{gid}-pos">
          <float_array id="{gid}-pos-array" count="{3 * len(v)}">{pos}</float_array>
          <technique_common>
            <accessor source="#{gid}-pos-array" count="{len(v)}" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="{gid}-vtx"><input semantic="POSITION" source="#{gid}-pos"/></vertices>
        <triangles count="{len(faces)}">
          <input semantic="VERTEX" source="#{gid}-vtx" offset="0"/>
          <p>{idx}</p>
        </triangles>
      </mesh>
    </geometry>""")
        nodes.append(f"""      <node id="n{gi}" name="n{gi}"><instance_geometry url="#{gid}"/></node>""")
    with open(path, "w") as out:
        out.write(f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <unit name="unit" meter="{unit_meter}"/>
    <up_axis>Z_UP</up_axis>
  </asset>
  <library_geometries>
{chr(10).join(geoms)}
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
{chr(10).join(nodes)}
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
""")


def main():
    os.makedirs(HERE, exist_ok=True)
    bv, bf = box(0.2, 0.1, 0.05)
    ascii_stl(os.path.join(HERE, "box.stl"), bv, bf)
    ascii_stl(os.path.join(HERE, "open_box.stl"), bv, bf[:-1])
    dae(os.path.join(HERE, "box.dae"), bv, [bf], "0.001", 1000.0)
    sv, sf = icosphere(0.05, 2)
    binary_stl(os.path.join(HERE, "sphere.stl"), sv, sf)
    half = len(sf) // 2
    dae(os.path.join(HERE, "sphere.dae"), sv, [sf[:half], sf[half:]], "1", 1.0)


if __name__ == "__main__":
    main()
