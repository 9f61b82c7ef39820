"""The ``spec_in`` fixture: a mesh and a spec that moves it, in the test's folder."""

from __future__ import annotations

from pathlib import Path

import pytest
import trimesh

from polyhedral.meshes import CUBE, write_spec


@pytest.fixture
def spec_in(tmp_path):
    def make(motions: str, mesh: trimesh.Trimesh = CUBE, extra: str = "") -> Path:
        return write_spec(tmp_path, motions, mesh, extra)

    return make
