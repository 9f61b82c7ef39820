"""``swept run A B ...`` and ``--all``: each spec into --out/NAME (the spec's name), on after a
failure, a table of outcomes (name, seconds, volume ± error, certified or the error), the
worst exit status."""

from __future__ import annotations

import json
import re
from types import SimpleNamespace

import pytest
import typer

from swept import examples
from swept.cli import run_several
from swept.errors import SpecError
from test_cli import run

ROW = re.compile(r"^(?P<name>\S+)\s+(?P<seconds>\d+\.\d)\s+(?P<volume>.+?)\s{2,}(?P<outcome>.+)$")


def table(stdout: str, rows: int) -> list[dict[str, str]]:
    """The last ``rows`` rows of the table, its header checked."""
    lines = stdout.strip().splitlines()[-rows - 1 :]
    assert lines[0].split() == ["name", "seconds", "volume", "outcome"]
    found = [ROW.match(line) for line in lines[1:]]
    assert all(found), lines
    return [m.groupdict() for m in found]


def test_several_specs_each_get_a_folder_and_a_row(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\n[entity]\ntype = "parametric"\n', encoding="utf-8")
    # A file whose name is not its stem: the folder is named by the spec's name.
    mine = tmp_path / "my-file.toml"
    mine.write_text(
        examples.path("capsule").read_text().replace('name = "capsule"', 'name = "pill"'),
        encoding="utf-8",
    )
    done = run(["run", str(mine), str(bad), "torus", "--out", "out", "--no-view"], tmp_path)
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert (tmp_path / "out" / "pill" / "report.json").is_file()
    assert not (tmp_path / "out" / "my-file").exists()
    assert not (tmp_path / "out" / "bad").exists()
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["pill", "torus"]
    pill, broken, torus = table(done.stdout, 3)
    report = json.loads((tmp_path / "out" / "pill" / "report.json").read_text())
    boundary = report["boundary"]
    assert pill["name"] == "pill" and pill["outcome"] == "certified"
    assert pill["volume"] == f"{boundary['volume']:.6g} ± {boundary['volume_error']:.2g}"
    assert broken["name"] == str(bad) and broken["volume"] == "-"
    assert broken["outcome"].startswith("error: ") and str(bad) in broken["outcome"]
    assert "bad.toml" in done.stderr and len(done.stderr.strip().splitlines()) == 1
    assert torus["name"] == "torus" and torus["outcome"] == "certified"
    value, error = (float(x) for x in torus["volume"].split(" ± "))
    assert abs(value - 2 * 3.141592653589793**2 * 3 * 1) < 3 * error  # 2 pi^2 R a^2, R=3, a=1


def test_two_specs_of_one_name_the_second_fails_alone(tmp_path):
    twin = tmp_path / "twin.toml"
    twin.write_text(examples.path("capsule").read_text(), encoding="utf-8")  # also "capsule"
    done = run(["run", "capsule", str(twin), "--out", "out", "--no-view"], tmp_path)
    assert done.returncode == 2
    first, second = table(done.stdout, 2)
    assert first["outcome"] == "certified"
    assert "named 'capsule' as an earlier spec" in second["outcome"]
    assert (tmp_path / "out" / "capsule" / "report.json").is_file()


def test_a_spec_given_twice_is_refused_before_any_work(tmp_path):
    done = run(["run", "capsule", "capsule", "--out", "out"], tmp_path)
    assert done.returncode == 2 and "given twice" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_each_run_has_its_own_time_limit(tmp_path):
    done = run(
        ["run", "capsule", "torus", "--out", "out", "--no-view", "--time-limit", "0.5"], tmp_path
    )
    assert done.returncode == 2
    rows = table(done.stdout, 2)
    assert [r["name"] for r in rows] == ["capsule", "torus"]
    assert all("stopped at the time limit of 0.5 s" in r["outcome"] for r in rows)
    # Each run had its own 0.5 s: a limit for the whole command would leave torus none.
    assert all(float(r["seconds"]) >= 0.45 for r in rows)
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_all_and_specs_together_are_refused(tmp_path):
    done = run(["run", "--all", "torus"], tmp_path)
    assert done.returncode == 2 and "not both" in done.stderr


def test_all_runs_every_example_each_under_its_own_time_limit(tmp_path):
    names = examples.names()
    done = run(["run", "--all", "--out", "out", "--no-view", "--time-limit", "0.05"], tmp_path)
    assert done.returncode == 2, done.stderr
    rows = table(done.stdout, len(names))
    assert [r["name"] for r in rows] == names
    assert all("stopped at the time limit of 0.05 s" in r["outcome"] for r in rows)
    assert len(done.stderr.strip().splitlines()) == len(names)
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def fake_run(outcomes):
    """A ``one`` for run_several: each spec's result, or the error it raises."""

    def one(spec, strict, parent, claimed):
        outcome = outcomes[spec]
        if isinstance(outcome, Exception):
            raise outcome
        return outcome

    return one


def result(name, certified, volume=1.5, error=0.01):
    check = SimpleNamespace(reason=None if certified else "the membership test disagrees")
    report = {"name": name, "boundary": {"volume": volume, "volume_error": error}}
    return SimpleNamespace(report=report, certified=certified, check=check)


@pytest.mark.parametrize(
    ("specs", "strict", "status"),
    [
        (["ok", "uncertified"], False, 0),
        (["ok", "uncertified"], True, 3),
        (["uncertified", "bug"], True, 1),
        (["bug", "bad", "uncertified"], True, 2),
    ],
)
def test_the_exit_status_of_several_runs(tmp_path, capsys, specs, strict, status):
    outcomes = {
        "ok": result("ok", True),
        "uncertified": result("uncertified", False),
        "bad": SpecError("bad.toml: entity.point: Field required"),
        "bug": ZeroDivisionError("division by zero"),
    }
    if status:
        with pytest.raises(typer.Exit) as stopped:
            run_several(specs, tmp_path, fake_run(outcomes), strict)
        assert stopped.value.exit_code == status
    else:
        run_several(specs, tmp_path, fake_run(outcomes), strict)
    rows = {r["name"]: r for r in table(capsys.readouterr().out, len(specs))}
    assert list(rows) == [
        outcomes[s].report["name"] if s in ("ok", "uncertified") else s for s in specs
    ]
    if "ok" in rows:
        assert rows["ok"]["volume"] == "1.5 ± 0.01" and rows["ok"]["outcome"] == "certified"
    if "uncertified" in rows:
        assert rows["uncertified"]["outcome"] == "not certified: the membership test disagrees"
    if "bug" in rows:
        assert (
            rows["bug"]["outcome"] == "error: internal error: ZeroDivisionError: division by zero"
        )
    if "bad" in rows:
        assert rows["bad"]["outcome"] == "error: bad.toml: entity.point: Field required"
