"""Writes the link meshes of the built-in example ``arm-links-trajectory``: a static column
(arm-base.stl), a shoulder housing turning with joint 1 (arm-shoulder.stl), an upper arm
(arm-upper.stl) and a forearm (arm-forearm.stl), boxes from manifold3d's primitives, each
in the coordinates of the DH frame it rides (link i: after rows 1..i; the links of a row
with a = L run from x = -L to the frame's origin). Run
``python -m swept.examples.make_arm_links`` to write them again (the test suite checks that
the committed files are what this makes)."""

from __future__ import annotations

import sys
from pathlib import Path

import manifold3d
import trimesh

# name -> (lower corner, upper corner), metres, in the frame the link rides
BOXES = {
    "arm-base": ((-0.1, -0.1, 0.0), (0.1, 0.1, 0.3)),  # frame 0: the column, z up to 0.3
    "arm-shoulder": ((-0.08, -0.1, -0.08), (0.08, 0.06, 0.08)),  # frame 1: y up, z the axis
    "arm-upper": ((-0.55, -0.04, -0.05), (0.05, 0.04, 0.05)),  # frame 2: a = 0.5
    "arm-forearm": ((-0.45, -0.03, -0.03), (0.04, 0.03, 0.03)),  # frame 3: a = 0.4
}


def box(lower, upper) -> trimesh.Trimesh:
    """The box between two corners, as manifold3d makes it (12 triangles)."""
    size = [b - a for a, b in zip(lower, upper)]
    mesh = manifold3d.Manifold.cube(size).translate(lower).to_mesh()
    return trimesh.Trimesh(mesh.vert_properties[:, :3], mesh.tri_verts, process=True)


def links() -> dict[str, trimesh.Trimesh]:
    return {name: box(*corners) for name, corners in BOXES.items()}


def main(folder: str | None = None) -> list[Path]:
    target = Path(folder) if folder else Path(__file__).parent
    written = []
    for name, mesh in links().items():
        path = target / f"{name}.stl"
        mesh.export(path)
        written.append(path)
    return written


if __name__ == "__main__":
    print(*main(*sys.argv[1:2]), sep="\n")
