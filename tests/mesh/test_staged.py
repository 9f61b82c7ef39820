"""The solid built stage by stage (swept.mesh.staged): what a user watches while it runs."""

import math

import pytest

import swept
from cases import steiner_zonotope
from swept import pipeline
from swept.errors import BuildError
from swept.singular.analysis import faces

BALL_OVER_A_PARALLELOGRAM = """
name = "ball-parallelogram"
[parameters]
rho = [0, 0.3]
theta = [0, "pi"]
phi = [0, "2*pi"]
s = [0, 1]
t = [0, 1]
[entity]
type = "parametric"
point = ["rho*sin(theta)*cos(phi)", "rho*sin(theta)*sin(phi)", "rho*cos(theta)"]
[[motions]]
type = "translation"
offset = ["s", 0, 0]
[[motions]]
type = "translation"
offset = ["3/10*t", "9/10*t", 0]
"""


def test_each_stage_has_a_bar_that_fills_in_turn():
    """The ball, then its sweep along s, then along t: three bars, each from 0 to its total
    (the last stage's four three-parameter sweeps one by one), and the volume is Steiner's
    of the ball and the parallelogram."""
    calls = []
    result = swept.solve(swept.load(BALL_OVER_A_PARALLELOGRAM), progress=lambda *a: calls.append(a))
    stages = [c for c in calls if c[0].startswith("stage")]
    labels = list(dict.fromkeys(label for label, _, _ in stages))
    assert labels == ["stage 1 of 3 (rho, theta, phi)", "stage 2 of 3 (s)", "stage 3 of 3 (t)"]
    for label in labels:
        steps = [(i, n) for name, i, n in stages if name == label]
        assert steps[0][0] == -1 and steps[-1][0] == steps[-1][1] - 1  # empty, then full
        assert [i for i, _ in steps] == sorted(i for i, _ in steps)
    assert max(n for name, _, n in stages if name == labels[-1]) > 1
    exact = steiner_zonotope([(1.0, 0.0, 0.0), (0.3, 0.9, 0.0)], 0.3)[0]
    assert result.certified
    assert abs(result.volume - exact) <= result.solid.volume_bound


def test_six_parameters_whose_stages_fail_are_refused_at_once(monkeypatch):
    """Where the stages of a sweep of 6 parameters cannot be built, the 160 3-faces of Q
    are not analysed one by one instead (minutes each batch, then a union refused for its
    size): solve refuses in one line, with the stage's reason, before any analysis."""

    def failing(*args, **kwargs):
        raise BuildError("the sweep of S3 has folds with no closed form")

    def never(*args, **kwargs):
        raise AssertionError("the faces of Q were analysed")

    monkeypatch.setattr(pipeline, "staged_solid", failing)
    monkeypatch.setattr(pipeline, "analyze", never)
    spec = BALL_OVER_A_PARALLELOGRAM + '\n[[motions]]\ntype = "translation"\noffset = [0, 0, "w"]\n'
    sweep = swept.loads(spec.replace("t = [0, 1]\n", "t = [0, 1]\nw = [0, 1]\n"))
    assert len(sweep.parameters) == 6
    with pytest.raises(BuildError, match=r"folds with no closed form; the 160 3-faces of Q "):
        swept.solve(sweep)


def test_the_last_stage_takes_folds_known_only_by_numbers(monkeypatch):
    """Where no other way leads to the solid (here: as if five parameters had too many
    3-faces) and there is no time for symbols in the last stage (t), its sweeps' folds are
    numeric zero sets: their regions are cut by numbers (swept.mesh.numeric_folds), their
    strata are numeric ones of the whole map, and the volume is still Steiner's. A
    stratum with a root found by numbers (closed_form false, no samples) is a surface
    like the others."""
    from dataclasses import replace

    from swept.mesh import staged
    from swept.singular import analysis
    from swept.singular.budget import OutOfTime

    solve_face, analyze = analysis._Analyzer.solve_face, staged.analyze

    def out_of_time(self, face):
        if self.sweep.parameters[-1].name == "t" and len(face.free) == 3:
            raise OutOfTime
        return solve_face(self, face)

    def numeric_root(sub, budget, diagonal=None):
        found = analyze(sub, budget, diagonal=diagonal)
        if sub.parameters[-1].name != "t":
            return found
        strata = list(found.strata)
        kept = next(i for i, s in enumerate(strata) if "t" not in map(str, s.fixed))
        strata[kept] = replace(strata[kept], closed_form=False)  # as if its root were numeric
        return replace(found, strata=tuple(strata))

    monkeypatch.setattr(analysis._Analyzer, "solve_face", out_of_time)
    monkeypatch.setattr(staged, "analyze", numeric_root)
    monkeypatch.setattr(pipeline, "ALL_FACES", 4)  # five parameters: no fallback to all faces
    result = swept.solve(swept.load(BALL_OVER_A_PARALLELOGRAM))
    numeric = [s for s in result.strata if s.samples is not None]
    assert numeric and all(s.samples[0].shape[1] == 5 and s.kind == "mixed" for s in numeric)
    assert any(not s.closed_form and s.samples is None for s in result.strata)
    exact = steiner_zonotope([(1.0, 0.0, 0.0), (0.3, 0.9, 0.0)], 0.3)[0]
    assert result.certified
    assert abs(result.volume - exact) <= result.solid.volume_bound


def test_a_stage_before_the_last_tries_again_with_more_time(monkeypatch):
    """Where no other way leads to the solid, a sweep of a stage before the last whose
    folds did not come out in closed form in the budget is analysed once more with ten
    times the budget (its strata are swept again, as surfaces): here the first try of the
    first stage (the ball, by phi) and of every sweep by s comes back with a face left to
    numbers."""
    from dataclasses import replace

    from swept.mesh import staged

    analyze, budgets = staged.analyze, []

    def slow_first(sub, budget, diagonal=None):
        analysis = analyze(sub, budget, diagonal=diagonal)
        if sub.parameters[-1].name in ("phi", "s"):
            budgets.append(budget)
            if budget < staged.RETRY * 3.0:
                (face,) = faces(sub.parameters, 3)
                return replace(analysis, unfolded=(face,))
        return analysis

    monkeypatch.setattr(staged, "analyze", slow_first)
    monkeypatch.setattr(pipeline, "ALL_FACES", 4)  # five parameters: no fallback to all faces
    result = swept.solve(swept.load(BALL_OVER_A_PARALLELOGRAM), budget=3.0)
    assert budgets and set(budgets) == {3.0, staged.RETRY * 3.0}
    exact = steiner_zonotope([(1.0, 0.0, 0.0), (0.3, 0.9, 0.0)], 0.3)[0]
    assert result.certified
    assert abs(result.volume - exact) <= result.solid.volume_bound


BALL_ALONG_A_TURNING_ARM = (
    BALL_OVER_A_PARALLELOGRAM.replace("ball-parallelogram", "ball-arm")
    .replace("t = [0, 1]", 't = [0, "pi/2"]')
    .replace(
        'type = "translation"\noffset = ["3/10*t", "9/10*t", 0]',
        'type = "rotation"\naxis = [0, 0, 1]\nangle = "t"',
    )
)


def test_the_last_stage_leaves_out_a_sweep_of_no_volume():
    """The ball slides out along x, then turns a quarter about z: the ball's sphere at s = 0
    is centred on the turning axis, so its sweep by t is a surface (|det x_q| = 0), left
    out before any analysis, and the volume is still Steiner's for the quarter disk of
    radius 1 grown by 0.3: 2 r A + (pi / 2) L r^2 + (4 / 3) pi r^3."""
    r, area, perimeter = 0.3, math.pi / 4, 2 + math.pi / 2
    exact = 2 * r * area + math.pi / 2 * perimeter * r**2 + 4 / 3 * math.pi * r**3
    result = swept.solve(swept.loads(BALL_ALONG_A_TURNING_ARM))
    (note,) = [n for n in result.notes if "sweeps left out" in n]
    assert note.startswith("stage 3: 1 of 4 sweeps left out")
    assert result.certified
    assert abs(result.volume - exact) <= result.solid.volume_bound
    assert float(note.split("at most ")[1].split()[0]) < 1e-12  # nothing of volume


SPHERE_TURNED_THEN_SLID = """
name = "sphere-turned-then-slid"
[parameters]
theta = [0, "pi"]
phi = [0, "2*pi"]
q = [0, "pi/2"]
w = [0, "pi/3"]
t = [0, 0.5]
[entity]
type = "parametric"
point = ["0.4*sin(theta)*cos(phi)", "0.4*sin(theta)*sin(phi)", "0.4*cos(theta)"]
[[motions]]
type = "rotation"
axis = [1, 0, 0]
angle = "q"
[[motions]]
type = "rotation"
axis = [0, 0, 1]
angle = "w"
[[motions]]
type = "translation"
offset = ["t", 0, 0]
"""


def test_a_surface_before_the_last_stage_leaves_its_repeats_out_of_the_union():
    """A sphere turned about its centre twice is still the sphere: both stages before the
    last are surfaces, so the last has no solid whose area lays its layer, and the
    sphere's strata all sweep the same shell along x. The layer lies over a ball of the
    largest piece's volume; the repeats are left out, and the volume is the capsule's
    less the lens of the two end balls (no point is nearer both ends than r):
    pi r^2 L + 4/3 pi r^3 - pi (4 r + L)(2 r - L)^2 / 12."""
    r, length = 0.4, 0.5
    lens = math.pi * (4 * r + length) * (2 * r - length) ** 2 / 12
    exact = math.pi * r**2 * length + 4 / 3 * math.pi * r**3 - lens
    result = swept.solve(swept.loads(SPHERE_TURNED_THEN_SLID))
    assert any(n.startswith("built in stages: a surface of theta, phi, q") for n in result.notes)
    assert any(n.startswith("stage 3:") and "pieces left out" in n for n in result.notes)
    assert not any("no interior" in n for n in result.notes)  # the stage was, not the solid
    assert result.certified
    assert abs(result.volume - exact) <= result.solid.volume_bound


def test_sweeps_are_left_out_smallest_first_within_the_budget():
    """Their bounds add up to at most the budget; one that is not finite never is."""
    from swept.mesh import staged

    bounds = [0.3, 0.1, math.inf, 0.15, 0.0]
    chosen, held = staged._negligible(bounds, 0.3)
    assert chosen == {1, 3, 4} and held == pytest.approx(0.25)
    assert staged._negligible(bounds, 0.0) == ({4}, 0.0)


def test_a_volume_bound_is_infinite_where_the_map_is_not_finite():
    """sqrt(u - 1/2) has no value on half of the box (a stratum's point may hold such a
    root): no bound, so never left out."""
    import sympy as sp

    from swept.mesh.staged import image_volume
    from swept.model import Parameter, ParametricEntity, Sweep

    u, v, w = sp.symbols("u v w", real=True)
    sweep = Sweep(
        name="root",
        parameters=tuple(Parameter(p.name, 0, 1) for p in (u, v, w)),
        entity=ParametricEntity((u, v, w * sp.sqrt(u - sp.Rational(1, 2)))),
        motions=(),
    )
    assert math.isinf(image_volume(sweep))
