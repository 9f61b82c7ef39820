"""Regions cut along a fold known only by numbers (swept.mesh.numeric_folds)."""

import numpy as np
import sympy as sp

import swept
from swept.examples import path as example_path
from swept.mesh.numeric_folds import numeric_regions
from swept.model import Parameter, ParametricEntity, Sweep
from swept.model.motions import Rotation, Translation
from swept.singular import analysis
from swept.singular.budget import OutOfTime

a, b, v = sp.symbols("a b v", real=True)


def test_a_fold_left_to_numbers_is_cut_along_its_zero_curve(monkeypatch):
    """The paper's rotated surface with no time for symbols (its 3-face runs out of time at
    once): its fold is a numeric zero set, the regions are cut along it, and the solid is
    certified with the volume of the closed-form folds' solid (13.3767 against 13.3807
    measured with --budget 0.001: 3e-4)."""
    sweep = swept.load(example_path("paper-rotated-surface"))
    exact = swept.solve(sweep)
    solve_face = analysis._Analyzer.solve_face

    def out_of_time(self, face):
        if len(face.free) == 3:
            raise OutOfTime
        return solve_face(self, face)

    monkeypatch.setattr(analysis._Analyzer, "solve_face", out_of_time)
    numeric = swept.solve(sweep)
    assert any("numeric zero set" in note for note in numeric.notes)
    assert not any("not cut along" in note for note in numeric.notes), numeric.notes
    assert numeric.certified
    assert abs(numeric.volume - exact.volume) <= 1e-3 * exact.volume


def _sweep(motions) -> Sweep:
    """A wavy strip z = sin(3 a) b / 2 over [-1, 1]^2, carried by ``motions`` in v."""
    return Sweep(
        name="strip",
        parameters=(Parameter("a", -1, 1), Parameter("b", -1, 1), Parameter("v", 0, 1)),
        entity=ParametricEntity((a, b, sp.sin(3 * a) * b / 2 + a**2 / 4)),
        motions=motions,
    )


def test_the_walls_are_the_folds_roots_and_det_keeps_its_sign_between():
    """Turned about a line through it, the strip's det x_q is a function of (a, b) alone:
    each slab's walls are zeros of det, and inside each slab det has one sign."""
    sweep = _sweep((Rotation((1, 1, 0), v, (0, 0, sp.Rational(1, 3))),))
    axes = (0, 1, 2)
    regions = numeric_regions(sweep, axes, np.zeros(3))
    assert regions is not None and any(r.slab for r in regions)
    rng = np.random.default_rng(0)
    for region in regions:
        q = region.points(rng.uniform(0, 1, (400, 3)))
        det = np.linalg.det(sweep.evaluate_jacobian(q))
        thick = region.thickness(rng.uniform(0, 1, (400, 3))) > 1e-9
        if thick.any():
            assert (det > 0).all() or (det < 0).all()
        for wall in region.functions:
            others = q[:, [0, 2]]
            at = np.column_stack([others[:, 0], np.full(len(q), 0.5)])
            root = wall(at)[:, 0]
            point = np.column_stack([at[:, 0], root, at[:, 1]])
            jac = sweep.evaluate_jacobian(point)
            scale = np.prod(np.linalg.norm(jac, axis=-2), axis=-1)
            assert (np.abs(np.linalg.det(jac)) <= 1e-9 * scale).all()


def test_a_det_that_changes_along_every_parameter_is_left_uncut():
    """A translation by v^2 is no one-parameter group: det x_q changes with v too, so no
    cut in the plane of (a, b) is offered."""
    sweep = _sweep((Translation((v**2, v, 0)), Rotation((0, 0, 1), v)))
    assert numeric_regions(sweep, (0, 1, 2), np.zeros(3)) is None
