"""Run ``swept.solve(swept.load(spec))`` in a child process with a time limit.

A crash, a hang or a refusal in one spec is then a result, not the end of the run:
:func:`solve_in_child` returns a dict with ``status`` one of

- ``"solid"``: a solid was built; ``volume``, ``bbox``, ``voids``, ``components``,
  ``watertight``, ``certified`` (report["boundary"].get("certified")) and ``notes``;
- ``"no solid"``: solve returned strata but no solid (its ``notes`` say why);
- ``"refused"``: swept raised one of its own errors (SweptError), ``error`` says what;
- ``"crashed"``: any other exception (``error`` and the end of its ``traceback``);
- ``"timeout"``: the child ran past the limit and was killed;

and ``seconds``, the child's wall time.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

MARK = "@@swept-result@@"

CHILD = r"""
import json, sys, time, traceback
start = time.perf_counter()
spec = sys.stdin.read() if sys.argv[1] == "-" else sys.argv[1]
try:
    import swept
    from swept.errors import SweptError
    try:
        result = swept.solve(swept.load(spec))
    except SweptError as exc:
        out = {"status": "refused", "error": str(exc)}
    else:
        boundary = result.report.get("boundary")
        notes = [str(n) for n in result.notes]
        if boundary is None:
            out = {"status": "no solid", "notes": notes}
        else:
            out = {"status": "solid", "notes": notes,
                   "certified": boundary.get("certified")}
            for key in ("volume", "bbox", "voids", "components", "watertight"):
                out[key] = boundary.get(key)
except Exception as exc:
    out = {"status": "crashed", "error": f"{type(exc).__name__}: {exc}",
           "traceback": traceback.format_exc()[-3000:]}
out["seconds"] = time.perf_counter() - start
print(MARK + json.dumps(out, default=float))
""".replace("MARK", repr(MARK))


def solve_in_child(spec: str | Path, timeout: float = 600.0) -> dict:
    """Solve ``spec`` (a path, or TOML text) in a fresh interpreter that sees this one's
    import path; at most ``timeout`` seconds."""
    text = None if isinstance(spec, Path) else str(spec)
    argv = [sys.executable, "-c", CHILD, "-" if text is not None else str(spec)]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    start = time.perf_counter()
    try:
        done = subprocess.run(
            argv, input=text, capture_output=True, text=True, timeout=timeout, env=env
        )
    except subprocess.TimeoutExpired:
        return {
            "status": "timeout",
            "seconds": time.perf_counter() - start,
            "error": f"no result within {timeout:.0f} s",
        }
    for line in reversed(done.stdout.splitlines()):
        if line.startswith(MARK):
            return json.loads(line[len(MARK) :])
    tail = (done.stderr or done.stdout)[-2000:]
    return {
        "status": "crashed",
        "seconds": time.perf_counter() - start,
        "error": f"the child exited {done.returncode} without a result: {tail}",
    }
