"""The manifold3d round trip: a closed mesh goes through, anything else is a BuildError
(manifold3d alone would return an empty solid, and a union would drop it unseen)."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from swept.errors import BuildError
from swept.mesh.manifold import arrays_of, solid_of, trimesh_of, unite


def test_a_closed_mesh_goes_through_with_its_properties():
    box = trimesh.creation.box()
    carried = np.hstack([box.vertices, np.arange(len(box.vertices))[:, None]])
    solid = solid_of(carried, box.faces, "the box")
    assert solid.volume() == pytest.approx(1.0)
    vertices, faces = arrays_of(solid)
    assert vertices.shape[1] == 4 and faces.dtype == np.int64
    assert trimesh_of(
        unite([solid, solid_of(box.vertices + 0.5, box.faces, "moved")])
    ).is_watertight


def test_an_open_mesh_is_a_build_error_naming_it():
    box = trimesh.creation.box()
    with pytest.raises(BuildError, match="the lid is not a closed manifold mesh"):
        solid_of(box.vertices, box.faces[:-1], "the lid")
