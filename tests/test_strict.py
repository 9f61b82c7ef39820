"""``swept run --strict``: an uncertified solid exits 3 with its reason in one line."""

from dataclasses import replace

import swept.mesh.certify as certify_module
from swept.cli import main


def test_strict_exits_3_when_the_check_fails(tmp_path, monkeypatch, capsys):
    real = certify_module.check_solid

    def failing(*args, **kwargs):
        return replace(real(*args, **kwargs), reason="forced for the test")

    monkeypatch.setattr(certify_module, "check_solid", failing)
    status = main(["run", "capsule", "--out", str(tmp_path / "out"), "--no-view", "--strict"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 3
    assert err == [f"swept: error: {tmp_path / 'out'}: not certified: forced for the test"]
    assert (tmp_path / "out" / "report.json").exists()  # the output is whole, and says why


def test_strict_passes_a_certified_solid(tmp_path, capsys):
    status = main(["run", "capsule", "--out", str(tmp_path / "out"), "--no-view", "--strict"])
    assert status == 0
    assert "certified: the membership test agrees" in capsys.readouterr().out
