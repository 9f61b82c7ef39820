"""The Jacobian rank-deficiency analysis (docs/method.md §3): faces of Q -> strata.

For every face F of the box (some parameters at limits, the rest free):
- dim F = 2: the face itself is a stratum (dropped if its image is a curve or a point);
- dim F >= 3: the set where every 3x3 minor of the Jacobian in F's free parameters
  vanishes. The minors are computed once for the whole map, made polynomial in
  c_i = cos, s_i = sin (modulo c_i^2 + s_i^2 = 1) and factored; a face only substitutes its
  limits. Their common zero set is a case split over one factor of each minor, solved
  exactly (:mod:`swept.singular.roots`); within the time budget, or else numerically.
Pieces with more than two free parameters are stratified further (A.6) by their own
limits; equal pieces are merged.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
import sympy as sp

from swept.lambdified import vectorise
from swept.model import Parameter, Sweep
from swept.singular.budget import OutOfTime, time_limit
from swept.singular.completeness import rank_drop_points, unexplained
from swept.singular.equations import stratum_equations
from swept.singular.group import group_parameter
from swept.singular.numeric import determinant_zero_set
from swept.singular.polyform import PolyForm, on_constant_circles
from swept.singular.roots import Unresolved, solve_factor
from swept.singular.stratum import Kind, Stratum

Minor = tuple[sp.Expr, ...] | None  # factors; () for a nonzero constant, None for zero
Assignment = dict[sp.Symbol, sp.Expr]

ZERO_TOL = 1e-9
RANK_DROP = 0.02  # sigma_3 / sigma_1 below this at a numeric zero set's vertex: singular
WIDTH = 80  # characters of an expression a note prints, at most


@dataclass(frozen=True)
class Face:
    """Parameters at limits (``fixed``) and the ones left free, in sweep order."""

    fixed: Assignment
    free: tuple[sp.Symbol, ...]


@dataclass(frozen=True)
class Candidate:
    """A piece before merging: what a face and its rank condition gave."""

    kind: Kind
    fixed: Assignment
    free: tuple[sp.Symbol, ...]
    condition: str
    face: tuple[sp.Symbol, ...]
    solved: tuple[sp.Symbol, ...] = ()


@dataclass(frozen=True)
class Fold:
    """det x_q = 0 on a 3-face of Q: ``parameter = value`` (constant, or a closed-form
    function of the face's other two parameters), kept even where its image is only a
    curve: the map still folds there, and the solid is built from the two sides."""

    face: Face
    parameter: sp.Symbol
    value: sp.Expr


@dataclass(frozen=True)
class Analysis:
    strata: tuple[Stratum, ...]
    notes: tuple[str, ...]
    folds: tuple[Fold, ...] = ()
    unfolded: tuple[Face, ...] = ()  # 3-faces whose det zero set has no closed form


def faces(params: tuple[Parameter, ...], dimension: int) -> list[Face]:
    """The C(N, d) 2^(N-d) faces of the box of ``params`` of the given dimension."""
    out = []
    for free_idx in itertools.combinations(range(len(params)), dimension):
        fixed_params = [p for i, p in enumerate(params) if i not in free_idx]
        for limits in itertools.product((0, 1), repeat=len(fixed_params)):
            fixed = {p.symbol: (p.lower, p.upper)[side] for p, side in zip(fixed_params, limits)}
            out.append(Face(fixed, tuple(params[i].symbol for i in free_idx)))
    return out


def analyze(
    sweep: Sweep, budget: float = 3.0, progress=None, diagonal: float | None = None
) -> Analysis:
    """All candidate boundary strata of x(Q). ``budget``: symbolic seconds per face;
    ``diagonal``: the length under which an image is a point (x(Q)'s bounding diagonal)."""
    return _Analyzer(sweep, budget, diagonal).run(progress)


class _Analyzer:
    def __init__(self, sweep: Sweep, budget: float, diagonal: float | None = None):
        self.sweep = sweep
        self.budget = budget
        self.diagonal = diagonal  # the scale of "a point, not a surface"; x(Q)'s by default
        self.form = PolyForm.of(list(sweep.point), sweep.symbols)
        self.bounds = {p.symbol: (p.lower, p.upper) for p in sweep.parameters}
        self.minors: dict[tuple[sp.Symbol, ...], Minor] = {}
        self.notes: list[str] = []
        # (solved so far, parameters left free, the factor no closed form came for, why:
        # the note's clause after its subject, "has no closed form in the time allowed ...")
        self.unresolved: list[tuple[Assignment, tuple, sp.Expr | None, str]] = []
        self.rng = np.random.default_rng(1)

    # -- the minors, once for the whole map --------------------------------------------

    def minor(self, columns: tuple[sp.Symbol, ...]) -> Minor:
        if columns not in self.minors:
            self.minors[columns] = self._factor_minor(columns)
        return self.minors[columns]

    @cached_property
    def _jacobian(self) -> dict[sp.Symbol, list[sp.Expr]]:
        """Columns of x_q in the generators, differentiated there (no trig expansion of
        determinants)."""
        rows = self.form.jacobian(list(self.sweep.point))
        return {q: list(column) for q, column in zip(self.sweep.symbols, zip(*rows))}

    def _factor_minor(self, columns: tuple[sp.Symbol, ...]) -> Minor:
        block = sp.Matrix([self._jacobian[q] for q in columns]).T
        steady = group_parameter(self.sweep, columns)  # the minor is the same for all of it
        if steady is not None:
            block = block.xreplace(self.form.values({steady: sp.Integer(0)}))
        numerator = self.form.reduce(block.det(method="berkowitz"))
        if numerator == 0:
            return None
        try:
            with time_limit(self.budget):
                return self.form.factors(numerator)
        except OutOfTime:
            return (numerator,)

    # -- faces ------------------------------------------------------------------------

    def run(self, progress=None) -> Analysis:
        candidates: list[Candidate] = []
        numeric: list[Stratum] = []
        folds: list[Fold] = []
        unfolded: list[Face] = []
        n = len(self.sweep.parameters)
        all_faces = [f for d in range(2, n + 1) for f in faces(self.sweep.parameters, d)]
        for index, face in enumerate(all_faces):
            if progress:
                progress(index, len(all_faces))
            if len(face.free) == 2:
                candidates.append(
                    Candidate("face", face.fixed, face.free, _limits_text(face.fixed), face.free)
                )
                continue
            kind: Kind = "interior" if not face.fixed else "mixed"
            self.unresolved = []
            try:
                with time_limit(self.budget):
                    branches = self.solve_face(face)
            except OutOfTime:
                late = f"has no closed form in the time allowed (symbolic budget {self.budget:g} s)"
                branches, self.unresolved = [], [({}, face.free, None, late)]
            if len(face.free) == 3:
                mine = [Fold(face, *next(iter(a.items()))) for a, _ in branches if len(a) == 1]
                folds += mine
                whole = any(not a for a, _ in branches)  # det vanishes on all of the face
                if not self.unresolved and not whole and self.minor(face.free) is not None:
                    self.complete(face, mine)
            uncut = False  # a zero set left to numbers on this face, not cut along
            for assignment, free, factor, reason in self.unresolved:
                if len(free) == 3 and (factor is not None or not assignment):
                    stratum = self.numeric_stratum(face, kind, factor, assignment, free)
                    assert stratum.samples is not None  # a numeric stratum has its samples
                    if not len(stratum.samples[1]):
                        continue  # an empty zero set: nothing meshed, nothing to say
                    numeric.append(stratum)
                    zeros = "it is" if factor is None else "that factor's zeros are"
                    outcome = f"{zeros} meshed as a numeric zero set"
                else:
                    outcome = (
                        "it is not meshed (numeric zero sets take three free parameters, "
                        f"not {len(free)}): strata may be missing there"
                    )
                uncut = True
                self.notes.append(_unresolved_note(face, assignment, reason, outcome))
            if uncut and len(face.free) == 3:
                unfolded.append(face)
            for assignment, free in branches:
                condition = _condition_text(face, assignment)
                fixed = {**face.fixed, **assignment}
                for sub_fixed, sub_free in self.stratify(fixed, free):
                    extra = "" if sub_free == free else "; further stratified (A.6)"
                    candidates.append(
                        Candidate(
                            kind,
                            sub_fixed,
                            sub_free,
                            condition + extra,
                            face.free,
                            tuple(assignment),
                        )
                    )
        strata = _renumber(self.build(candidates) + numeric)
        if self.sweep.domain is not None:
            strata = [replace(s, equations=stratum_equations(s, self.budget)) for s in strata]
        return Analysis(tuple(strata), tuple(self.notes), tuple(folds), tuple(unfolded))

    def complete(self, face: Face, folds: list[Fold]) -> None:
        """Newton's rank-deficient points of the face must lie on its closed-form folds
        (swept.singular.completeness); where some do not, the face is left to numbers."""
        points = rank_drop_points(self.sweep, face.fixed, face.free)
        missed = int(unexplained(self.sweep, points, folds).sum())
        if missed:
            reason = (
                f"is incomplete in closed form: {missed} of {len(points)} points where "
                "Newton's method found det x_q = 0 lie on no closed-form fold"
            )
            self.unresolved.append(({}, face.free, None, reason))

    def solve_face(self, face: Face) -> list[tuple[Assignment, tuple[sp.Symbol, ...]]]:
        values = self.form.values(face.fixed)
        systems = []
        for columns in itertools.combinations(face.free, 3):
            minor = self.minor(columns)
            if minor is None:
                continue
            systems.append(self.refactor(f.xreplace(values) for f in minor))
        return self.split(systems, {}, face.free)

    def split(self, systems, assignment: Assignment, free: tuple[sp.Symbol, ...]):
        """Case split: the common zeros of the minors, one factor of each at a time."""
        live_systems = []
        for factors in systems:
            states = [self.state(f, assignment, free) for f in factors]
            if "zero" in states:
                continue
            live = [f for f, s in zip(factors, states) if s == "open"]
            if not live:
                return []
            live_systems.append(live)
        if not live_systems:
            return [(assignment, free)]
        if len(free) <= 2:
            return []  # a further condition cuts the surface down to a curve
        functional = {q for q, v in assignment.items() if v.free_symbols}
        values = self.form.values({q: v for q, v in assignment.items() if q not in functional})
        live_systems = [self.refactor(f.xreplace(values) for f in fs) for fs in live_systems]
        solvable = [
            fs
            for fs in live_systems
            if not any(self.form.parameters_in(f) & functional for f in fs)
        ]
        if not solvable:
            factor = live_systems[0][0]
            curved = f"leaves its factor {self.text(factor)} with no closed form along that branch"
            self.unresolved.append((assignment, free, factor, curved))
            return []
        pick = min(solvable, key=self.difficulty)
        rest = [s for s in live_systems if s is not pick]
        out = []
        for factor in pick:
            try:
                roots = solve_factor(factor, list(free), self.form, self.bounds)
            except Unresolved as exc:
                why = f"has no closed form for its factor {self.text(factor)}: {exc}"
                self.unresolved.append((assignment, free, factor, why))
                continue
            for root in roots:
                if root.value.free_symbols and not self.reachable(root, free):
                    continue  # a curved solution that never enters the parameter's bounds
                sub = {q: v.xreplace({root.parameter: root.value}) for q, v in assignment.items()}
                sub[root.parameter] = root.value
                out += self.split(rest, sub, tuple(q for q in free if q != root.parameter))
        return out

    def text(self, factor: sp.Expr) -> str:
        """A factor for a note: in the parameters' sines and cosines (not the generators
        c_q, s_q), cut to WIDTH characters."""
        return short(self.form.to_expr(factor))

    def difficulty(self, factors: list[sp.Expr]) -> tuple[int, int, int]:
        """Solve first the minors whose factors give constants, then the smallest."""
        curved = sum(len(self.form.parameters_in(f)) > 1 for f in factors)
        return curved, len(factors), sum(sp.count_ops(f) for f in factors)

    def refactor(self, factors) -> list[sp.Expr]:
        """Factors again after substituting values: a factor may split at a special value."""
        out: list[sp.Expr] = []
        for f in factors:
            f = on_constant_circles(sp.expand(f))
            if f == 0:
                return [f]  # a factor vanishing here: so does the minor, on all of it
            out += [g for g in self.form.factors(f) if g not in out]
        return out

    def state(self, factor: sp.Expr, assignment: Assignment, free) -> str:
        """'zero' (vanishes on the whole branch), 'nonzero' (nowhere) or 'open'."""
        constant = {q: v for q, v in assignment.items() if not v.free_symbols}
        g = sp.expand(factor.xreplace(self.form.values(constant)))
        if g == 0:
            return "zero"
        curved = {q: v for q, v in assignment.items() if v.free_symbols}
        if not g.free_symbols:
            scale = sum(abs(complex(t)) for t in sp.Add.make_args(g))
            return "zero" if abs(complex(g)) <= ZERO_TOL * scale else "nonzero"
        if not curved:
            return "open"
        # on a curved solution: test whether the factor vanishes all along it
        expr = self.form.to_expr(g).xreplace(curved)
        scale = sum(sp.Abs(t) for t in sp.Add.make_args(expr))
        samples = self.samples(free, 24)
        with np.errstate(all="ignore"):
            value, size = vectorise([expr, scale], free)(samples).T
        ok = np.isfinite(value) & np.isfinite(size)
        if not ok.any():
            return "nonzero"
        if (np.abs(value[ok]) <= ZERO_TOL * np.maximum(size[ok], 1e-300)).all():
            return "zero"
        return "open" if any(q in expr.free_symbols for q in free) else "nonzero"

    def reachable(self, root, free) -> bool:
        """Whether ``root.parameter = root.value(free)`` lies inside its bounds anywhere."""
        others = [q for q in free if q != root.parameter]
        samples = self.samples(others, 4096)
        with np.errstate(all="ignore"):
            value = vectorise([root.value], tuple(others))(samples)[:, 0]
        lo, hi = (float(b) for b in self.bounds[root.parameter])
        return bool(np.any((value >= lo) & (value <= hi)))

    def samples(self, free, count: int) -> np.ndarray:
        lo = np.array([float(self.bounds[q][0]) for q in free])
        hi = np.array([float(self.bounds[q][1]) for q in free])
        return self.rng.uniform(lo, hi, size=(count, len(free)))

    def stratify(self, fixed: Assignment, free: tuple[sp.Symbol, ...]):
        """A.6: a piece with r > 2 free parameters is covered by its 2-faces."""
        if len(free) <= 2:
            return [(fixed, free)] if len(free) == 2 else []
        box = tuple(p for p in self.sweep.parameters if p.symbol in free)
        out = []
        for face in faces(box, 2):
            # a value solved in terms of parameters this face fixes takes their limits too
            solved = {q: v.xreplace(face.fixed) for q, v in fixed.items()}
            out.append(({**solved, **face.fixed}, face.free))
        return out

    def numeric_stratum(
        self,
        face: Face,
        kind: Kind,
        factor: sp.Expr | None,
        assignment: Assignment,
        free: tuple[sp.Symbol, ...],
    ) -> Stratum:
        """The zero set of ``factor`` (or of the whole determinant) over three free
        parameters, on the branch ``assignment`` of the face.

        On a branch with other minors left (a face of four or more parameters), the
        triangles are kept only where the Jacobian in the face's parameters is seen to
        drop rank (sigma_3 / sigma_1 < ``RANK_DROP``): the factor's zero set is larger.
        """
        symbols = self.sweep.symbols
        function = None
        if factor is not None:
            determinant = vectorise([self.form.to_expr(factor)], symbols)
            function = lambda q: determinant(q)[..., 0]  # noqa: E731
        constants = {**face.fixed, **{q: v for q, v in assignment.items() if not v.free_symbols}}
        curved = {
            symbols.index(q): vectorise([v], free) for q, v in assignment.items() if v.free_symbols
        }
        params, triangles = determinant_zero_set(
            self.sweep, constants, free, function, curved=curved
        )
        if len(face.free) > 3 and len(triangles):
            columns = [symbols.index(q) for q in face.free]
            s = np.linalg.svd(self.sweep.evaluate_jacobian(params)[..., columns], compute_uv=False)
            singular = s[:, 2] <= RANK_DROP * s[:, 0]
            triangles = triangles[singular[triangles].all(1)]
        fixed = dict(
            sorted({**face.fixed, **assignment}.items(), key=lambda kv: symbols.index(kv[0]))
        )
        return Stratum(
            id="",
            kind=kind,
            fixed=fixed,
            free=free,
            domain=tuple((float(self.bounds[q][0]), float(self.bounds[q][1])) for q in free),
            condition=_condition_text(face, assignment)
            + (f"; {factor} = 0" if factor is not None else "; det x_q = 0")
            + " (numeric)",
            face=face.free,
            sweep=self.sweep,
            closed_form=False,
            solved=tuple(assignment),
            samples=(params, triangles),
        )

    # -- from candidates to strata ----------------------------------------------------

    def build(self, candidates: list[Candidate]) -> list[Stratum]:
        order = {q: i for i, q in enumerate(self.sweep.symbols)}
        strata = []
        for candidate in candidates:
            fixed = dict(sorted(candidate.fixed.items(), key=lambda kv: order[kv[0]]))
            strata.append(
                Stratum(
                    id="",
                    kind=candidate.kind,
                    fixed=fixed,
                    free=candidate.free,
                    domain=tuple(
                        (float(self.bounds[q][0]), float(self.bounds[q][1])) for q in candidate.free
                    ),
                    condition=candidate.condition,
                    face=candidate.face,
                    sweep=self.sweep,
                    closed_form=all(not v.atoms(sp.Float) for v in fixed.values()),
                    solved=candidate.solved,
                )
            )
        return distinct(strata, self.diagonal or self.sweep.diagonal)


def distinct(strata: list[Stratum], diagonal: float) -> list[Stratum]:
    """``strata`` less the empty and degenerate ones (an image that is a curve or a point)
    and less repeats: the same fixed values, or the same surface point for point (merged
    into the first one's ``also``)."""
    kept: list[Stratum] = []
    signatures: list[np.ndarray] = []
    keys: set = set()
    for stratum in strata:
        key = (tuple((str(k), sp.srepr(v)) for k, v in stratum.fixed.items()), stratum.free)
        if key in keys:
            continue
        keys.add(key)
        signature = _signature(stratum, diagonal)
        if signature is None:
            continue
        twin = next(
            (
                i
                for i, s in enumerate(kept)
                if s.free == stratum.free and _same(signature, signatures[i])
            ),
            None,
        )
        if twin is not None:
            kept[twin] = replace(kept[twin], also=kept[twin].also + (stratum.fixed,))
            continue
        kept.append(stratum)
        signatures.append(signature)
    return kept


def _signature(stratum: Stratum, diagonal: float, n: int = 33) -> np.ndarray | None:
    """Points on a fixed grid of the domain, or None if the piece is empty or degenerate.

    Degenerate: its area (the sum of |x_u x x_v| du dv over the valid grid cells) is
    negligible against its extent squared, i.e. the image is a curve, or its extent is
    negligible against the ``diagonal`` of x(Q), i.e. it is a point.
    """
    points, _, valid = stratum.evaluate(stratum.grid(n, n))
    if valid.sum() < 4:
        return None
    cell = valid[:-1, :-1] & valid[1:, :-1] & valid[:-1, 1:]
    with np.errstate(invalid="ignore"):
        du = points[1:, :-1] - points[:-1, :-1]
        dv = points[:-1, 1:] - points[:-1, :-1]
        area = np.linalg.norm(np.cross(du, dv), axis=-1)[cell].sum()
    good = points[valid]
    extent = np.linalg.norm(good.max(0) - good.min(0))
    if area <= 1e-9 * max(float(extent**2), 1e-300) or extent <= 1e-9 * diagonal:
        return None
    return np.where(valid[..., None], points, np.nan)


def _same(a: np.ndarray | None, b: np.ndarray | None) -> bool:
    if a is None or b is None or a.shape != b.shape:
        return False
    both = np.isfinite(a) & np.isfinite(b)
    if not (np.isfinite(a) == np.isfinite(b)).all() or not both.any():
        return False
    scale = max(np.nanmax(np.abs(a)), 1.0)
    return bool(np.abs(a[both] - b[both]).max() <= 1e-9 * scale)


def _renumber(strata: list[Stratum]) -> list[Stratum]:
    return [replace(s, id=f"S{i + 1}") for i, s in enumerate(strata)]


def _names(symbols) -> str:
    return ", ".join(map(str, symbols))


def _limits_text(fixed: Assignment) -> str:
    return ", ".join(f"{k} = {v}" for k, v in fixed.items()) + " (limits)" if fixed else ""


def face_name(fixed: Assignment) -> str:
    """A face of Q in words: "the face s = 0, t = 1", or "the interior of Q"."""
    if not fixed:
        return "the interior of Q"
    return "the face " + ", ".join(f"{symbol} = {short(value)}" for symbol, value in fixed.items())


def short(expr: object) -> str:
    """``expr`` as text for a note, cut to WIDTH characters with "…" (a factor with no
    closed form can print as thousands)."""
    text = str(expr)
    return text if len(text) <= WIDTH else text[: WIDTH - 1] + "…"


def _unresolved_note(face: Face, assignment: Assignment, reason: str, outcome: str) -> str:
    """One sentence: where (the face by its fixed values, its free parameters), what (the
    fold det x_q = 0 of a 3-face, the rank drop of a larger one; on a branch, that
    branch), ``reason`` (why no closed form) and ``outcome`` (what was meshed instead)."""
    what = "the fold det x_q = 0" if len(face.free) == 3 else "the rank drop of x_q"
    if assignment:
        what += ", on its branch " + ", ".join(f"{q} = {short(v)}" for q, v in assignment.items())
        what += ","
    return f"on {face_name(face.fixed)} ({_names(face.free)} free) {what} {reason}; {outcome}"


def _condition_text(face: Face, assignment: Assignment) -> str:
    solved = ", ".join(f"{k} = {v}" for k, v in assignment.items()) or "identically"
    rank = f"rank of x_q in ({_names(face.free)}) < 3: {solved}"
    limits = _limits_text(face.fixed)
    return f"{limits}; {rank}" if limits else rank
