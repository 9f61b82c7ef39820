"""The truth specs: for each, its independent model, how its volume is known, and what
else is known exactly (bbox, voids). The numbers here are the models' own; a test checks
that each spec's map and bounds are the model's (tests/cases/test_truth_models.py).

Sources of the published arms (all standard Denavit-Hartenberg, base first):

- PUMA 560: P. Corke, Robotics Toolbox for MATLAB, ``mdl_puma560.m`` (Corke and
  Armstrong-Helouvry, ICRA 1994; limits from Wang and Chen, IEEE T-RA 7(4) 1991), checked
  row by row: alpha1 = pi/2; a2 = 0.4318; d3 = 0.15005, a3 = 0.0203, alpha3 = -pi/2;
  d4 = 0.4318, alpha4 = pi/2. The wrist centre is frame 4's origin, (0, 0, d4) in frame 3.
  Limits q1 +-160 deg, q2 -45..225 deg, q3 -225..45 deg. Other published tables (Craig's
  modified DH; Lee's d3 = 0.14909, which Corke's notes say he moved to 0.15005) put the
  same offsets in other rows or round them differently; this spec follows Corke.
- Stanford arm: Corke, ``mdl_stanford.m`` (Stanford AIM-177, Paul 1981): d1 = 0.412,
  alpha1 = -pi/2; d2 = 0.154, alpha2 = pi/2; prismatic joint 3 with theta3 = -pi/2, a3 = 0,
  stroke 12..50 in (0.3048..1.27 m); q1, q2 within +-170 deg (Dobrotin and Scheinman 1973).
- UR5: Corke, ``mdl_ur5.m`` (Universal Robots' "parameters for calculations of kinematics
  and dynamics"): d1 = 0.089159, alpha1 = pi/2, a2 = -0.425, a3 = -0.39225, d4 = 0.10915;
  every joint +-360 deg (UR5 data sheet).
- ABB IRB 140: Corke, ``mdl_irb140.m`` (ABB IRB 140 data sheet; Djuric and Urbanic):
  d1 = 0.352, a1 = 0.070, alpha1 = -pi/2; a2 = 0.360; alpha3 = pi/2; d4 = 0.380. Corke's
  data-sheet pose qd = (0, -90, 180) deg puts the lower arm vertical and the upper arm
  horizontal, which is ABB's zero; we take it as that zero, with ABB's positive senses
  those of the DH angles (both tip the arm forward), so theta2 = q2 - pi/2, theta3 = q3 +
  pi with ABB's axis ranges: axis 1 +-180 deg, axis 2 -90..110 deg, axis 3 -230..50 deg
  (IRB 140 product specification). The volume is that of this spec whatever ABB's
  controller convention turns out to be.
- Adept Cobra 600 (SCARA): Corke, ``mdl_cobra600.m``: d1 = 0.387, a1 = 0.325; a2 =
  0.275, alpha2 = pi; prismatic stroke 0..0.210; q1 +-50 deg, q2 +-88 deg (Corke's
  hardstop limits).
- KUKA LBR iiwa 7 R800 (7 joints, redundant): KUKA's specification (LBR iiwa 7 R800,
  LBR iiwa 14 R820, Spez LBR iiwa V8): axis ranges A1, A3, A5 +-170 deg, A2, A4, A6
  +-120 deg, A7 +-175 deg; 340 mm from the base to the shoulder, 400 mm to the elbow, 400
  mm to the wrist, 126 mm to the flange. As standard DH (the table Robotics Toolbox users
  write for it, e.g. gonzafernan/iiwa_matlab ``iiwa_init.m``): d = (0.340, 0, 0.400, 0,
  0.400, 0, 0.126), a = 0, alpha = (-pi/2, pi/2, -pi/2, pi/2, -pi/2, pi/2, 0). The point
  is the flange centre, on joint 7's axis (joint 7 does not move it: swept drops it).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import pi, sqrt
from pathlib import Path

from cases.truths.models import (
    BallOverParallelogram,
    BallOverTriangle,
    BallRevolved,
    Box,
    CapsuleRevolved,
    ConeTurned,
    CylinderTumbled,
    DiskTwoRotations,
    ElbowArm,
    EllipsoidTranslated,
    Joint,
    Model,
    PaperSurface,
    PlanarArm,
    RevolvedDisk,
    RootSurfaceTurned,
    RotatedBox,
    ScaraArm,
    ScrewBall,
    ScrewDisk,
    SRSArm,
    StanfordArm,
    SurfaceArm,
    WristShellArm,
)

DIRECTORY = Path(__file__).parent
DEG = pi / 180
TAU = 2 * pi
CHECKS = 100_000


@dataclass(frozen=True)
class Entry:
    """One truth spec: ``kind`` is "closed" (closed form or converged 1-D quadrature,
    evaluated at import) or "estimate" (the model's estimator, precomputed by compute.py)."""

    model: Model
    kind: str
    method: str
    bbox: Box | None = None
    voids: int | None = None
    points: int | None = None  # compute.py's count where its default would take hours

    @property
    def checks(self) -> int:
        """Points for the tests' re-derivations of the truth (a tenth of ``points``)."""
        return CHECKS if self.points is None else min(CHECKS, self.points // 10)

    @property
    def name(self) -> str:
        return self.model.name

    @property
    def spec(self) -> Path:
        return DIRECTORY / f"{self.name}.toml"


IK = (
    "analytic IK Monte Carlo: (rho, z) uniform in the meridian box, joint 1's reachable "
    "angle exact (arcs of its range, one per branch u = +-sqrt(rho^2 - hy^2) that the "
    "planar 2-link / RP inverse kinematics reaches, every 2 pi k shift tried)"
)


def _arm(cls, name, rows, tool, limits, **kw):
    names = tuple(f"q{i + 1}" for i in range(len(rows)))
    if cls is StanfordArm:
        names = ("q1", "q2", "d")
    if cls is ScaraArm:
        names = ("q1", "q2", "d")
    return cls(name, names=names, bounds=tuple(limits), joints=tuple(rows), tool=tool, **kw)


def _ur5_bbox() -> Box:
    ro, h, d1 = 0.425 + 0.39225, 0.10915, 0.089159
    r = sqrt(ro**2 + h**2)
    return (-r, -r, d1 - ro), (r, r, d1 + ro)


ENTRIES: tuple[Entry, ...] = (
    # ---- published arms --------------------------------------------------------------
    Entry(
        _arm(
            ElbowArm,
            "puma560_arm",
            [
                Joint("R", alpha=pi / 2),
                Joint("R", a=0.4318),
                Joint("R", d=0.15005, a=0.0203, alpha=-pi / 2),
            ],
            (0.0, 0.0, 0.4318),
            [(-160 * DEG, 160 * DEG), (-45 * DEG, 225 * DEG), (-225 * DEG, 45 * DEG)],
        ),
        "estimate",
        IK,
    ),
    Entry(
        _arm(
            StanfordArm,
            "stanford_arm",
            [
                Joint("R", d=0.412, alpha=-pi / 2),
                Joint("R", d=0.154, alpha=pi / 2),
                Joint("P", theta=-pi / 2),
            ],
            (0.0, 0.0, 0.0),
            [(-170 * DEG, 170 * DEG), (-170 * DEG, 170 * DEG), (12 * 0.0254, 50 * 0.0254)],
        ),
        "estimate",
        IK,
    ),
    Entry(
        _arm(
            ElbowArm,
            "ur5_arm",
            [Joint("R", d=0.089159, alpha=pi / 2), Joint("R", a=-0.425), Joint("R", a=-0.39225)],
            (0.0, 0.0, 0.10915),
            [(-TAU, TAU)] * 3,
        ),
        "closed",
        "closed form: full joints sweep an annulus revolved at the offset h; "
        "rho drho = u du gives the spherical shell 4 pi (Ro^3 - Ri^3) / 3",
        bbox=_ur5_bbox(),
        voids=0,
    ),
    Entry(
        _arm(
            ElbowArm,
            "irb140_arm",
            [
                Joint("R", d=0.352, a=0.070, alpha=-pi / 2),
                Joint("R", theta=-pi / 2, a=0.360),
                Joint("R", theta=pi, alpha=pi / 2),
            ],
            (0.0, 0.0, 0.380),
            [(-180 * DEG, 180 * DEG), (-90 * DEG, 110 * DEG), (-230 * DEG, 50 * DEG)],
        ),
        "estimate",
        IK,
    ),
    Entry(
        _arm(
            ScaraArm,
            "cobra600_scara",
            [Joint("R", d=0.387, a=0.325), Joint("R", a=0.275, alpha=pi), Joint("P")],
            (0.0, 0.0, 0.0),
            [(-50 * DEG, 50 * DEG), (-88 * DEG, 88 * DEG), (0.0, 0.210)],
        ),
        "closed",
        "planar 2R coverage quadrature (scipy quad, exact arcs of joint 1 per "
        "elbow) times the prismatic stroke",
    ),
    Entry(
        _arm(
            ElbowArm,
            "elbow_multiturn",
            [Joint("R", d=0.5, alpha=pi / 2), Joint("R", a=1.0), Joint("R", a=0.8)],
            (0.0, 0.0, 0.0),
            [(0.0, 2.25 * pi), (-pi / 4, 3 * pi / 4), (-1.25 * pi, 1.25 * pi)],
        ),
        "estimate",
        IK,
    ),
    Entry(
        _arm(
            WristShellArm,
            "arm_5r_wrist_shell",
            [
                Joint("R", alpha=pi / 2),
                Joint("R", a=1.0),
                Joint("R", a=0.6),
                Joint("R", alpha=pi / 2),
                Joint("R", a=0.15),
            ],
            (0.0, 0.0, 0.0),
            [(-pi, pi), (-pi, pi), (0.0, pi), (-pi, pi), (-pi / 2, pi / 2)],
        ),
        "closed",
        "the shell r1 - t <= |p| <= r2 + t: 4/3 pi ((r2 + t)^3 - (r1 - t)^3)",
        bbox=((-1.75,) * 3, (1.75,) * 3),
        voids=1,
    ),
    Entry(
        _arm(
            ElbowArm,
            "elbow_offset_full_turn",
            [Joint("R", d=0.55, alpha=pi / 2), Joint("R", d=0.05, a=0.7), Joint("R", a=0.7)],
            (0.0, 0.0, 0.0),
            [(-5 * pi / 12, 2 * pi / 3), (-13 * pi / 12, pi / 3), (-23 * pi / 12, 19 * pi / 12)],
        ),
        "estimate",
        IK,
    ),
    Entry(
        _arm(
            ElbowArm,
            "arm_3r",
            [Joint("R", d=0.5, alpha=pi / 2), Joint("R", a=1.0), Joint("R", a=0.8)],
            (0.0, 0.0, 0.0),
            [(-pi / 2, pi / 2), (-60 * DEG, 60 * DEG), (-120 * DEG, 120 * DEG)],
        ),
        "estimate",
        IK,
    ),
    Entry(
        _arm(
            PlanarArm,
            "planar_3r_arm",
            [Joint("R", a=1.0), Joint("R", a=0.8), Joint("R", a=0.5)],
            (0.0, 0.0, 0.0),
            [(-pi / 2, pi / 2), (-2 * pi / 3, 2 * pi / 3), (-pi / 2, pi / 2)],
        ),
        "closed",
        "dimension: every tool point has z = 0 (a planar arm), volume 0",
    ),
    Entry(
        _arm(
            SurfaceArm,
            "rr_arm",
            [Joint("R", d=0.4, alpha=pi / 2), Joint("R", a=0.6)],
            (0.0, 0.0, 0.0),
            [(-pi / 2, pi / 2), (-pi / 3, pi / 3)],
        ),
        "closed",
        "dimension: a smooth map of a 2-D box has an image of measure 0",
    ),
    Entry(
        _arm(
            SRSArm,
            "iiwa7_arm",
            [
                Joint("R", d=0.34, alpha=-pi / 2),
                Joint("R", alpha=pi / 2),
                Joint("R", d=0.4, alpha=-pi / 2),
                Joint("R", alpha=pi / 2),
                Joint("R", d=0.4, alpha=-pi / 2),
                Joint("R", alpha=pi / 2),
                Joint("R", d=0.126),
            ],
            (0.0, 0.0, 0.0),
            [(-170 * DEG, 170 * DEG), (-120 * DEG, 120 * DEG)] * 3 + [(-175 * DEG, 175 * DEG)],
        ),
        "estimate",
        "stratified meridian Monte Carlo (the workspace is a solid of revolution; two "
        "points per cell, the stratified standard error): a point is reached iff unit "
        "upper arm, forearm and tool axes a, b, c with l1 a + l2 b + t c = p meet the bend "
        "limits a.z, a.b, b.c >= cos beta; c searched on the sphere (grids, then zooms), "
        "the elbow's triangle and its one free turn exact",
        points=200_000,  # 1 ms a point: its searches, not an inverse kinematics
    ),
    # ---- turns past 2 pi -------------------------------------------------------------
    Entry(
        RevolvedDisk(
            "torus_3pi",
            names=("r", "t", "v"),
            bounds=((0, 1), (0, TAU), (0, 3 * pi)),
            big=3.0,
            a=1.0,
            turn=3 * pi,
        ),
        "closed",
        "closed form: Pappus, 2 pi^2 R a^2 (any turn >= 2 pi)",
        bbox=((-4, -4, -1), (4, 4, 1)),
        voids=0,
    ),
    Entry(
        RevolvedDisk(
            "torus_4pi",
            names=("r", "t", "v"),
            bounds=((0, 1), (0, TAU), (0, 4 * pi)),
            big=3.0,
            a=1.0,
            turn=4 * pi,
        ),
        "closed",
        "closed form: Pappus, 2 pi^2 R a^2 (any turn >= 2 pi)",
        bbox=((-4, -4, -1), (4, 4, 1)),
        voids=0,
    ),
    Entry(
        RotatedBox(
            "cube_edge_3pi",
            names=("x", "y", "z", "v"),
            bounds=((0, 1), (0, 1), (0, 1), (0, 3 * pi)),
            turn=3 * pi,
        ),
        "closed",
        "closed form: a full turn sweeps the disk of radius sqrt 2: 2 pi",
        bbox=((-sqrt(2), -sqrt(2), 0), (sqrt(2), sqrt(2), 1)),
        voids=0,
    ),
    Entry(
        RotatedBox(
            "cube_face_3pi",
            names=("x", "y", "z", "v"),
            bounds=((-0.5, 0.5), (-0.5, 0.5), (0, 1), (0, 3 * pi)),
            x0=-0.5,
            x1=0.5,
            y0=-0.5,
            y1=0.5,
            turn=3 * pi,
        ),
        "closed",
        "closed form: a full turn sweeps the disk of radius 1/sqrt 2: pi/2",
        bbox=((-sqrt(0.5), -sqrt(0.5), 0), (sqrt(0.5), sqrt(0.5), 1)),
        voids=0,
    ),
    Entry(
        RotatedBox(
            "cube_edge_5pi4",
            names=("x", "y", "z", "v"),
            bounds=((0, 1), (0, 1), (0, 1), (0, 5 * pi / 4)),
            turn=5 * pi / 4,
        ),
        "closed",
        "closed form: section = half square + sector (radius sqrt 2, angle "
        "phi) + half square, 1 + phi (phi <= 3 pi/2)",
        bbox=((-sqrt(2), -sqrt(2), 0), (1, sqrt(2), 1)),
        voids=0,
    ),
    Entry(
        BallRevolved(
            "implicit_ball_spindle",
            names=("x", "y", "z", "v"),
            bounds=((-0.5, 1.5), (-1, 1), (-1, 1), (0, 2.5 * pi)),
            big=0.5,
            r=1.0,
            turn=2.5 * pi,
            implicit=True,
        ),
        "closed",
        "closed form: spindle torus (the axis cuts the ball), its section integrated in z",
        bbox=((-1.5, -1.5, -1), (1.5, 1.5, 1)),
        voids=0,
    ),
    Entry(
        CylinderTumbled(
            "implicit_cylinder_tumbled",
            names=("x", "y", "z", "v"),
            bounds=((-0.5, 0.5), (-0.5, 0.5), (-1, 1), (0, 3 * pi)),
            a=0.5,
            h=2.0,
            turn=3 * pi,
        ),
        "closed",
        "closed form: solid of revolution about x, pi (4 a^3/3 + a h^2/2)",
        bbox=((-0.5, -sqrt(1.25), -sqrt(1.25)), (0.5, sqrt(1.25), sqrt(1.25))),
        voids=0,
    ),
    # ---- screws whose turns overlap --------------------------------------------------
    Entry(
        ScrewDisk(
            "screw_disk_overlap",
            names=("r", "t", "v"),
            bounds=((0, 1), (0, TAU), (0, 4 * pi)),
            big=2.0,
            a=1.0,
            pitch=1 / TAU,
            turns=2,
        ),
        "closed",
        "closed form: 2 pi R (pi a^2 + (N-1)(pi a^2 - lens(2 pi p))), equal disks on a line",
        bbox=((-3, -3, -1), (3, 3, 3)),
        voids=0,
    ),
    Entry(
        ScrewBall(
            "screw_ball_overlap",
            names=("rho", "theta", "phi", "v"),
            bounds=((0, 0.5), (0, pi), (0, TAU), (0, 4 * pi)),
            big=1.5,
            r=0.5,
            pitch=0.1,
            turn=4 * pi,
        ),
        "estimate",
        "meridian-section Monte Carlo: (rho, phi) uniform, the covered height "
        "at each exact (union of one interval per turn, ends by bisection of a concave "
        "function)",
        bbox=((-2, -2, -0.5), (2, 2, 0.4 * pi + 0.5)),
        voids=None,
    ),
    Entry(
        ScrewBall(
            "implicit_ball_screw",
            names=("x", "y", "z", "v"),
            bounds=((0.6, 1.4), (-0.4, 0.4), (-0.4, 0.4), (0, 5 * pi)),
            big=1.0,
            r=0.4,
            pitch=0.05,
            turn=5 * pi,
            implicit=True,
        ),
        "estimate",
        "meridian-section Monte Carlo: (rho, phi) uniform, the covered height "
        "at each exact (union of one interval per turn, ends by bisection of a concave "
        "function)",
        bbox=((-1.4, -1.4, -0.4), (1.4, 1.4, 0.25 * pi + 0.4)),
        voids=None,
    ),
    # ---- consecutive sweeps ----------------------------------------------------------
    Entry(
        CapsuleRevolved(
            "ball_translate_rotate",
            names=("rho", "theta", "phi", "s", "v"),
            bounds=((0, 0.3), (0, pi), (0, TAU), (0, 0.8), (0, 2 * pi / 3)),
            big=1.0,
            r=0.3,
            length=0.8,
            turn=2 * pi / 3,
        ),
        "closed",
        "closed form: Pappus wedge of the stadium meridian plus the capsule",
        bbox=((-0.8, -0.3, -0.3), (1.3, 1.3, 1.1)),
        voids=0,
    ),
    Entry(
        DiskTwoRotations(
            "disk_two_rotations",
            names=("r", "t", "u", "v"),
            bounds=((0, 0.5), (0, TAU), (0, pi), (0, pi / 2)),
            big=1.5,
            r=0.5,
            turn=pi / 2,
        ),
        "closed",
        "closed form: the first turn makes a ball; Pappus wedge plus the ball",
        bbox=((-0.5, -0.5, -0.5), (2, 2, 0.5)),
        voids=0,
    ),
    # ---- the paper's example ---------------------------------------------------------
    Entry(
        PaperSurface(
            "paper_surface_revolved",
            names=("x", "y", "z", "q4"),
            bounds=((0, 4.5), (-2, 2), (0, 6), (0, 2)),
            turn=TAU,
            implicit=True,
        ),
        "closed",
        "meridian-section quadrature (scipy quad, rho in [0, sqrt 24.25])",
        bbox=((-sqrt(24.25), -sqrt(24.25), sqrt(15.875)), (sqrt(24.25), sqrt(24.25), sqrt(30))),
        voids=0,
    ),
    Entry(
        PaperSurface(
            "paper_surface_parametric",
            names=("q1", "q2", "q4"),
            bounds=((0, 4.5), (-2, 2), (0, 2)),
            turn=TAU,
            implicit=False,
        ),
        "closed",
        "meridian-section quadrature (scipy quad, rho in [0, sqrt 24.25])",
        bbox=((-sqrt(24.25), -sqrt(24.25), sqrt(15.875)), (sqrt(24.25), sqrt(24.25), sqrt(30))),
        voids=0,
    ),
    Entry(
        PaperSurface(
            "paper_surface_half_turn",
            names=("x", "y", "z", "q4"),
            bounds=((0, 4.5), (-2, 2), (0, 6), (0, 1)),
            turn=pi,
            implicit=True,
        ),
        "estimate",
        "per-point inverse Monte Carlo in the meridian: (rho, z) uniform, the "
        "covered angle exact (union of the arcs from the two surface points on the circle)",
        bbox=((-sqrt(24.25), -2, sqrt(15.875)), (sqrt(24.25), sqrt(24.25), sqrt(30))),
        voids=0,
    ),
    # ---- a fold with no closed form --------------------------------------------------
    Entry(
        RootSurfaceTurned(
            "root_surface_turned",
            names=("u", "v", "t"),
            bounds=((0, 1), (-1, 1), (0, pi / 2)),
        ),
        "estimate",
        "Monte Carlo over the meridian (x, rho) about the turning axis: the surface's "
        "angles on each circle by bisection, the length of the union of their arcs exact",
        points=40_000_000,
    ),
    # ---- implicit entities under motions ---------------------------------------------
    Entry(
        ConeTurned(
            "implicit_cone_turned",
            names=("x", "y", "z", "t"),
            bounds=((-0.5, 0.5), (-0.5, 0.5), (0, 1), (0, pi)),
            r=0.5,
            h=1.0,
            c=2.0,
            turn=pi,
        ),
        "closed",
        "closed form: Pappus wedge of the meridian triangle plus the cone",
        bbox=((-0.5, -2.5, 0), (4.5, 0.5, 1)),
        voids=0,
    ),
    Entry(
        BallOverTriangle(
            "implicit_ball_over_triangle",
            names=("x", "y", "z", "s", "t"),
            bounds=((-0.25, 0.25), (-0.25, 0.25), (-0.25, 0.25), (0, 1), (0, 1)),
            r=0.25,
            big_a=2.0,
            big_b=1.0,
        ),
        "closed",
        "closed form: Steiner formula of the triangle's Minkowski sum with a ball",
        bbox=((-0.25, -0.25, -0.25), (2.25, 1.25, 0.25)),
        voids=0,
    ),
    Entry(
        BallOverParallelogram(
            "implicit_ball_over_parallelogram",
            names=("x", "y", "z", "s", "t"),
            bounds=((-0.3, 0.3), (-0.3, 0.3), (-0.3, 0.3), (0, 1), (0, 1)),
            r=0.3,
            d1=(1.0, 0.0, 0.5),
            d2=(0.5, 1.0, -0.25),
        ),
        "closed",
        "closed form: Steiner formula of the parallelogram's Minkowski sum with a ball",
        bbox=((-0.3, -0.3, -0.55), (1.8, 1.3, 0.8)),
        voids=0,
    ),
    Entry(
        EllipsoidTranslated(
            "implicit_ellipsoid_translated",
            names=("x", "y", "z", "s"),
            bounds=((-0.6, 0.6), (-0.4, 0.4), (-0.3, 0.3), (0, 1)),
            axes=(0.6, 0.4, 0.3),
            offset=(1.0, 0.5, 0.8),
        ),
        "closed",
        "closed form: Cavalieri, |E| + |d| (area of E's shadow across d)",
        bbox=((-0.6, -0.4, -0.3), (1.6, 0.9, 1.1)),
        voids=0,
    ),
)

CATALOG: dict[str, Entry] = {entry.name: entry for entry in ENTRIES}
