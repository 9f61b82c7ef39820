"""``swept run A B ...``: each spec into its own folder under --out, on after a failure,
a table of outcomes, the worst exit status."""

from __future__ import annotations

from test_cli import run


def test_several_specs_each_get_a_folder_and_a_row(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\n[entity]\ntype = "parametric"\n', encoding="utf-8")
    done = run(["run", "capsule", str(bad), "torus", "--out", "out", "--no-view"], tmp_path)
    assert done.returncode == 2, done.stderr
    assert (tmp_path / "out" / "capsule" / "report.json").is_file()
    assert not (tmp_path / "out" / "bad").exists()
    table = done.stdout.strip().splitlines()[-4:]
    assert table[0].split() == ["spec", "seconds", "outcome"]
    assert table[1].startswith("capsule") and table[1].endswith("ok")
    assert "error: " in table[2] and str(bad) in table[2]
    assert "bad.toml" in done.stderr and len(done.stderr.strip().splitlines()) == 1
    assert table[3].startswith("torus") and table[3].endswith("ok")


def test_two_specs_that_would_share_a_folder_are_refused(tmp_path):
    done = run(["run", "capsule", "capsule", "--out", "out"], tmp_path)
    assert done.returncode == 2 and "would both write" in done.stderr
    assert not (tmp_path / "out").exists()
