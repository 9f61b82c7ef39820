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


def test_a_piece_on_the_union_but_for_a_sliver_is_left_out_within_the_budget():
    """A unit box, the same box shifted by 1e-3 (it adds 1e-3 of volume: 0.1 % of its
    own) and a box apart: the shifted one is left out while the budget holds its sliver,
    the one apart never (it adds all of itself)."""
    from swept.mesh.solid import union_leaving_out

    box = trimesh.creation.box()
    shifted = box.copy().apply_translation([1e-3, 0, 0])
    apart = box.copy().apply_translation([3, 0, 0])
    empty = trimesh.Trimesh()
    union, kept, left = union_leaving_out([box, empty, shifted, apart], budget=2e-3, thin=0.01)
    assert kept == [0, 3] and left == pytest.approx(1e-3)
    assert union.volume == pytest.approx(2.0)
    union, kept, left = union_leaving_out([box, shifted, apart], budget=5e-4, thin=0.01)
    assert kept == [0, 1, 2] and left == 0.0
    assert union.volume == pytest.approx(2.001)


def test_a_piece_that_adds_a_small_share_as_a_lump_is_kept():
    """A bar 100 long and the same bar shifted by 1 along it: the shift adds 1 % of its
    volume, but as a unit cube (2 V / A = 1/3, not a sliver), so it stays whatever the
    budget; shifted by 1e-3 it adds a sliver 1e-3 thick, which is left out."""
    from swept.mesh.solid import union_leaving_out

    bar = trimesh.creation.box(extents=[100, 1, 1])
    lump = bar.copy().apply_translation([1, 0, 0])
    union, kept, left = union_leaving_out([bar, lump], budget=10.0, thin=0.01)
    assert kept == [0, 1] and left == 0.0 and union.volume == pytest.approx(101.0)
    sliver = bar.copy().apply_translation([1e-3, 0, 0])
    union, kept, left = union_leaving_out([bar, sliver], budget=10.0, thin=0.01)
    assert kept == [0] and left == pytest.approx(1e-3)


def test_slivers_are_judged_part_by_part_as_manifold3d_decomposes_them():
    """Each connected part's 2 V / A against ``thin``, as ``Manifold.decompose`` gives the
    parts (a solid each, too slow for thousands of slivers): two slabs 1e-3 thick are
    slivers; beside a unit cube they are not; a thin hollow shell is two surfaces, its
    outer one a whole box."""
    from swept.mesh.manifold import _slivers

    def box(extents, at):
        mesh = trimesh.creation.box(extents=extents).apply_translation(at)
        return solid_of(mesh.vertices, mesh.faces, "a box")

    slabs = unite([box([1, 1, 1e-3], [0, 0, 0]), box([1, 1, 1e-3], [3, 0, 0])])
    cube = box([1, 1, 1], [0, 3, 0])
    shell = box([1, 1, 1], [0, 0, 0]) - box([0.998, 0.998, 0.998], [0, 0, 0])
    for solid, thin in [(slabs, 0.01), (unite([slabs, cube]), 0.01), (shell, 0.01), (slabs, 1e-4)]:
        reference = all(2 * p.volume() <= thin * p.surface_area() for p in solid.decompose())
        assert _slivers(solid, thin) == reference
    assert _slivers(slabs, 0.01) and not _slivers(unite([slabs, cube]), 0.01)
