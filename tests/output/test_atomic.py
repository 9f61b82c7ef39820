"""Atomic files and folders: readers never see a half-written output."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from swept.output.atomic import atomic_directory, write_bytes_atomic, write_text_atomic


def current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_write_text_creates_and_replaces(tmp_path: Path) -> None:
    target = tmp_path / "deep" / "er" / "note.txt"
    assert write_text_atomic(target, "first") == target
    write_text_atomic(target, "second ✓")
    assert target.read_text(encoding="utf-8") == "second ✓"
    assert sorted(p.name for p in target.parent.iterdir()) == ["note.txt"]
    assert target.stat().st_mode & 0o777 == 0o666 & ~current_umask()


def test_failed_write_keeps_the_old_file(tmp_path: Path) -> None:
    target = tmp_path / "data.bin"
    write_bytes_atomic(target, b"old")
    with pytest.raises(TypeError):
        write_bytes_atomic(target, "not bytes")  # type: ignore[arg-type]
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["data.bin"]


def test_folder_appears_only_on_success(tmp_path: Path) -> None:
    target = tmp_path / "out" / "run"
    with atomic_directory(target) as work:
        assert work.parent == target.parent and work != target
        (work / "a.txt").write_text("a")
        assert not target.exists()
    assert (target / "a.txt").read_text() == "a"
    assert [p.name for p in target.parent.iterdir()] == ["run"]


def test_failure_midway_leaves_no_folder(tmp_path: Path) -> None:
    target = tmp_path / "run"
    with pytest.raises(RuntimeError, match="stage failed"), atomic_directory(target) as work:
        (work / "half.txt").write_text("half")
        raise RuntimeError("stage failed")
    assert list(tmp_path.iterdir()) == []


def test_existing_folder_is_replaced_at_the_end(tmp_path: Path) -> None:
    target = tmp_path / "run"
    target.mkdir()
    (target / "old.txt").write_text("old")
    with pytest.raises(RuntimeError), atomic_directory(target) as work:
        (work / "new.txt").write_text("new")
        raise RuntimeError
    assert [p.name for p in target.iterdir()] == ["old.txt"]
    with atomic_directory(target) as work:
        (work / "new.txt").write_text("new")
        assert (target / "old.txt").exists()
    assert [p.name for p in target.iterdir()] == ["new.txt"]
    assert [p.name for p in tmp_path.iterdir()] == ["run"]


def test_target_that_is_a_file_is_refused(tmp_path: Path) -> None:
    target = tmp_path / "run"
    target.write_text("a file")
    with pytest.raises(NotADirectoryError), atomic_directory(target):
        pass
    assert target.read_text() == "a file"
