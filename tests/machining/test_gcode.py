"""The G-code reader: exact segments for each motion, plane and format, and errors by line."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swept.errors import SpecError
from swept.machining.gcode import UNSAFE, Program, Segment, parse_gcode, read_gcode

ORIGIN = (0.0, 0.0, 0.0)
R2 = math.sqrt(0.5)


def segments(text: str, **options) -> tuple[Segment, ...]:
    return parse_gcode(text, **options).segments


def ends(program: tuple[Segment, ...]) -> list[tuple]:
    return [(s.kind, s.start, s.end, s.line) for s in program]


def test_rectangle_of_lines():
    text = "G90 G21\nG0 X0 Y0 Z5\nG1 Z-1 F200\nG1 X40\nY20\nX0\nY0\n"
    assert ends(segments(text)) == [
        ("line", (0.0, 0.0, 5.0), (0.0, 0.0, -1.0), 3),
        ("line", (0.0, 0.0, -1.0), (40.0, 0.0, -1.0), 4),
        ("line", (40.0, 0.0, -1.0), (40.0, 20.0, -1.0), 5),
        ("line", (40.0, 20.0, -1.0), (0.0, 20.0, -1.0), 6),
        ("line", (0.0, 20.0, -1.0), (0.0, 0.0, -1.0), 7),
    ]


def test_first_move_places_the_tool_unless_a_start_is_given():
    assert ends(segments("G0 X1 Y2\nG1 X5")) == [("line", (1.0, 2.0, 0.0), (5.0, 2.0, 0.0), 2)]
    placed = segments("G0 X1 Y2\nG1 X5", start=(0.0, 0.0, 9.0))
    assert ends(placed) == [
        ("rapid", (0.0, 0.0, 9.0), (1.0, 2.0, 9.0), 1),
        ("line", (1.0, 2.0, 9.0), (5.0, 2.0, 9.0), 2),
    ]


def test_incremental_distances():
    text = "G0 X10 Y10 Z0\nG91\nG1 X5\nY-2.5 Z-1\nG90 X0"
    assert ends(segments(text)) == [
        ("line", (10.0, 10.0, 0.0), (15.0, 10.0, 0.0), 3),
        ("line", (15.0, 10.0, 0.0), (15.0, 7.5, -1.0), 4),
        ("line", (15.0, 7.5, -1.0), (0.0, 7.5, -1.0), 5),
    ]


def test_inches_are_converted_with_their_arc_words():
    program = parse_gcode("G20 G0 X0 Y0 Z0\nG1 X1\nG3 X0 Y1 I-1 J0\nG2 X-1 Y0 R1")
    assert program.units == "inch"
    line, arc, r_arc = program.segments
    assert line.end == (25.4, 0.0, 0.0)
    assert arc.centre == (0.0, 0.0, 0.0) and arc.end == (0.0, 25.4, 0.0)
    assert arc.radius == pytest.approx(25.4) and arc.angle == pytest.approx(math.pi / 2)
    assert r_arc.radius == pytest.approx(25.4) and r_arc.end == (-25.4, 0.0, 0.0)
    assert parse_gcode("G0 X0\nG1 X1\nG20 X1").units == "mixed"


# (plane, code, start, end, centre offsets, expected midpoint): a quarter turn about the origin,
# whose midpoint is start rotated by 45 degrees about the plane normal (+ for G3, - for G2).
QUARTERS = [
    ("G17", "G3", (10, 0, 0), "X0 Y10", "I-10 J0", (10 * R2, 10 * R2, 0), (0, 0, 1)),
    ("G17", "G2", (10, 0, 0), "X0 Y-10", "I-10 J0", (10 * R2, -10 * R2, 0), (0, 0, -1)),
    ("G18", "G3", (10, 0, 0), "X0 Z-10", "I-10 K0", (10 * R2, 0, -10 * R2), (0, 1, 0)),
    ("G18", "G2", (10, 0, 0), "X0 Z10", "I-10 K0", (10 * R2, 0, 10 * R2), (0, -1, 0)),
    ("G19", "G3", (0, 10, 0), "Y0 Z10", "J-10 K0", (0, 10 * R2, 10 * R2), (1, 0, 0)),
    ("G19", "G2", (0, 10, 0), "Y0 Z-10", "J-10 K0", (0, 10 * R2, -10 * R2), (-1, 0, 0)),
]


@pytest.mark.parametrize("plane, code, start, target, offsets, middle, normal", QUARTERS)
def test_quarter_arcs_turn_the_right_way_in_each_plane(
    plane, code, start, target, offsets, middle, normal
):
    x, y, z = start
    (arc,) = segments(f"G0 X{x} Y{y} Z{z}\n{plane} {code} {target} {offsets}")
    assert arc.kind == "arc" and arc.normal == normal
    assert arc.centre == ORIGIN and arc.angle == pytest.approx(math.pi / 2)
    points = arc.point(np.array([0.0, 0.5, 1.0]))
    np.testing.assert_allclose(points[0], start, atol=1e-12)
    np.testing.assert_allclose(points[1], middle, atol=1e-12)
    np.testing.assert_allclose(points[2], arc.end, atol=1e-12)
    # the sense, independently: start x middle points along the G3 plane normal
    axis = {"G17": (0, 0, 1), "G18": (0, 1, 0), "G19": (1, 0, 0)}[plane]
    sense = np.dot(np.cross(points[0], points[1]), axis)
    assert sense > 0 if code == "G3" else sense < 0
    assert arc.length == pytest.approx(5 * math.pi) and arc.advance == 0.0


def test_clockwise_quarter_in_xy_seen_from_plus_z():
    (arc,) = segments("G0 X10 Y0\nG2 X0 Y-10 I-10 J0")
    quarter = arc.point(np.linspace(0, 1, 5))
    angles = np.unwrap(np.arctan2(quarter[:, 1], quarter[:, 0]))
    assert np.all(np.diff(angles) < 0)  # clockwise: the polar angle falls
    np.testing.assert_allclose(np.hypot(quarter[:, 0], quarter[:, 1]), 10.0)


@pytest.mark.parametrize(
    "code, radius, angle, centre",
    [
        ("G3", "10", math.pi / 2, (0.0, 0.0, 0.0)),
        ("G3", "-10", 3 * math.pi / 2, (10.0, 10.0, 0.0)),
        ("G2", "10", math.pi / 2, (10.0, 10.0, 0.0)),
        ("G2", "-10", 3 * math.pi / 2, (0.0, 0.0, 0.0)),
    ],
)
def test_radius_arcs_short_and_long(code, radius, angle, centre):
    (arc,) = segments(f"G0 X10 Y0\n{code} X0 Y10 R{radius}")
    assert arc.angle == pytest.approx(angle)
    np.testing.assert_allclose(arc.centre, centre, atol=1e-12)
    np.testing.assert_allclose(arc.point(np.array([1.0]))[0], (0.0, 10.0, 0.0), atol=1e-12)


def test_semicircle_within_the_radius_tolerance():
    (arc,) = segments("G0 X0 Y0\nG2 X20.001 Y0 R10")  # chord 20.001 > 2R by less than 0.002
    assert arc.angle == pytest.approx(math.pi) and arc.centre[0] == pytest.approx(10.0005)


def test_full_circles():
    (arc,) = segments("G0 X10 Y0\nG2 X10 Y0 I-10 J0")
    assert arc.angle == 2 * math.pi and arc.length == pytest.approx(20 * math.pi)
    np.testing.assert_allclose(arc.point(np.array([0.5]))[0], (-10.0, 0.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(arc.point(np.array([0.25]))[0], (0.0, -10.0, 0.0), atol=1e-12)
    (bare,) = segments("G0 X10 Y0\nG3 I-10")  # no axis words: it ends where it starts
    assert bare.angle == 2 * math.pi and bare.end == (10.0, 0.0, 0.0)


def test_helix():
    (arc,) = segments("G0 X10 Y0 Z0\nG3 X-10 Y0 Z-4 I-10 J0")
    assert arc.advance == -4.0 and arc.angle == pytest.approx(math.pi)
    assert arc.length == pytest.approx(math.hypot(10 * math.pi, 4.0))
    np.testing.assert_allclose(arc.point(np.array([0.5]))[0], (0.0, 10.0, -2.0), atol=1e-12)
    (turns,) = segments("G0 X10 Y0 Z0\nG2 X10 Y0 Z-3 I-10")  # a full turn of pitch 3
    assert turns.angle == 2 * math.pi and turns.advance == 3.0  # along the normal, -Z
    np.testing.assert_allclose(turns.point(np.array([0.5]))[0], (-10, 0, -1.5), atol=1e-12)


def test_absolute_arc_centres():
    (arc,) = segments("G0 X15 Y5\nG90.1 G3 X5 Y15 I5 J5")
    assert arc.centre == (5.0, 5.0, 0.0) and arc.angle == pytest.approx(math.pi / 2)


def test_comments_numbers_block_delete_and_compact_words():
    text = """%
O1234 (PART 7; rev B)
(a header comment)
N10 G90 G17 G21 G40 G49 G80 G54 G64 G94
n20 g0x1y2z3 ; rapid, compactly
/N30 G1 X99
N40 G1 (mid-line comment) X+3. Y.5 F100 S1000 T1 M3 M8
N50 G1 X-2.5 Y-.5 M9
%
"""
    assert ends(segments(text)) == [
        ("line", (1.0, 2.0, 3.0), (3.0, 0.5, 3.0), 7),
        ("line", (3.0, 0.5, 3.0), (-2.5, -0.5, 3.0), 8),
    ]


def test_modal_motion_repeats_and_switches():
    text = "G0 X0 Y0\nX1\nG1 X2\nX3\nG0 X4\nX5"
    kinds = [s.kind for s in segments(text)]
    assert kinds == ["rapid", "line", "line", "rapid", "rapid"]


def test_zero_length_moves_make_no_segment():
    assert ends(segments("G0 X0 Y0 Z0\nG1 X0\nG91 G1 X0 Y0\nG0 Z0\nG90 G1 X1")) == [
        ("line", ORIGIN, (1.0, 0.0, 0.0), 5)
    ]


def test_dwell_makes_no_motion():
    assert len(segments("G0 X0\nG1 X1\nG4 P0.5\nX2")) == 2


def test_rotary_words_are_recorded():
    text = "G0 X0 Y0 Z0 A0\nG1 X10 A90 B-15.5\nG20 G91 C10 A-45\nG90 G21 X10 A45"
    first, second = segments(text)
    assert first.rotary_start == ORIGIN and first.rotary_end == (90.0, -15.5, 0.0)
    assert second.start == second.end == (10.0, 0.0, 0.0) and second.length == 0.0
    assert second.rotary_end == (45.0, -15.5, 10.0)  # G20 does not scale degrees


def test_the_program_ends_at_m30():
    assert len(segments("G0 X0\nG1 X1\nM30\nG1 X5 this is never read ###")) == 1


def test_lenient_reads_warn_and_skip():
    text = "\n".join(
        [
            "G0 X0 Y0 Z10",  # 1
            "G1 X10 E5",  # 2: E is skipped, X is kept
            "G91 G28 Z0",  # 3: skipped; the position is unknown; G91 still takes effect
            "G90 G0 X20 Y20 Z10",  # 4: places the tool, no segment
            "G81 X1 Y1 Z-3 R2 F50",  # 5: a canned cycle: skipped
            "X2 Y2",  # 6: the cycle repeats: skipped
            "G80",  # 7
            "G0 X30 Y30 Z10",  # 8: places the tool
            "G1 X40",  # 9
            "M98 P100",  # 10
            "G1 X50",  # 11: placed
            "G1 X60",  # 12
        ]
    )
    with pytest.raises(SpecError, match="line 2: unknown word E5"):
        parse_gcode(text)
    program = parse_gcode(text, "part.nc", strict=False)
    assert ends(program.segments) == [
        ("line", (0.0, 0.0, 10.0), (10.0, 0.0, 10.0), 2),
        ("line", (30.0, 30.0, 10.0), (40.0, 30.0, 10.0), 9),
        ("line", (50.0, 30.0, 10.0), (60.0, 30.0, 10.0), 12),
    ]
    warnings = program.warnings
    assert warnings[0] == "part.nc: line 2: skipped the unknown word E5"
    assert warnings[1].startswith("part.nc: line 3: skipped the block: G28 (return home)")
    assert "position is unknown" in warnings[1]
    assert warnings[2].startswith("part.nc: line 5: skipped the block: G81 (canned cycle)")
    assert warnings[3].startswith("part.nc: line 6: skipped the block: the coordinates")
    assert warnings[4].startswith("part.nc: line 10: skipped the block: M98")
    assert len(warnings) == 5


def test_lenient_reads_skip_expressions_and_o_words():
    program = parse_gcode("G0 X0\n#1 = 5\nG1 X1\no100 call\nG1 X2\nX3", strict=False)
    assert [w.split(": ", 2)[1] for w in program.warnings] == ["line 2", "line 4"]
    assert ends(program.segments) == [
        ("line", ORIGIN, (1.0, 0.0, 0.0), 3),
        ("line", (2.0, 0.0, 0.0), (3.0, 0.0, 0.0), 6),
    ]


@pytest.mark.parametrize("code", ["G41 D1", "G42", "G41.1 D3", "G68 X0 Y0 R30", "G51 P2", "G92 X0"])
@pytest.mark.parametrize("strict", [True, False])
def test_unsafe_codes_are_errors_even_when_lenient(code, strict):
    with pytest.raises(SpecError, match=r"^<gcode>: line 2: G\d+(\.\d)? \(.*not supported"):
        parse_gcode(f"G0 X0\n{code}\nG1 X1", strict=strict)
    assert 410 in UNSAFE and 420 in UNSAFE


BAD = [
    ("G1 X--1", r"line 2: bad number 'X--1'"),
    ("G1.5.3 X1", r"line 2: bad number 'G1.5.3'"),
    ("G1 X1e-3", r"line 2: bad number 'X1E-3'"),
    ("G1 X", r"line 2: X with no number"),
    ("G1 X1 Y2 @", r"line 2: unexpected '@'"),
    ("G1 X1 \x00", r"line 2: unexpected '\\x00'"),
    ("G1 X1 é", r"line 2: unexpected 'é'"),
    ("G1 X1 (open comment", r"line 2: a comment '\(' not closed"),
    ("G1 X1 (a (b) c)", r"line 2: a comment '\(' not closed on its line, or nested"),
    ("G1 X1 )", r"line 2: a '\)' outside a comment"),
    ("G2 X0 Y10", r"line 2: an arc with neither I, J nor R"),
    ("G2 X0 Y10 R10 I5", r"line 2: an arc with both R and I, J"),
    ("G3 X0 Y10.05 I-10", r"line 2: arc radius mismatch: 10.000 at the start, 10.050 at the end"),
    ("G3 X0 Y10 I0 J0", r"line 2: an arc of radius 0"),
    ("G2 X-20 Y0 R5", r"line 2: arc radius 5.000 is too short for the chord 30.000"),
    ("G2 X10 Y0 R5", r"line 2: an R arc that ends where it starts"),
    ("G2 X0 Y10 R0", r"line 2: arc radius R = 0 mm"),
    ("G17 G2 X0 Y10 I-10 K1", r"line 2: K is not an arc offset in the XY \(G17\) plane"),
    ("G1 X1 I2", r"line 2: I in a G0 or G1 block"),
    ("G1 X2000000", r"line 2: X = 2e\+06 mm leaves a bounding box of 1 km"),
    ("G20 G1 Y40000", r"line 2: Y = 1.016e\+06 mm leaves a bounding box of 1 km"),
    ("G1 X" + "9" * 400, r"line 2: X = inf mm leaves a bounding box of 1 km"),
    ("G1 A1234567", r"line 2: A = 1.23457e\+06 degrees"),
    ("G0 G1 X1", r"line 2: G0 and G1 in one block"),
    ("G90 G91 X1", r"line 2: G90 and G91 in one block"),
    ("G1 X1 X2", r"line 2: X twice in one block"),
    ("G4 P1 X3", r"line 2: G4 \(dwell\) with axis"),
    ("G28 Z0", r"line 2: G28 \(return home\) is not supported"),
    ("G83 Z-5 Q1 R1", r"line 2: G83 \(canned cycle\) is not supported"),
    ("G53 G0 Z0", r"line 2: G53 .* is not supported"),
    ("G7", r"line 2: G7 \(unknown\) is not supported"),
    ("G1.55", r"line 2: G1.55 \(unknown\) is not supported"),
    ("M98 P1000", r"line 2: M98 \(subprogram call\) is not supported"),
    ("U5", r"line 2: unknown word U5"),
    ("#100 = 3", r"line 2: parameters and expressions"),
    ("G1 X[1+2]", r"line 2: parameters and expressions"),
    ("o100 sub", r"line 2: an O-word"),
]


@pytest.mark.parametrize("line, message", BAD)
def test_errors_name_the_line(line, message):
    with pytest.raises(SpecError, match=r"^<gcode>: " + message) as error:
        parse_gcode(f"G0 X10 Y0 Z0\n{line}\nG1 X1")
    assert "\n" not in str(error.value)


def test_coordinates_before_a_motion_mode():
    with pytest.raises(SpecError, match=r"^p: line 3: X before any motion mode"):
        parse_gcode("G90\n(start)\nX10 Y5", "p")


@pytest.mark.parametrize(
    "text", ["", "\n\n", "(only)\n; comments\n%\n", "G0 X1 Y1", "G90 G21\nM30", "G0 X1\nM2\nG1 X2"]
)
def test_programs_without_moves(text):
    with pytest.raises(SpecError, match=r"^<gcode>: no cutting or rapid moves$"):
        parse_gcode(text)


def test_start_is_checked():
    with pytest.raises(SpecError, match="start"):
        parse_gcode("G1 X1", start=(0.0, 0.0))
    with pytest.raises(SpecError, match="start"):
        parse_gcode("G1 X1", start=(0.0, 0.0, math.inf))


def test_lenient_reads_still_refuse_bad_text():
    with pytest.raises(SpecError, match="line 1: bad number"):
        parse_gcode("G1 X1.2.3", strict=False)


def test_read_gcode(tmp_path):
    path = tmp_path / "part.nc"
    path.write_bytes(b"\xef\xbb\xbf(bom)\r\nG0 X0 Y0\r\nG1 X1\r\n")
    program = read_gcode(path)
    assert isinstance(program, Program) and program.source == str(path)
    assert ends(program.segments) == [("line", ORIGIN, (1.0, 0.0, 0.0), 3)]
    path.write_bytes(b"G0 X0\nG1 X1 Q\xff\n")
    with pytest.raises(SpecError, match=r"part.nc: not UTF-8 text \(byte 0xff at offset 13\)"):
        read_gcode(path)
    path.write_bytes(b"")
    with pytest.raises(SpecError, match="part.nc: the file is empty"):
        read_gcode(path)
    path.write_bytes(b"G0 X0\0\0\1")
    with pytest.raises(SpecError, match="part.nc: binary data"):
        read_gcode(path)
    path.write_text("(just a comment)\n")
    with pytest.raises(SpecError, match="part.nc: no cutting or rapid moves"):
        read_gcode(path)
    with pytest.raises(SpecError, match="missing.nc: no such file"):
        read_gcode(tmp_path / "missing.nc")
    with pytest.raises(SpecError, match="a folder"):
        read_gcode(tmp_path)


def test_segment_basics():
    line = Segment("line", ORIGIN, (3.0, 4.0, 0.0), 1)
    assert line.length == 5.0 and line.advance == 0.0
    np.testing.assert_allclose(line.point(np.array([0.5])), [[1.5, 2.0, 0.0]])
    with pytest.raises(ValueError, match="no radius"):
        line.radius  # noqa: B018
    with pytest.raises(ValueError, match="kind"):
        Segment("spline", ORIGIN, ORIGIN, 1)
    with pytest.raises(ValueError, match="arc needs"):
        Segment("arc", ORIGIN, ORIGIN, 1)


# Random absolute programs of lines and arcs, with centres and ends consistent to the
# printed precision: every segment starts and ends where the program says, and they chain.
COORD = st.floats(-300, 300, allow_nan=False)
PLANE_AXES = {"G17": (0, 1, 2), "G18": (2, 0, 1), "G19": (1, 2, 0)}


@st.composite
def moves(draw):
    position = [0.0, 0.0, 0.0]
    lines, expected = ["G90 G91.1 G21 G17", "G0 X0 Y0 Z0"], []
    for _ in range(draw(st.integers(1, 10))):
        code = draw(st.sampled_from(["G1", "G2", "G3"]))
        if code == "G1":
            end = [round(draw(COORD), 4) for _ in range(3)]
            lines.append(f"G1 X{end[0]:.4f} Y{end[1]:.4f} Z{end[2]:.4f}")
            expected.append(None)
        else:
            plane = draw(st.sampled_from(sorted(PLANE_AXES)))
            a, b, k = PLANE_AXES[plane]
            radius = draw(st.floats(1, 200))
            phase = draw(st.floats(0, 2 * math.pi))
            turn = draw(st.floats(0.01, 2 * math.pi - 0.01))
            centre = [
                position[a] - radius * math.cos(phase),
                position[b] - radius * math.sin(phase),
            ]
            swing = phase + (turn if code == "G3" else -turn)
            end = list(position)
            end[a] = round(centre[0] + radius * math.cos(swing), 6)
            end[b] = round(centre[1] + radius * math.sin(swing), 6)
            end[k] = round(draw(COORD), 4)
            words = {"XYZ"[i]: end[i] for i in range(3)}
            words["IJK"[a]] = centre[0] - position[a]
            words["IJK"[b]] = centre[1] - position[b]
            lines.append(f"{plane} {code} " + " ".join(f"{w}{v:.6f}" for w, v in words.items()))
            expected.append(turn)
        position = end
    return "\n".join(lines), expected


@settings(max_examples=150, deadline=None)
@given(moves())
def test_random_programs_chain_and_end_where_they_say(case):
    text, turns = case
    try:
        program = parse_gcode(text)
    except SpecError as error:  # only a program of zero-length lines has no moves
        assert "no cutting or rapid moves" in str(error) and all(t is None for t in turns)
        return
    for segment in program.segments:
        size = max(1.0, *map(abs, segment.start), *map(abs, segment.end))
        at = segment.point(np.array([0.0, 1.0]))
        np.testing.assert_allclose(at[0], segment.start, rtol=1e-9, atol=1e-9 * size)
        np.testing.assert_allclose(at[1], segment.end, rtol=1e-9, atol=1e-9 * size)
        if segment.kind == "arc":
            middle = segment.point(np.array([0.5]))[0] - np.array(segment.centre)
            in_plane = middle - np.dot(middle, segment.normal) * np.array(segment.normal)
            assert np.linalg.norm(in_plane) == pytest.approx(segment.radius, abs=1e-5)
    for before, after in zip(program.segments, program.segments[1:]):
        assert before.end == after.start
    arcs = [s for s in program.segments if s.kind == "arc"]
    wanted = [t for t in turns if t is not None]
    assert len(arcs) == len(wanted)
    for arc, turn in zip(arcs, wanted):
        assert arc.angle == pytest.approx(turn, abs=1e-4)


GCODE_CHARACTERS = "GMXYZIJKRABCFNOPgxyz0123456789.-+ ()%;/#[]e\t\n"


@settings(max_examples=400, deadline=None)
@given(
    st.one_of(st.text(st.sampled_from(GCODE_CHARACTERS), max_size=80), st.text(max_size=40)),
    st.booleans(),
)
def test_junk_parses_or_is_a_spec_error(text, strict):
    try:
        program = parse_gcode("G0 X0 Y0 Z0\n" + text, strict=strict)
    except SpecError as error:
        assert "\n" not in str(error)
    else:
        assert all(segment.kind in ("rapid", "line", "arc") for segment in program.segments)
