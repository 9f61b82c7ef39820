"""Fuzzing swept's input: random specs from the spec format's grammar, random bytes, and the
properties every one of them must keep (used by tests/test_fuzz.py and, for many more
cases, by benchmarks/fuzz_specs.py).

A case ends in exactly one of: ``ok`` (loaded, or the command exited 0), ``refused`` (a
one-line SpecError, or exit status 2 with one line on stderr), ``internal`` (anything else:
another exception, exit status 1, a traceback, a second stderr line), ``hang`` (past the
case's time budget) or ``outside`` (a file appeared outside --out).
"""

from __future__ import annotations

import json
import math
import os
import random
import time
from collections.abc import Callable
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from io import StringIO
from pathlib import Path

from hypothesis import strategies as st

import swept
from swept.deadline import TimeLimit, deadline
from swept.errors import SpecError

# -- TOML out of Python values (tomllib only reads) ------------------------------------


def toml_string(text: str) -> str:
    """A TOML basic string: quote, backslash and control characters escaped."""
    out = []
    for c in text:
        if c in '"\\':
            out.append("\\" + c)
        elif ord(c) < 0x20 or ord(c) == 0x7F:
            out.append(f"\\u{ord(c):04x}")
        else:
            out.append(c)
    return '"' + "".join(out) + '"'


def toml_key(key: str) -> str:
    bare = key and all(c.isascii() and (c.isalnum() or c in "_-") for c in key)
    return key if bare else toml_string(key)


def toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        return repr(value) if math.isfinite(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, str):
        return toml_string(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"no TOML for {value!r}")


def toml_document(spec: dict) -> str:
    """Top-level scalars and inline values, then [tables], then [[arrays of tables]]."""
    head, tables, arrays = [], [], []
    for key, value in spec.items():
        if isinstance(value, dict) and key != "variables":
            body = "".join(f"{toml_key(k)} = {toml_value(v)}\n" for k, v in value.items())
            tables.append(f"[{toml_key(key)}]\n{body}")
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for item in value:
                body = "".join(f"{toml_key(k)} = {toml_value(v)}\n" for k, v in item.items())
                arrays.append(f"[[{toml_key(key)}]]\n{body}")
        else:
            head.append(f"{toml_key(key)} = {toml_value(value)}\n")
    return "".join(head) + "\n".join(tables + arrays)


# -- the grammar --------------------------------------------------------------------------
# Plain Python over a random.Random: Hypothesis drives it through st.randoms() (replay and
# its example database), and the benchmark draws 10^4 cases from it without Hypothesis's
# per-draw cost.

HOSTILE_TEXT = [
    "__import__('os').system('touch PWNED')",
    "os.system('touch PWNED')",
    "open('PWNED', 'w')",
    "u.real",
    "(lambda: 1)()",
    "[x for x in (1,)]",
    "'text'",
    "1e999",
    "0x10",
    "1_000",
    "True",
    "None",
    "\uff45",
    "\uff50\uff49",
    "e\u0301",
    "x\u200b",
    "\u0000",
    "a\nb",
    "9**9**9",
    "((9**64)**64)**64",
    "exp(exp(exp(exp(exp(1)))))",
    "1" + "0" * 400,
    "1" + "0" * 5000,
    "sqrt(-1)",
    "asin(2)",
    "log(0)",
    "0**-1",
    "atan2(0, 0)",
    "2 + u^2",
    "u if u else 1",
    "__debug__",
    "-" * 3000 + "1",
    "(" * 300 + "1" + ")" * 300,
    "sin(" * 100 + "1" + ")" * 100,
    "(u + 1)**64 * (u + 1)**64",
    "u < 1",
    "",
    " ",
]
HOSTILE_NAMES = [
    ".",
    "..",
    "../escape",
    "a/b",
    "",
    ".hidden",
    "x" * 150,
    "\uff45",
    "__debug__",
    "__class__",
    "lambda",
    "pi",
    "sin",
    "arctan2",
    "numpy",
    "e",
    "I",
    "zoo",
    "9x",
    "a b",
    "a\nb",
    "\u0131",
]
PLAIN_NAMES = ["u", "v", "w", "r", "t", "s", "q1", "q2", "q3", "a", "x", "y", "z", "R"]
FUNCTIONS = ["sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "exp"]
FUNCTIONS += ["log", "sqrt", "abs", "deg"]
SAFE_FUNCTIONS = ["sin", "cos", "exp", "sqrt", "abs", "atan", "cosh", "deg"]
SPECIAL_NUMBERS = [0, 1, -1, 0.5, 1e-300, 1e300, 5e-324, 1.7976931348623157e308, 2**63, -(2**63)]
SPECIAL_NUMBERS += [10**400, float("inf"), float("-inf"), float("nan"), -0.0, 1e100, 1e101]


def one_in(rng: random.Random, n: int) -> bool:
    return rng.randrange(n) == 0


def random_number(rng: random.Random, small: bool = False) -> int | float:
    if small or rng.random() < 0.6:
        return rng.choice([rng.randint(-5, 5), round(rng.uniform(-5, 5), rng.randint(0, 6))])
    if rng.random() < 0.5:
        return rng.choice(SPECIAL_NUMBERS)
    return rng.choice([rng.randint(-(2**70), 2**70), rng.uniform(-1e20, 1e20), rng.random()])


def number_text(value) -> str:
    return repr(value) if isinstance(value, float) else str(value)


def random_expression(rng: random.Random, names: list[str], depth: int = 4, odd: int = 12) -> str:
    """Expression text over ``names``: a valid tree mostly, a hostile piece one leaf in
    ``odd`` (0: never)."""
    if depth <= 0 or rng.random() < 0.3:
        roll = rng.random()
        if odd and one_in(rng, odd):
            return (
                rng.choice(HOSTILE_TEXT) if rng.random() < 0.6 else number_text(random_number(rng))
            )
        if names and roll < 0.6:
            return rng.choice(names)
        return rng.choice(["pi", "e", "1", "2", "0", "0.5", "3", "1e-200", "10", "0.412"])
    a = random_expression(rng, names, depth - 1, odd)
    roll = rng.random()
    if roll < 0.45:
        operators = ["+", "-", "*", "/", "**"] + (["^", "%", "//"] if odd else [])
        b = random_expression(rng, names, depth - 1, odd)
        operator = rng.choice(operators)
        if operator == "**" and not odd:
            b = rng.choice(["2", "3"])
        return f"({a} {operator} {b})"
    if roll < 0.8:
        functions = FUNCTIONS if odd else SAFE_FUNCTIONS
        return f"{rng.choice(functions)}({a})"
    if roll < 0.9:
        return f"-({a})"
    b = random_expression(rng, names, depth - 1, odd)
    if odd and one_in(rng, 3):
        return f"{rng.choice(FUNCTIONS)}({a}, {b})"
    return f"atan2({a}, {b})"


def random_inequality(rng: random.Random, names: list[str]) -> str:
    f = random_expression(rng, names, 3, odd=0 if rng.random() < 0.9 else 6)
    limit = rng.choice(["1", "0", "2", "-1", "1/2", "pi", random_expression(rng, names, 1)])
    roll = rng.random()
    if roll < 0.7:
        return f"{f} {rng.choice(['<=', '>=', '==', '<', '>'])} {limit}"
    if roll < 0.9:
        return f"-1 <= {f} <= {limit}"
    return rng.choice([f"{f} != 1", f"{f} <= 1 >= 0", f, "1 <= 2"])


def random_name(rng: random.Random, wild: bool, pool=PLAIN_NAMES) -> str:
    if wild or one_in(rng, 15):
        roll = rng.random()
        if roll < 0.6:
            return rng.choice(HOSTILE_NAMES)
        return "".join(
            chr(rng.choice([rng.randint(32, 126), rng.randint(128, 0x3000)]))
            for _ in range(rng.randint(0, 5))
        )
    return rng.choice(pool)


def random_spec(rng: random.Random) -> dict:
    """A spec as a Python dict, from the keys of the spec format (swept.spec's models):
    mostly of the right shape with random expressions in it, one in eight of any shape."""
    wild = one_in(rng, 8)
    taken: set[str] = set()

    def names(count: int, pool=PLAIN_NAMES) -> list[str]:
        found = []
        for _ in range(count):
            name = random_name(rng, wild, pool)
            if name not in taken or one_in(rng, 20):
                found.append(name)
                taken.add(name)
        return found

    def scalar(known: list[str]):
        roll = rng.random()
        if roll < 0.2:
            return random_number(rng, small=not wild)
        if wild and roll < 0.25:
            return rng.choice([True, [1, 2], {"a": 1}])
        odd = 6 if wild or one_in(rng, 12) else 0  # one expression in twelve is hostile
        return random_expression(rng, known, rng.randint(0, 4), odd)

    def vector(known: list[str], size: int = 3) -> list:
        count = rng.randint(0, 4) if wild or one_in(rng, 30) else size
        return [scalar(known) for _ in range(count)]

    spec: dict = {"name": random_name(rng, True) if wild or one_in(rng, 15) else "t"}
    if rng.random() < 0.3:
        spec["description"] = random_name(rng, True) * rng.randint(0, 3)
    constants = {n: scalar([]) for n in names(rng.randint(0, 2), ["R", "A", "B", "c0"])}
    if constants:
        spec["constants"] = constants
    known = list(constants)
    parameters = {}
    for name in names(rng.randint(0, 5) if wild else rng.randint(3, 5)):
        if one_in(rng, 10):
            parameters[name] = vector(known, 2)
        else:
            parameters[name] = [rng.choice([0, -1, "-pi", 0.5]), rng.choice([1, 2, "pi", "2*pi"])]
    known += list(parameters)
    if parameters:
        spec["parameters"] = parameters
    kind = rng.choice(["parametric"] * 4 + ["implicit", "robot"] + ["wrong"] * wild)
    if kind == "parametric":
        point = vector(known)
        if len(point) == 3 and len(parameters) >= 3 and rng.random() < 0.7:
            point = [f"{p} + ({c})" for p, c in zip(parameters, point)]  # every one used
        spec["entity"] = {"type": "parametric", "point": point}
    elif kind == "implicit":
        pool = [n for n in ["x", "y", "z", "X", "Y", "Z"] if n not in taken]
        variables = {v: [-1, 1] for v in (names(3) if wild else rng.sample(pool, 3))}
        inside = known + list(variables)
        constraints = [random_inequality(rng, inside) for _ in range(rng.randint(1, 3))]
        spec["entity"] = {"type": "implicit", "variables": variables, "constraints": constraints}
    elif kind == "robot":
        fields = ["theta", "d", "a", "alpha"] + ["beta"] * wild
        rows = []
        for _ in range(rng.randint(1, 4)):
            rows.append({f: scalar(known) for f in rng.sample(fields, rng.randint(0, len(fields)))})
        spec["robot"] = {"dh": rows, "tool": vector(known)}
    else:
        spec["entity"] = {"type": rng.choice(["rotation", "x\ny", ""]), "point": []}
    motions = []
    for _ in range(rng.randint(0, 3)):
        kind = rng.choice(["rotation", "translation", "screw", "matrix"])
        motion: dict = {"type": random_name(rng, True) if wild else kind}
        if kind in ("rotation", "screw"):
            motion["axis"] = vector([]) if rng.random() < 0.8 else vector(known)
            motion["angle"] = scalar(known)
            if rng.random() < 0.3:
                motion["origin"] = vector(known)
        if kind == "screw":
            motion["pitch"] = scalar(known)
        if kind == "translation":
            motion["offset"] = vector(known)
        if kind == "matrix":
            motion["rotation"] = [vector(known) for _ in range(3)]
            motion["translation"] = vector(known)
        motions.append(motion)
    if motions:
        spec["motions"] = motions
    if one_in(rng, 10):
        spec["constraints"] = [random_inequality(rng, known) for _ in range(rng.randint(1, 2))]
    return spec


def random_spec_text(rng: random.Random) -> str:
    """TOML text of a random spec, one in ten with a character of damage."""
    text = toml_document(random_spec(rng))
    if one_in(rng, 10) and text:
        at = rng.randrange(len(text))
        text = text[:at] + rng.choice(["\x00", "=", "[", '"', "\n", "\ufeff", "\\"]) + text[at:]
    return text


def random_sane_spec_text(rng: random.Random) -> str:
    """TOML text of specs that mostly load, so that solving and writing get exercised."""
    names = ["u", "v", "w"]
    spec: dict = {
        "name": "fuzz",
        "parameters": {n: [0, rng.choice([1, 2, "pi"])] for n in names},
        "entity": {
            "type": "parametric",
            "point": [f"{n} + {random_expression(rng, names, 2, odd=0)}" for n in names],
        },
    }
    motions = []
    for _ in range(rng.randint(0, 2)):
        if rng.random() < 0.5:
            axis = rng.choice([[0, 0, 1], [1, 0, 0], [1, 1, 0]])
            motions.append({"type": "rotation", "axis": axis, "angle": rng.choice(names)})
        else:
            offset = [rng.choice(["0", *names]) for _ in range(3)]
            motions.append({"type": "translation", "offset": offset})
    if motions:
        spec["motions"] = motions
    return toml_document(spec)


def random_bytes(rng: random.Random) -> bytes:
    """Raw bytes: noise, or a spec's UTF-8 with bytes broken (invalid UTF-8, a BOM)."""
    if rng.random() < 0.3:
        return rng.randbytes(rng.randint(0, 300))
    data = bytearray(random_spec_text(rng).encode("utf-8"))
    for _ in range(rng.randint(0, 3)):
        at = rng.randrange(len(data) + 1)
        data[at:at] = rng.choice([b"\xff", b"\xc3", b"\xed\xa0\x80", b"\xef\xbb\xbf", b"\x00"])
    return bytes(data)


SEEDS = st.randoms(use_true_random=False)
spec_texts = SEEDS.map(random_spec_text)
sane_spec_texts = SEEDS.map(random_sane_spec_text)
spec_bytes = SEEDS.map(random_bytes)


# -- the properties -------------------------------------------------------------------------


@dataclass
class Outcome:
    kind: str  # ok | refused | internal | hang | outside
    detail: str = ""


def load_case(source: str | Path, budget: float) -> Outcome:
    """swept.load in-process: ok, or refused with one line; ``budget`` seconds at most."""
    started = time.perf_counter()
    try:
        with deadline(budget + 5.0):  # a case that would never return still ends
            swept.load(source)
        outcome = Outcome("ok")
    except TimeLimit:
        return Outcome("hang", f"stopped after {time.perf_counter() - started:.1f} s")
    except SpecError as exc:
        message = str(exc)
        good = message and "\n" not in message and "Traceback" not in message
        outcome = Outcome("refused" if good else "internal", message)
    except Exception as exc:  # noqa: BLE001 - exactly what the property counts
        outcome = Outcome("internal", f"{type(exc).__name__}: {exc}")
    if time.perf_counter() - started > budget:
        return Outcome("hang", f"{time.perf_counter() - started:.1f} s; {outcome.detail}")
    return outcome


def bytes_case(data: bytes, folder: Path, budget: float) -> Outcome:
    """Raw bytes as a spec file."""
    path = folder / "raw.toml"
    path.write_bytes(data)
    try:
        return load_case(path, budget)
    finally:
        path.unlink()


def cli_case(text: str, folder: Path, budget: float, main: Callable[[list[str]], int]) -> Outcome:
    """``swept run SPEC --out out`` in-process in the empty ``folder`` (also HOME): exit 0,
    or 2 with one line on stderr, within ``budget``; only SPEC and out/ there after."""
    spec = folder / "spec.toml"
    spec.write_text(text, encoding="utf-8")
    before = Path.cwd()
    stdout, stderr = StringIO(), StringIO()
    started = time.perf_counter()
    args = ["run", "spec.toml", "--out", "out", "--no-view", "--tolerance", "0.2"]
    args += ["--budget", "0.5", "--resolution", "6", "--time-limit", f"{budget / 2:g}"]
    os.chdir(folder)
    try:
        with redirect_stdout(stdout), redirect_stderr(stderr):
            status = main(args)
    except BaseException as exc:  # noqa: BLE001 - SystemExit included: main must return
        status, stderr = -1, StringIO(f"{type(exc).__name__}: {exc}")
    finally:
        os.chdir(before)
    elapsed = time.perf_counter() - started
    lines = stderr.getvalue().splitlines()
    left = sorted(p.name for p in folder.iterdir())
    if elapsed > budget:
        return Outcome("hang", f"{elapsed:.1f} s")
    if not set(left) <= {"spec.toml", "out"}:
        return Outcome("outside", json.dumps(left))
    if status == 0 or (status == 2 and len(lines) == 1 and lines[0].startswith("swept: error")):
        return Outcome("ok" if status == 0 else "refused", lines[0] if lines else "")
    return Outcome("internal", f"exit {status}: {' | '.join(lines)[-300:]}")
