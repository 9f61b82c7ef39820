"""G-code programs read into the path the tool point follows: rapids, lines, arcs, helices.

A machining sweep needs the cutter's path as the controller would run it: modal motion,
absolute or incremental distances, inch or mm, the three arc planes and both arc formats
(LinuxCNC and Fanuc semantics, which agree on everything read here). What the reader cannot
follow it refuses (``strict``) or skips with a warning that says what was skipped; the codes
whose omission would misplace every later move (cutter compensation, shifted, rotated or
scaled frames) are refused always (:data:`UNSAFE`). Bad text of any kind is a
:class:`~swept.errors.SpecError` naming the line, never a traceback.

Coordinates come out in millimetres, rotary axes (A, B, C) in degrees; the reader takes one
pass over the text with compiled regular expressions (about 10 microseconds a line).
"""

from __future__ import annotations

import functools
import math
import re
import string
from dataclasses import dataclass
from pathlib import Path
from typing import NoReturn

import numpy as np

from swept.errors import SpecError, one_line
from swept.frame import rotate

Point = tuple[float, float, float]

KINDS = ("rapid", "line", "arc")
INCH = 25.4  # mm
LIMIT = 1e6  # mm (degrees for A, B, C): beyond a bounding box of 1 km a number is a typo
TWO_PI = 2.0 * math.pi
RADIUS_TOLERANCE = 0.002  # mm, or 1e-4 of the radius for large arcs: CAM rounding, not a typo
CLOSE = 1e-9  # relative: arc end points this close coincide (a full circle)

# G and M numbers are kept in tenths, so that G90.1 is 901 and G2 is 20.
MOTION = {0: "rapid", 10: "line", 20: "cw", 30: "ccw"}
PLANES = {170: (0, 1, 2), 180: (2, 0, 1), 190: (1, 2, 0)}  # (a, b, normal), a x b = +normal
DISTANCE = {900: False, 910: True}  # incremental?
ARC_DISTANCE = {901: False, 911: True}  # I, J, K relative to the start point?
UNITS = {200: "inch", 210: "mm"}
DWELL = 40
CANCEL_CYCLE = 800

IGNORED_G = frozenset(
    {
        90,  # G9 exact stop, this block only
        150,  # G15 polar coordinates off
        400,  # G40 cutter compensation off: the path is the programmed one
        430,  # G43 tool length offset: it makes the coordinates the tool tip's, as read here
        431,  # G43.1 dynamic tool length offset, likewise
        490,  # G49 tool length offset off
        500,  # G50 scaling off
        501,  # G50.1 mirroring off
        *range(540, 600, 10),  # G54 to G59 work offsets: the program's own frame is the frame
        541,  # G54.1 extra work offsets
        591,  # G59.1, G59.2, G59.3
        592,
        593,
        610,  # G61 exact path, G61.1 exact stop, G64 blending: speed, not path (to tolerance)
        611,
        640,
        690,  # G69 rotation off
        930,  # G93, G94, G95 feed modes
        940,
        950,
        960,  # G96, G97 spindle speed modes
        970,
        980,  # G98, G99 canned cycle return levels (the cycles themselves are not read)
        990,
    }
)
"""G codes that leave the tool point's path unchanged: read, and otherwise ignored."""

UNSAFE = {
    100: "G10 (sets offsets: every later coordinate would move)",
    160: "G16 (polar coordinates: every later coordinate would be read wrongly)",
    410: "G41 (cutter compensation: the path is offset by the cutter radius)",
    411: "G41.1 (cutter compensation: the path is offset by the cutter radius)",
    420: "G42 (cutter compensation: the path is offset by the cutter radius)",
    421: "G42.1 (cutter compensation: the path is offset by the cutter radius)",
    510: "G51 (scaling: every later move would have the wrong size)",
    511: "G51.1 (mirroring: every later move would be mirrored)",
    520: "G52 (local offset: every later coordinate would move)",
    680: "G68 (rotation: every later move would be turned)",
    920: "G92 (coordinate offset: every later coordinate would move)",
}
"""G codes always refused, ``strict`` or not: skipping one would put every later move of the
program in the wrong place (not one block's move, which a warning can own up to)."""

CYCLES = frozenset({730, 740, *range(810, 900, 10)})  # G73, G74, G81 to G89: modal
MOVES = {
    50: "G5 (spline)",
    51: "G5.1 (spline)",
    52: "G5.2 (spline)",
    280: "G28 (return home)",
    300: "G30 (return to a stored position)",
    330: "G33 (threading)",
    331: "G33.1 (rigid tapping)",
    382: "G38.2 (probing)",
    383: "G38.3 (probing)",
    384: "G38.4 (probing)",
    385: "G38.5 (probing)",
    530: "G53 (a move in machine coordinates)",
    760: "G76 (threading cycle)",
    **{code: f"G{code // 10} (canned cycle)" for code in CYCLES},
}
"""Supported as a warning only (``strict=False``): codes that move the tool along a path the
reader does not follow. Their block is skipped and the tool's position becomes unknown until
the next move, which places it without a segment."""

END = frozenset({20, 300})  # M2, M30: the program ends; later lines are not run
IGNORED_WORDS = frozenset("FSTHDPQLN")  # feed, speed, tool, offsets, dwell/cycle numbers, line
AXES = "XYZ"
ROTARY = "ABC"
OFFSETS = "IJK"
VALUE_LETTERS = frozenset(AXES + ROTARY + OFFSETS + "R")
KNOWN_LETTERS = VALUE_LETTERS | IGNORED_WORDS
LETTER_ORDER = AXES + ROTARY + OFFSETS + "R"

# Each digit run can end in one place only, so a failed match is linear, not quadratic.
_NUMBER = r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?![.0-9]|[eE][-+]?[0-9])"
WORD = re.compile(r"([A-Z])[ \t]*(" + _NUMBER + ")")  # on the block in upper case
BLOCK = re.compile(r"(?:\s*[A-Z][ \t]*" + _NUMBER + r")*\s*")
BAD_NUMBER = re.compile(r"[ \t]*([-+.0-9]*(?:[eE][-+]?[0-9]*)?)")
COMMENT = re.compile(r"\([^()]*\)|;.*")  # not nested (as LinuxCNC): linear in the line
PROGRAM_NUMBER = re.compile(r"\s*[oO][ \t]*[0-9]+\s*")
EXPRESSION = re.compile(r"[#\[\]]")
NAMES_AXIS = re.compile(r"[XYZABC]")
AXIS_INDEX = {letter: i for i, letter in enumerate(AXES + ROTARY)}
LINEAR = tuple(enumerate(AXES))
NORMALS = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
NEGATIVE_NORMALS = ((-1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0))


@dataclass(frozen=True)
class Segment:
    """One move of the tool point, in absolute machine coordinates (mm): what a sweep of the
    cutter along the program integrates, with the source line to blame for it."""

    kind: str
    start: Point
    end: Point
    line: int
    centre: Point | None = None
    normal: Point | None = None
    angle: float = 0.0
    rotary_start: Point = (0.0, 0.0, 0.0)
    rotary_end: Point = (0.0, 0.0, 0.0)
    pivot: float = 0.0  # mm: the head's pivot above the tip (0: tool-centre-point)

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"segment kind {self.kind!r}: one of {', '.join(KINDS)}")
        if self.kind == "arc" and (
            self.centre is None or self.normal is None or not 0.0 < self.angle <= TWO_PI
        ):
            raise ValueError("an arc needs a centre, a normal and 0 < angle <= 2*pi")

    def point(self, u: np.ndarray) -> np.ndarray:
        """Points at fractions ``u`` (k,) of the move, (k, 3). A line interpolates; an arc
        turns ``start - centre`` by ``u * angle`` about ``normal`` and advances ``u * advance``
        along it. What the programmed end misses of the exact arc (its radius may differ by
        the tolerance) is blended in linearly, so that ``point(1)`` is the end."""
        u = np.asarray(u, dtype=float).reshape(-1)[:, None]
        start, end = np.array(self.start), np.array(self.end)
        if self.kind != "arc":
            return (1.0 - u) * start + u * end
        centre, normal = np.array(self.centre), np.array(self.normal)
        arm = start - centre
        exact_end = centre + rotate(arm, normal, self.angle) + self.advance * normal
        return (
            centre
            + rotate(np.broadcast_to(arm, (len(u), 3)), normal, u[:, 0] * self.angle)
            + u * (self.advance * normal + end - exact_end)
        )

    @property
    def length(self) -> float:
        """The path length: of the chord, the arc, or the helix for a helical arc."""
        if self.kind != "arc":
            return math.dist(self.start, self.end)
        return math.hypot(self.angle * self.radius, self.advance)

    @property
    def advance(self) -> float:
        """How far the move goes along the arc's normal: 0 for a planar arc and for lines."""
        if self.kind != "arc":
            return 0.0
        assert self.normal is not None  # __post_init__: an arc has one
        return sum((e - s) * n for s, e, n in zip(self.start, self.end, self.normal))

    @property
    def radius(self) -> float:
        """The arc's radius at its start (the end's agrees to the reader's tolerance)."""
        if self.kind != "arc":
            raise ValueError(f"a {self.kind} has no radius")
        assert self.centre is not None  # __post_init__: an arc has one
        return math.dist(self.start, self.centre)


@dataclass(frozen=True)
class Program:
    """A program's moves in order, with what a lenient read skipped (``warnings``) and the
    units it was written in (``"mm"``, ``"inch"``, or ``"mixed"`` when it switches)."""

    segments: tuple[Segment, ...]
    source: str
    warnings: tuple[str, ...] = ()
    units: str = "mm"
    pivot: float = 0.0  # mm: the head's pivot length (0: tool-centre-point)


def read_gcode(
    path: Path, *, strict: bool = True, start: Point | None = None, pivot: float = 0.0
) -> Program:
    """The program in the file at ``path`` (UTF-8 text); see :func:`parse_gcode`."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise SpecError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise SpecError(f"{path}: a folder, not a G-code file") from None
    except OSError as error:
        raise SpecError(f"{path}: cannot be read ({error.strerror or error})") from None
    if not data:
        raise SpecError(f"{path}: the file is empty")
    if b"\0" in data:
        raise SpecError(f"{path}: binary data, not G-code text")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise SpecError(
            f"{path}: not UTF-8 text (byte {data[error.start]:#04x} at offset {error.start})"
        ) from None
    return parse_gcode(text, str(path), strict=strict, start=start, pivot=pivot)


def parse_gcode(
    text: str,
    source: str = "<gcode>",
    *,
    strict: bool = True,
    start: Point | None = None,
    pivot: float = 0.0,
) -> Program:
    """The moves of the G-code ``text``, in mm. With ``start`` the tool starts there;
    without, its position is unknown until the first move, which places it (axes the move
    does not name at 0) and makes no segment. ``strict=False`` skips what the reader does not
    support with a warning, except :data:`UNSAFE` codes and bad text, which are errors.
    ``pivot`` (mm, >= 0) is a head's pivot length for a machine without tool-centre-point
    control: X Y Z are then where the tip would be untilted, the head turns about the pivot
    ``pivot`` above it (:mod:`swept.machining.rotary`); 0 is tool-centre-point control."""
    if isinstance(pivot, bool) or not (isinstance(pivot, (int, float)) and 0 <= pivot <= LIMIT):
        raise SpecError(f"{source}: pivot length {pivot!r}: a number of mm in [0, 1e6]")
    return _Reader(source, strict, start, float(pivot)).read(text)


class _Reader:
    """The controller's modal state while the program's blocks are read, one at a time."""

    def __init__(self, source: str, strict: bool, start: Point | None, pivot: float = 0.0):
        self.source = source
        self.pivot = pivot
        self.strict = strict
        self.motion: str | None = None  # "rapid", "line", "cw", "ccw", "cycle"
        self.plane = PLANES[170]
        self.incremental = False
        self.centre_relative = True
        self.units = "mm"
        self.units_used: set[str] = set()
        self.known = start is not None
        self.xyz: Point = (0.0, 0.0, 0.0)  # mm
        self.abc: Point = (0.0, 0.0, 0.0)  # degrees
        if start is not None:
            try:
                values = [float(v) for v in start]
            except (TypeError, ValueError):
                values = []
            if len(values) != 3 or not all(abs(v) <= LIMIT for v in values):
                raise SpecError(f"{source}: start {start!r}: three numbers within 1e6 mm")
            self.xyz = (values[0], values[1], values[2])
        self.segments: list[Segment] = []
        self.warnings: list[str] = []

    def fail(self, line: int, problem: str) -> NoReturn:
        raise SpecError(f"{self.source}: line {line}: {problem}")

    def warn(self, line: int, problem: str) -> None:
        self.warnings.append(one_line(f"{self.source}: line {line}: {problem}"))

    def read(self, text: str) -> Program:
        if text.startswith("\ufeff"):
            text = text[1:]
        for n, line in enumerate(text.split("\n"), 1):
            if "(" in line or ";" in line or ")" in line:
                line = COMMENT.sub(" ", line)
                if "(" in line:
                    self.fail(n, "a comment '(' not closed on its line, or nested")
                if ")" in line:
                    self.fail(n, "a ')' outside a comment")
            code = line.strip()
            if not code or code[0] in "/%":  # blank, block delete (switch on), tape marks
                continue
            if not code.isascii():
                self.diagnose(n, code)
            code = code.upper()
            if code[0] == "O":
                if PROGRAM_NUMBER.fullmatch(code):
                    continue
                self.unsupported(n, "an O-word (subroutines, loops, conditionals)", code)
                continue
            if not BLOCK.fullmatch(code):
                if EXPRESSION.search(code):
                    self.unsupported(n, "parameters and expressions (#, [ ])", code)
                    continue
                self.diagnose(n, code)
            if self.block(n, WORD.findall(code)):
                break
        if not self.segments:
            raise SpecError(f"{self.source}: no cutting or rapid moves")
        units = self.units_used.pop() if len(self.units_used) == 1 else "mixed"
        segments, warned = tuple(self.segments), tuple(self.warnings)
        return Program(segments, self.source, warned, units, self.pivot)

    def unsupported(self, n: int, what: str, code: str) -> None:
        """A whole line the reader cannot interpret: an error, or skipped with a warning."""
        if self.strict:
            self.fail(n, f"{what} not supported")
        moved = bool(NAMES_AXIS.search(code)) or code[0] == "O"
        self.skip(n, f"{what} not supported", moved)

    def skip(self, n: int, why: str, moved: bool) -> None:
        if moved:
            self.known = False
            why += "; the tool's position is unknown until the next move"
        self.warn(n, f"skipped the block: {why}")

    def diagnose(self, n: int, code: str) -> NoReturn:
        """Name the first thing in ``code`` that is not a word (a letter and a number)."""
        for at, char in enumerate(code):
            if not char.isascii():
                self.fail(n, f"unexpected {char!r} in {code[at : at + 20]!r}")
        at = 0
        while at < len(code):
            if code[at].isspace():
                at += 1
                continue
            word = WORD.match(code, at)
            if word:
                at = word.end()
                continue
            if code[at] in string.ascii_uppercase:
                bad = BAD_NUMBER.match(code, at + 1)
                assert bad is not None  # the pattern matches the empty string too
                number = bad.group(1)
                if not number:
                    self.fail(n, f"{code[at]} with no number after it")
                self.fail(n, f"bad number {code[at] + number!r} (digits, one '.', no exponent)")
            self.fail(n, f"unexpected {code[at]!r} in {code[at : at + 20]!r}")
        self.fail(n, f"cannot read {code[:40]!r}")  # pragma: no cover - BLOCK and WORD agree

    def block(self, n: int, words: list[tuple[str, str]]) -> bool:
        """Run one block; True when it ends the program (M2, M30)."""
        fields = dict(words)
        if len(fields) == len(words):  # one word of each letter, as most blocks have
            g, m = fields.pop("G", None), fields.pop("M", None)
            gs, ms = ([g] if g else []), ([m] if m else [])
        else:
            gs, ms, fields = [], [], {}
            for letter, number in words:
                if letter == "G":
                    gs.append(number)
                elif letter == "M":
                    ms.append(number)
                elif letter in fields and letter in VALUE_LETTERS:
                    self.fail(n, f"{letter} twice in one block")
                else:
                    fields[letter] = number
        values = {letter: float(fields[letter]) for letter in fields.keys() & VALUE_LETTERS}
        for letter in fields.keys() - KNOWN_LETTERS:
            if self.strict:
                self.fail(n, f"unknown word {letter}{fields[letter]}")
            self.warn(n, f"skipped the unknown word {letter}{fields[letter]}")
        seen: dict[str, str] = {}  # modal group -> the G number that set it in this block
        skipped: list[str] = []
        moves = dwell = ends = False
        for number in gs:  # modal settings take effect before the block's move
            code = _tenths(number)
            group = _GROUPS.get(code)
            if group:
                if group in seen:
                    self.fail(n, f"G{seen[group]} and G{number} in one block")
                seen[group] = number
                if group == "motion":
                    self.motion = MOTION.get(code, "cycle")
                    if code in CYCLES:
                        skipped.append(MOVES[code])
                        moves = True
                elif group == "plane":
                    self.plane = PLANES[code]
                elif group == "distance":
                    self.incremental = DISTANCE[code]
                elif group == "arc distance":
                    self.centre_relative = ARC_DISTANCE[code]
                else:
                    self.units = UNITS[code]
            elif code == CANCEL_CYCLE:  # ends a cycle; otherwise it changes nothing
                if self.motion == "cycle":
                    self.motion = None
            elif code == DWELL:
                dwell = True
            elif code in UNSAFE:
                self.fail(n, f"{UNSAFE[code]} is not supported")
            elif code in MOVES:
                skipped.append(MOVES[code])
                moves = True
            elif code not in IGNORED_G:
                skipped.append(f"G{number} (unknown)")
        for number in ms:
            code = _tenths(number)
            if code in END:
                ends = True
            elif code == 980:
                skipped.append("M98 (subprogram call)")
                moves = True
            elif code == 990:
                skipped.append("M99 (subprogram return)")

        if skipped and self.strict:
            self.fail(n, f"{skipped[0]} is not supported")
        if skipped:
            named = not values.keys().isdisjoint(AXIS_INDEX)
            self.skip(n, ", ".join(skipped) + " not supported", moves or named)
            return ends
        if not values:
            return ends
        if dwell:
            self.fail(n, "G4 (dwell) with axis or arc words")
        if self.motion is None:
            first = next(letter for letter in LETTER_ORDER if letter in values)
            self.fail(n, f"{first} before any motion mode (G0, G1, G2 or G3)")
        if self.motion == "cycle":
            self.skip(n, "the coordinates of a canned cycle, which is not supported", True)
            return ends
        arc = self.motion in ("cw", "ccw")
        if not arc:
            stray = [letter for letter in OFFSETS + "R" if letter in values]
            if stray:
                words_ = ", ".join(stray)
                if self.strict:
                    self.fail(n, f"{words_} in a G0 or G1 block (arcs only)")
                self.warn(n, f"skipped {words_}: arc words in a G0 or G1 block")
                if values.keys().isdisjoint(AXIS_INDEX):
                    return ends
        self.move(n, values, arc)
        return ends

    def move(self, n: int, values: dict[str, float], arc: bool) -> None:
        scale = INCH if self.units == "inch" else 1.0
        incremental = self.incremental
        here, turned = self.xyz, self.abc
        target, turns = list(here), turned
        for i, letter in LINEAR:
            if letter in values:
                value = values[letter] * scale
                if incremental:
                    value += target[i]
                if not -LIMIT <= value <= LIMIT:
                    self.fail(n, f"{letter} = {value:.6g} mm leaves a bounding box of 1 km")
                target[i] = value
        if "A" in values or "B" in values or "C" in values:
            rotary = list(turned)
            for i, letter in enumerate(ROTARY):
                if letter in values:
                    value = values[letter] + rotary[i] if incremental else values[letter]
                    if not -LIMIT <= value <= LIMIT:
                        self.fail(n, f"{letter} = {value:.6g} degrees is beyond 1e6 degrees")
                    rotary[i] = value
            turns = (rotary[0], rotary[1], rotary[2])
        end = (target[0], target[1], target[2])
        self.units_used.add(self.units)
        if self.known:
            if arc:
                self.segments.append(self.arc(n, values, scale, here, end, turned, turns))
            elif end != here or turns != turned:
                kind = "rapid" if self.motion == "rapid" else "line"
                self.segments.append(
                    Segment(kind, here, end, n, None, None, 0.0, turned, turns, self.pivot)
                )
        self.xyz, self.abc, self.known = end, turns, True

    def arc(
        self,
        n: int,
        values: dict[str, float],
        scale: float,
        here: Point,
        target: Point,
        turned: Point,
        turns: Point,
    ) -> Segment:
        a, b, k = self.plane
        ccw = self.motion == "ccw"
        sa, sb, ea, eb = here[a], here[b], target[a], target[b]
        chord = math.hypot(ea - sa, eb - sb)
        offsets = (OFFSETS[a], OFFSETS[b])
        centred = offsets[0] in values or offsets[1] in values
        if OFFSETS[k] in values:
            plane = {170: "XY (G17)", 180: "ZX (G18)", 190: "YZ (G19)"}
            name = plane[next(c for c, p in PLANES.items() if p == self.plane)]
            if self.strict:
                self.fail(n, f"{OFFSETS[k]} is not an arc offset in the {name} plane")
            self.warn(n, f"skipped {OFFSETS[k]}: not an arc offset in the {name} plane")
        if "R" in values:
            if centred:
                self.fail(n, f"an arc with both R and {offsets[0]}, {offsets[1]}")
            radius = values["R"] * scale
            if not 0.0 < abs(radius) <= LIMIT:
                self.fail(n, f"arc radius R = {radius:.6g} mm: not 0, at most 1e6 mm")
            if chord <= CLOSE * max(1.0, abs(radius)):
                self.fail(n, "an R arc that ends where it starts (a full circle needs I, J, K)")
            size = abs(radius)
            if chord - 2.0 * size > max(RADIUS_TOLERANCE, 1e-4 * size):
                self.fail(n, f"arc radius {size:.3f} is too short for the chord {chord:.3f}")
            rise = math.sqrt(max(size * size - chord * chord / 4.0, 0.0))
            side = rise if ccw == (radius > 0.0) else -rise  # left of the chord for short G3
            ca = (sa + ea) / 2.0 - side * (eb - sb) / chord
            cb = (sb + eb) / 2.0 + side * (ea - sa) / chord
        else:
            if not centred:
                self.fail(n, f"an arc with neither {offsets[0]}, {offsets[1]} nor R")
            oa, ob = values.get(offsets[0], 0.0) * scale, values.get(offsets[1], 0.0) * scale
            if not (abs(oa) <= LIMIT and abs(ob) <= LIMIT):
                self.fail(n, f"arc offset {offsets[0]}, {offsets[1]} beyond 1e6 mm (1 km)")
            ca, cb = (sa + oa, sb + ob) if self.centre_relative else (oa, ob)
            first, last = math.hypot(sa - ca, sb - cb), math.hypot(ea - ca, eb - cb)
            if first == 0.0:
                self.fail(n, "an arc of radius 0 (its centre is its start)")
            if abs(first - last) > max(RADIUS_TOLERANCE, 1e-4 * max(first, last)):
                self.fail(
                    n, f"arc radius mismatch: {first:.3f} at the start, {last:.3f} at the end"
                )
        radius = math.hypot(sa - ca, sb - cb)
        if chord <= CLOSE * max(1.0, radius):
            angle = TWO_PI
        else:
            turn = math.atan2(eb - cb, ea - ca) - math.atan2(sb - cb, sa - ca)
            angle = (turn if ccw else -turn) % TWO_PI or TWO_PI
        centre = list(here)
        centre[a], centre[b] = ca, cb
        normal = NORMALS[k] if ccw else NEGATIVE_NORMALS[k]
        centre_ = (centre[0], centre[1], centre[2])
        return Segment("arc", here, target, n, centre_, normal, angle, turned, turns, self.pivot)


@functools.lru_cache(maxsize=1024)
def _tenths(number: str) -> int:
    """G and M numbers in tenths (G90.1 -> 901); -1 for what no code is (G1.55, G-1)."""
    value = float(number)
    if not 0.0 <= value < 1e4:
        return -1
    tenths = round(value * 10.0)
    return tenths if abs(value * 10.0 - tenths) < 1e-6 else -1


_GROUPS = {
    **dict.fromkeys([*MOTION, *CYCLES], "motion"),
    **dict.fromkeys(PLANES, "plane"),
    **dict.fromkeys(DISTANCE, "distance"),
    **dict.fromkeys(ARC_DISTANCE, "arc distance"),
    **dict.fromkeys(UNITS, "units"),
}
