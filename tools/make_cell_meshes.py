#!/usr/bin/env python3
"""Generate the mesh obstacles of the example work cell (examples/cell.urdf) and the test meshes
of tests/test_contact_scene_meshes.cpp.

The cell's two mesh parts, each authored in its own frame with its base on z = 0 (m):
  examples/meshes/cell/locator.stl   a hexagonal locating puck (binary STL), 0.04 m across the
                                     corners' radius, 0.03 m high
  examples/meshes/cell/stop_block.dae  a chamfered stop block (COLLADA), 0.10 x 0.06 x 0.05 m
                                     with 0.015 m chamfers along its top edges
The test meshes: the same 0.2 x 0.2 x 0.1 m box (centred on the origin) as binary STL and as
COLLADA, and a sphere of radius 0.05 m (a UV sphere, 48 segments, 24 rings) as binary STL:
  tests/data/contact_scene/box.stl, box.dae, sphere.stl

The primitives (and the STL writer) are tools/make_meshes.py's; every solid is convex and closed,
its facets oriented outwards. Standard library only, deterministic output:
    /usr/bin/python3 tools/make_cell_meshes.py           # (re)write the files
    /usr/bin/python3 tools/make_cell_meshes.py --check   # exit 1 if a file on disk differs
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_meshes import _hull_from_rings, box, cylinder, sphere, stl_bytes  # noqa: E402


def locator():
    return cylinder((0.0, 0.0, 0.0), (0.0, 0.0, 0.03), 0.04, segments=6)


def stop_block():
    """Octagonal profile in x-z (a 0.10 x 0.05 rectangle with its top corners chamfered by
    0.015 m), extruded over y in [-0.03, 0.03]."""
    x, z, c = 0.05, 0.05, 0.015
    profile = [(-x, 0.0), (x, 0.0), (x, z - c), (x - c, z), (-x + c, z), (-x, z - c)]
    ring0 = [(px, -0.03, pz) for px, pz in profile]
    ring1 = [(px, 0.03, pz) for px, pz in profile]
    return _hull_from_rings(ring0, ring1)


def test_box():
    return box((-0.1, -0.1, -0.05), (0.1, 0.1, 0.05))


def test_sphere():
    return sphere((0.0, 0.0, 0.0), 0.05, segments=48, rings=24)


def dae_bytes(name, tris):
    """A COLLADA 1.4.1 document with one triangle mesh (metres, identity node transform). Each
    vertex is written once per triangle; assimp joins identical vertices on reading."""
    positions = " ".join("%.9g %.9g %.9g" % p for t in tris for p in t)
    indices = " ".join(str(i) for i in range(3 * len(tris)))
    text = """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor><authoring_tool>HapticTwin make_cell_meshes.py {name}</authoring_tool></contributor>
    <unit name="meter" meter="1"/>
    <up_axis>Z_UP</up_axis>
  </asset>
  <library_geometries>
    <geometry id="mesh" name="{name}">
      <mesh>
        <source id="mesh-positions">
          <float_array id="mesh-positions-array" count="{nfloat}">{positions}</float_array>
          <technique_common>
            <accessor source="#mesh-positions-array" count="{nvert}" stride="3">
              <param name="X" type="float"/>
              <param name="Y" type="float"/>
              <param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="mesh-vertices">
          <input semantic="POSITION" source="#mesh-positions"/>
        </vertices>
        <triangles count="{ntri}">
          <input semantic="VERTEX" source="#mesh-vertices" offset="0"/>
          <p>{indices}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="part" name="part">
        <instance_geometry url="#mesh"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene>
    <instance_visual_scene url="#scene"/>
  </scene>
</COLLADA>
""".format(
        name=name,
        nfloat=9 * len(tris),
        nvert=3 * len(tris),
        ntri=len(tris),
        positions=positions,
        indices=indices,
    )
    return text.encode("ascii")


# (path relative to the repository, writer, solid)
FILES = [
    ("examples/meshes/cell/locator.stl", stl_bytes, locator),
    ("examples/meshes/cell/stop_block.dae", dae_bytes, stop_block),
    ("tests/data/contact_scene/box.stl", stl_bytes, test_box),
    ("tests/data/contact_scene/box.dae", dae_bytes, test_box),
    ("tests/data/contact_scene/sphere.stl", stl_bytes, test_sphere),
]


def on_disk(path):
    """The file's bytes, or None when it cannot be read."""
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError:
        return None


def main(argv=None):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--check", action="store_true", help="do not write; fail if any file is missing or differs"
    )
    args = parser.parse_args(argv)
    made = [(rel, solid()) for rel, _, solid in FILES]
    data = {rel: writer(os.path.basename(rel), tris) for (rel, writer, _), (_, tris) in zip(FILES, made)}
    if args.check:
        stale = [rel for rel in data if on_disk(os.path.join(root, rel)) != data[rel]]
        print("out of date:\n  " + "\n  ".join(stale) if stale else "all cell meshes up to date")
        return 1 if stale else 0
    for rel, tris in made:
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(data[rel])
        print("%-40s %5d triangles %7d bytes" % (rel, len(tris), len(data[rel])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
