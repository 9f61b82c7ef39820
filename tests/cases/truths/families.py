"""Random specs with independent truths, for the correctness fuzzer
(benchmarks/fuzz_correctness.py) and its own check (tests/cases/test_truth_families.py).

Each family draws a spec as a user would write it (rational constants, angles in
multiples of pi/12, rational rotations by the Cayley transform) together with the model of
models.py that knows its volume: serial arms with an analytic inverse kinematics (elbow
3R, SCARA, RRP; 2-joint arms, volume 0), rotations of boxes and balls (partial, past a
full turn, about axes that cut them), screws of balls and disks whose turns may overlap,
and quadrics under translations (ellipsoid and cylinder along a segment, ball over a
parallelogram or a triangle: Minkowski and Cavalieri closed forms).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from math import asin, pi

import numpy as np

from cases.truths.models import (
    BallOverParallelogram,
    BallOverTriangle,
    BallRevolved,
    CylinderTranslated,
    ElbowArm,
    EllipsoidTranslated,
    Framed,
    Joint,
    Model,
    RotatedBox,
    ScaraArm,
    ScrewBall,
    ScrewDisk,
    StanfordArm,
    SurfaceArm,
)

TAU = 2 * pi


@dataclass(frozen=True)
class FuzzCase:
    """A spec's TOML text, the model of it, and which truth it has."""

    family: str
    spec: str
    model: Model

    def truth(self, points: int, rng: np.random.Generator) -> tuple[float, float]:
        """(volume, standard error): a closed form if the model has one, else its
        estimator with ``points`` samples."""
        value = self.model.closed_form()
        if value is not None:
            return float(value), 0.0
        value, error = self.model.estimate(points, rng)
        return float(value), float(error)


def frac(rng, lo: float, hi: float, den: int = 20) -> Fraction:
    """A random multiple of 1/den in [lo, hi]."""
    return Fraction(int(rng.integers(math.ceil(lo * den), math.floor(hi * den) + 1)), den)


def text(value) -> str:
    """A TOML scalar for a Fraction, int or float."""
    if isinstance(value, Fraction):
        return (
            f'"{value.numerator}/{value.denominator}"'
            if value.denominator != 1
            else str(value.numerator)
        )
    return repr(value)


def angle(k: int, den: int = 12) -> tuple[str, float]:
    """k pi / den as spec text and as a number."""
    f = Fraction(k, den)
    if f == 0:
        return "0", 0.0
    num = {1: "", -1: "-"}.get(f.numerator, f"{f.numerator}*")
    den = "" if f.denominator == 1 else f"/{f.denominator}"
    return f'"{num}pi{den}"', float(f) * pi


def limits(rng, most: int = 24) -> tuple[tuple[str, str], tuple[float, float]]:
    """Joint limits [-a pi/12, b pi/12], a, b <= ``most`` (24: +-2 pi), width >= pi/3."""
    while True:
        a, b = (int(v) for v in rng.integers(0, most + 1, 2))
        if a + b >= 4:
            (lo_t, lo), (hi_t, hi) = angle(-a), angle(b)
            return (lo_t, hi_t), (lo, hi)


def cayley(rng) -> tuple[list[list[Fraction]], np.ndarray]:
    """A random rotation with rational entries, (I - A)^-1 (I + A) for a rational skew A."""
    x, y, z = (Fraction(int(v), 4) for v in rng.integers(-6, 7, 3))
    n = 1 + x * x + y * y + z * z
    m = [
        [1 + x * x - y * y - z * z, 2 * (x * y - z), 2 * (x * z + y)],
        [2 * (x * y + z), 1 - x * x + y * y - z * z, 2 * (y * z - x)],
        [2 * (x * z - y), 2 * (y * z + x), 1 - x * x - y * y + z * z],
    ]
    m = [[v / n for v in row] for row in m]
    return m, np.array([[float(v) for v in row] for row in m])


def frame_motion(rng, model: Model) -> tuple[str, Model]:
    """A constant [[motions]] of type matrix (a random rigid placement) and the framed
    model; or nothing, half of the time."""
    if rng.random() < 0.5:
        return "", model
    m, numeric = cayley(rng)
    origin = [frac(rng, -1, 1) for _ in range(3)]
    rows = ", ".join("[" + ", ".join(text(v) for v in row) + "]" for row in m)
    spec = (
        '\n[[motions]]\ntype = "matrix"\n'
        f"rotation = [{rows}]\ntranslation = [{', '.join(text(v) for v in origin)}]\n"
    )
    framed = Framed(
        model.name,
        inner=model,
        rotation=tuple(map(tuple, numeric)),
        origin=tuple(float(v) for v in origin),
    )
    return spec, framed


def dh_row(kind, offset_text, d, a, alpha_text, var) -> str:
    theta = f'"{var}{offset_text}"' if kind == "R" else offset_text or "0"
    dd = f'"{var}"' if kind == "P" else text(d)
    return f"  {{ theta = {theta}, d = {dd}, a = {text(a)}, alpha = {alpha_text} }},"


def robot_spec(name, parameters, rows, tool) -> str:
    params = "\n".join(f"{n} = [{lo}, {hi}]" for n, (lo, hi) in parameters)
    return (
        f'name = "{name}"\n\n[parameters]\n{params}\n\n[robot]\ndh = [\n'
        + "\n".join(rows)
        + f"\n]\ntool = [{', '.join(text(v) for v in tool)}]\n"
    )


def elbow(rng, name) -> FuzzCase:
    """3R elbow arm: alpha1 = +-pi/2, parallel joints 2-3 (alpha2 = 0 or pi), random
    lengths and offsets, a PUMA-like bent forearm a third of the time, limits to +-2 pi."""
    eps = 1 if rng.random() < 0.5 else -1
    d1 = frac(rng, 0, 0.6)
    a1 = Fraction(0) if rng.random() < 0.5 else frac(rng, 0.05, 0.3)
    a2 = frac(rng, 0.3, 1.0) * (1 if rng.random() < 0.7 else -1)
    alpha2 = 0 if rng.random() < 0.7 else 1
    d2 = Fraction(0) if rng.random() < 0.5 else frac(rng, 0.05, 0.25)
    if rng.random() < 0.33:
        a3, d3, alpha3 = frac(rng, 0, 0.05), frac(rng, 0, 0.2), 1 if rng.random() < 0.5 else -1
        tool = (Fraction(0), Fraction(0), frac(rng, 0.3, 0.8))
    else:
        a3, d3, alpha3, tool = frac(rng, 0.2, 0.9), Fraction(0), 0, (Fraction(0),) * 3
    texts, bounds = zip(*(limits(rng) for _ in range(3)))
    alpha_text = {0: "0", 1: '"pi/2"', -1: '"-pi/2"'}
    joints = (
        Joint("R", d=float(d1), a=float(a1), alpha=eps * pi / 2),
        Joint("R", d=float(d2), a=float(a2), alpha=alpha2 * pi),
        Joint("R", d=float(d3), a=float(a3), alpha=alpha3 * pi / 2),
    )
    rows = [
        dh_row("R", "", d1, a1, alpha_text[eps], "q1"),
        dh_row("R", "", d2, a2, '"pi"' if alpha2 else "0", "q2"),
        dh_row("R", "", d3, a3, alpha_text[alpha3], "q3"),
    ]
    model = ElbowArm(
        name,
        names=("q1", "q2", "q3"),
        bounds=bounds,
        joints=joints,
        tool=tuple(float(v) for v in tool),
    )
    return FuzzCase("elbow 3R", robot_spec(name, zip(("q1", "q2", "q3"), texts), rows, tool), model)


def scara(rng, name) -> FuzzCase:
    a1, a2, d1 = frac(rng, 0.2, 0.7), frac(rng, 0.2, 0.7), frac(rng, 0, 0.5)
    flip = rng.random() < 0.5
    stroke = frac(rng, 0.05, 0.4)
    (t1, b1), (t2, b2) = limits(rng), limits(rng)
    joints = (
        Joint("R", d=float(d1), a=float(a1)),
        Joint("R", a=float(a2), alpha=pi if flip else 0.0),
        Joint("P"),
    )
    rows = [
        dh_row("R", "", d1, a1, "0", "q1"),
        dh_row("R", "", 0, a2, '"pi"' if flip else "0", "q2"),
        dh_row("P", "", 0, 0, "0", "d"),
    ]
    model = ScaraArm(
        name,
        names=("q1", "q2", "d"),
        bounds=(b1, b2, (0.0, float(stroke))),
        joints=joints,
        tool=(0.0, 0.0, 0.0),
    )
    spec = robot_spec(name, [("q1", t1), ("q2", t2), ("d", ("0", text(stroke)))], rows, (0, 0, 0))
    return FuzzCase("scara RRP", spec, model)


def rrp(rng, name) -> FuzzCase:
    """Stanford-like R (alpha -pi/2), R (alpha pi/2), P (theta -pi/2)."""
    d1, d2, a1 = frac(rng, 0, 0.5), frac(rng, 0, 0.3), frac(rng, 0, 0.2)
    a3 = frac(rng, 0, 0.1)
    low = frac(rng, 0.2, 0.5)
    high = low + frac(rng, 0.2, 0.8)
    (t1, b1), (t2, b2) = limits(rng), limits(rng)
    joints = (
        Joint("R", d=float(d1), a=float(a1), alpha=-pi / 2),
        Joint("R", d=float(d2), alpha=pi / 2),
        Joint("P", theta=-pi / 2, a=float(a3)),
    )
    rows = [
        dh_row("R", "", d1, a1, '"-pi/2"', "q1"),
        dh_row("R", "", d2, 0, '"pi/2"', "q2"),
        dh_row("P", '"-pi/2"', 0, a3, "0", "d"),
    ]
    model = StanfordArm(
        name,
        names=("q1", "q2", "d"),
        bounds=(b1, b2, (float(low), float(high))),
        joints=joints,
        tool=(0.0, 0.0, 0.0),
    )
    spec = robot_spec(
        name, [("q1", t1), ("q2", t2), ("d", (text(low), text(high)))], rows, (0, 0, 0)
    )
    return FuzzCase("stanford RRP", spec, model)


def two_joint(rng, name) -> FuzzCase:
    d1, a2 = frac(rng, 0, 0.5), frac(rng, 0.3, 1)
    (t1, b1), (t2, b2) = limits(rng), limits(rng)
    joints = (Joint("R", d=float(d1), alpha=pi / 2), Joint("R", a=float(a2)))
    rows = [dh_row("R", "", d1, 0, '"pi/2"', "q1"), dh_row("R", "", 0, a2, "0", "q2")]
    model = SurfaceArm(
        name, names=("q1", "q2"), bounds=(b1, b2), joints=joints, tool=(0.0, 0.0, 0.0)
    )
    return FuzzCase(
        "2-joint arm", robot_spec(name, [("q1", t1), ("q2", t2)], rows, (0, 0, 0)), model
    )


def entity_spec(name, parameters, entity, motions) -> str:
    params = "\n".join(f"{n} = [{lo}, {hi}]" for n, (lo, hi) in parameters)
    return f'name = "{name}"\n\n[parameters]\n{params}\n\n[entity]\n{entity}\n{motions}'


def rotation_motion() -> str:
    return '\n[[motions]]\ntype = "rotation"\naxis = [0, 0, 1]\nangle = "v"\n'


def box_turn(rng, name) -> FuzzCase:
    a, b, h = frac(rng, 0.2, 1.2), frac(rng, 0.2, 1.2), frac(rng, 0.2, 1.2)
    if rng.random() < 0.5:  # a full turn or more about an axis anywhere
        x0, y0 = frac(rng, -1, 0.8), frac(rng, -1, 0.8)
        k = int(rng.integers(8, 17))
        turn_text, turn = angle(k, 4)
    else:  # an edge on the axis, a partial turn up to 3 pi / 2
        x0 = y0 = Fraction(0)
        turn_text, turn = angle(int(rng.integers(2, 19)), 12)
    x1, y1 = x0 + a, y0 + b
    model = RotatedBox(
        name,
        names=("x", "y", "z", "v"),
        bounds=((float(x0), float(x1)), (float(y0), float(y1)), (0.0, float(h)), (0.0, turn)),
        x0=float(x0),
        x1=float(x1),
        y0=float(y0),
        y1=float(y1),
        z1=float(h),
        turn=turn,
    )
    frame, model = frame_motion(rng, model)
    spec = entity_spec(
        name,
        [
            ("x", (text(x0), text(x1))),
            ("y", (text(y0), text(y1))),
            ("z", ("0", text(h))),
            ("v", ("0", turn_text)),
        ],
        'type = "parametric"\npoint = ["x", "y", "z"]',
        rotation_motion() + frame,
    )
    return FuzzCase("box turned", spec, model)


def _ball_entity(implicit, big, r):
    if implicit:
        return (
            f'type = "implicit"\nvariables = {{ x = [{text(big - r)}, {text(big + r)}], '
            f"y = [{text(-r)}, {text(r)}], z = [{text(-r)}, {text(r)}] }}\n"
            f'constraints = ["(x - {big})**2 + y**2 + z**2 <= ({r})**2"]'
        ), []
    return (
        f'type = "parametric"\npoint = ["{big} + rho*sin(theta)*cos(phi)", '
        '"rho*sin(theta)*sin(phi)", "rho*cos(theta)"]'
    ), [("rho", ("0", text(r))), ("theta", ("0", '"pi"')), ("phi", ("0", '"2*pi"'))]


def _ball_names(implicit, big, r):
    if implicit:
        return ("x", "y", "z"), ((big - r, big + r), (-r, r), (-r, r))
    return ("rho", "theta", "phi"), ((0.0, r), (0.0, pi), (0.0, TAU))


def ball_turn(rng, name) -> FuzzCase:
    r = frac(rng, 0.2, 0.6)
    implicit = rng.random() < 0.5
    choice = rng.random()
    if choice < 0.4:  # partial turn, the axis outside the ball
        big = r + frac(rng, 0.1, 1.0)
        most = TAU - 2 * asin(float(r / big))
        k = int(rng.integers(2, max(3, int(most / (pi / 12)) + 1)))
        turn_text, turn = angle(min(k, int(most / (pi / 12))), 12)
    else:  # a full turn or more; the axis may cut the ball
        big = frac(rng, 0.05, float(r) - 0.05) if choice < 0.7 else r + frac(rng, 0.1, 1.0)
        turn_text, turn = angle(int(rng.integers(8, 17)), 4)
    names, bounds = _ball_names(implicit, float(big), float(r))
    model = BallRevolved(
        name,
        names=names + ("v",),
        bounds=bounds + ((0.0, turn),),
        big=float(big),
        r=float(r),
        turn=turn,
        implicit=implicit,
    )
    frame, model = frame_motion(rng, model)
    entity, params = _ball_entity(implicit, big, r)
    spec = entity_spec(name, params + [("v", ("0", turn_text))], entity, rotation_motion() + frame)
    return FuzzCase("ball turned", spec, model)


def ball_screw(rng, name) -> FuzzCase:
    r = frac(rng, 0.2, 0.5)
    big = r + frac(rng, 0.1, 1.0)
    pitch = frac(rng, 0.02, 0.3, 50)
    turn_text, turn = angle(int(rng.integers(4, 21)), 4)
    implicit = rng.random() < 0.5
    names, bounds = _ball_names(implicit, float(big), float(r))
    model = ScrewBall(
        name,
        names=names + ("v",),
        bounds=bounds + ((0.0, turn),),
        big=float(big),
        r=float(r),
        pitch=float(pitch),
        turn=turn,
        implicit=implicit,
    )
    frame, model = frame_motion(rng, model)
    entity, params = _ball_entity(implicit, big, r)
    motion = (
        f'\n[[motions]]\ntype = "screw"\naxis = [0, 0, 1]\nangle = "v"\npitch = {text(pitch)}\n'
    )
    spec = entity_spec(name, params + [("v", ("0", turn_text))], entity, motion + frame)
    return FuzzCase("ball screwed", spec, model)


def disk_screw(rng, name) -> FuzzCase:
    a = frac(rng, 0.2, 0.8)
    big = a + frac(rng, 0.1, 1.0)
    pitch = frac(rng, 0.02, 0.4, 50)
    turns = int(rng.integers(1, 4))
    model = ScrewDisk(
        name,
        names=("r", "t", "v"),
        bounds=((0.0, float(a)), (0.0, TAU), (0.0, TAU * turns)),
        big=float(big),
        a=float(a),
        pitch=float(pitch),
        turns=turns,
    )
    frame, model = frame_motion(rng, model)
    motion = (
        f'\n[[motions]]\ntype = "screw"\naxis = [0, 0, 1]\nangle = "v"\npitch = {text(pitch)}\n'
    )
    spec = entity_spec(
        name,
        [("r", ("0", text(a))), ("t", ("0", '"2*pi"')), ("v", ("0", f'"{2 * turns}*pi"'))],
        f'type = "parametric"\npoint = ["{big} + r*cos(t)", "0", "r*sin(t)"]',
        motion + frame,
    )
    return FuzzCase("disk screwed", spec, model)


def _offset(rng):
    return [frac(rng, -1, 1) for _ in range(3)]


def ellipsoid_slide(rng, name) -> FuzzCase:
    axes = [frac(rng, 0.2, 0.8) for _ in range(3)]
    d = _offset(rng)
    model = EllipsoidTranslated(
        name,
        names=("x", "y", "z", "s"),
        bounds=tuple((-float(a), float(a)) for a in axes) + ((0.0, 1.0),),
        axes=tuple(float(a) for a in axes),
        offset=tuple(float(v) for v in d),
    )
    frame, model = frame_motion(rng, model)
    a, b, c = axes
    entity = (
        f'type = "implicit"\nvariables = {{ x = [{text(-a)}, {text(a)}], '
        f"y = [{text(-b)}, {text(b)}], z = [{text(-c)}, {text(c)}] }}\n"
        f'constraints = ["(x/({a}))**2 + (y/({b}))**2 + (z/({c}))**2 <= 1"]'
    )
    motion = (
        '\n[[motions]]\ntype = "translation"\noffset = ['
        + ", ".join(f'"({v})*s"' for v in d)
        + "]\n"
    )
    return FuzzCase(
        "ellipsoid slid", entity_spec(name, [("s", ("0", "1"))], entity, motion + frame), model
    )


def cylinder_slide(rng, name) -> FuzzCase:
    a, h = frac(rng, 0.2, 0.6), frac(rng, 0.2, 1.2)
    d = _offset(rng)
    model = CylinderTranslated(
        name,
        names=("x", "y", "z", "s"),
        bounds=((-float(a), float(a)), (-float(a), float(a)), (0.0, float(h)), (0.0, 1.0)),
        a=float(a),
        h=float(h),
        offset=tuple(float(v) for v in d),
    )
    frame, model = frame_motion(rng, model)
    entity = (
        f'type = "implicit"\nvariables = {{ x = [{text(-a)}, {text(a)}], '
        f"y = [{text(-a)}, {text(a)}], z = [0, {text(h)}] }}\n"
        f'constraints = ["x**2 + y**2 <= ({a})**2"]'
    )
    motion = (
        '\n[[motions]]\ntype = "translation"\noffset = ['
        + ", ".join(f'"({v})*s"' for v in d)
        + "]\n"
    )
    return FuzzCase(
        "cylinder slid", entity_spec(name, [("s", ("0", "1"))], entity, motion + frame), model
    )


def _ball_implicit(r):
    return (
        f'type = "implicit"\nvariables = {{ x = [{text(-r)}, {text(r)}], '
        f"y = [{text(-r)}, {text(r)}], z = [{text(-r)}, {text(r)}] }}\n"
        f'constraints = ["x**2 + y**2 + z**2 <= ({r})**2"]'
    )


def ball_parallelogram(rng, name) -> FuzzCase:
    r = frac(rng, 0.1, 0.4)
    while True:
        d1, d2 = _offset(rng), _offset(rng)
        if np.linalg.norm(np.cross(np.array(d1, float), np.array(d2, float))) > 0.1:
            break
    rb = (-float(r), float(r))
    model = BallOverParallelogram(
        name,
        names=("x", "y", "z", "s", "t"),
        bounds=(rb, rb, rb, (0.0, 1.0), (0.0, 1.0)),
        r=float(r),
        d1=tuple(float(v) for v in d1),
        d2=tuple(float(v) for v in d2),
    )
    motion = (
        '\n[[motions]]\ntype = "translation"\noffset = ['
        + ", ".join(f'"({u})*s + ({w})*t"' for u, w in zip(d1, d2))
        + "]\n"
    )
    spec = entity_spec(name, [("s", ("0", "1")), ("t", ("0", "1"))], _ball_implicit(r), motion)
    return FuzzCase("ball over parallelogram", spec, model)


def ball_triangle(rng, name) -> FuzzCase:
    r, big_a, big_b = frac(rng, 0.1, 0.4), frac(rng, 0.3, 2), frac(rng, 0.3, 2)
    rb = (-float(r), float(r))
    model = BallOverTriangle(
        name,
        names=("x", "y", "z", "s", "t"),
        bounds=(rb, rb, rb, (0.0, 1.0), (0.0, 1.0)),
        r=float(r),
        big_a=float(big_a),
        big_b=float(big_b),
    )
    motion = f'\n[[motions]]\ntype = "translation"\noffset = ["({big_a})*s", "({big_b})*t", 0]\n'
    spec = 'constraints = ["s + t <= 1"]\n' + entity_spec(
        name, [("s", ("0", "1")), ("t", ("0", "1"))], _ball_implicit(r), motion
    )
    return FuzzCase("ball over triangle", spec, model)


FAMILIES = {
    "elbow": (elbow, 3),
    "scara": (scara, 2),
    "rrp": (rrp, 2),
    "two_joint": (two_joint, 1),
    "box_turn": (box_turn, 2),
    "ball_turn": (ball_turn, 2),
    "ball_screw": (ball_screw, 2),
    "disk_screw": (disk_screw, 2),
    "ellipsoid_slide": (ellipsoid_slide, 1),
    "cylinder_slide": (cylinder_slide, 1),
    "ball_parallelogram": (ball_parallelogram, 1),
    "ball_triangle": (ball_triangle, 1),
}


def draw(seed: int, index: int, family: str | None = None) -> FuzzCase:
    """Case ``index`` of the run ``seed`` (reproducible one by one)."""
    rng = np.random.default_rng([seed, index])
    names = list(FAMILIES)
    if family is None:
        weights = np.array([FAMILIES[n][1] for n in names], dtype=float)
        family = names[rng.choice(len(names), p=weights / weights.sum())]
    return FAMILIES[family][0](rng, f"fuzz_{index}_{family}")
