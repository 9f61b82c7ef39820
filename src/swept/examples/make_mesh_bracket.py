"""Writes mesh-bracket.stl, the part of the built-in example ``mesh-bracket``: an angle
bracket (a 40 x 30 x 6 mm base and a 6 x 30 x 30 mm upright) with a 10 mm hole through
each, built with manifold3d's primitives. Run ``python -m swept.examples.make_mesh_bracket``
to write it again (the test suite checks that the committed file is what this makes)."""

from __future__ import annotations

import sys
from pathlib import Path

import manifold3d
import trimesh

SEGMENTS = 48  # sides of each hole's polygon
HOLE = 5.0  # radius, mm


def bracket() -> trimesh.Trimesh:
    """The bracket, its base on z = 0 from x = 0 to 40, the upright at x in [0, 6]."""
    base = manifold3d.Manifold.cube((40.0, 30.0, 6.0))
    upright = manifold3d.Manifold.cube((6.0, 30.0, 30.0))
    down = manifold3d.Manifold.cylinder(20.0, HOLE, HOLE, SEGMENTS).translate((25.0, 15.0, -5.0))
    across = (
        manifold3d.Manifold.cylinder(20.0, HOLE, HOLE, SEGMENTS)
        .rotate((0.0, 90.0, 0.0))
        .translate((-5.0, 15.0, 19.0))
    )
    part = (base + upright) - down - across
    mesh = part.to_mesh()
    return trimesh.Trimesh(mesh.vert_properties[:, :3], mesh.tri_verts, process=True)


def main(target: str | None = None) -> Path:
    path = Path(target) if target else Path(__file__).with_name("mesh-bracket.stl")
    bracket().export(path)
    return path


if __name__ == "__main__":
    print(main(*sys.argv[1:2]))
