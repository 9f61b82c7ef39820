"""Atomic files and folders: readers never see a half-written output."""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from swept.errors import OutputError
from swept.output.atomic import (
    MARKER,
    atomic_directory,
    check_target,
    marker,
    remove_stale,
    write_bytes_atomic,
    write_text_atomic,
)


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
    assert (target / MARKER).is_file()
    assert [p.name for p in target.parent.iterdir()] == ["run"]


def test_failure_midway_leaves_no_folder(tmp_path: Path) -> None:
    target = tmp_path / "run"
    with pytest.raises(RuntimeError, match="stage failed"), atomic_directory(target) as work:
        (work / "half.txt").write_text("half")
        raise RuntimeError("stage failed")
    assert list(tmp_path.iterdir()) == []


def test_existing_output_is_replaced_at_the_end(tmp_path: Path) -> None:
    target = tmp_path / "run"
    with atomic_directory(target) as work:
        (work / "old.txt").write_text("old")
    with pytest.raises(RuntimeError), atomic_directory(target) as work:
        (work / "new.txt").write_text("new")
        raise RuntimeError
    assert names(target) == [MARKER, "old.txt"]
    with atomic_directory(target) as work:
        (work / "new.txt").write_text("new")
        assert (target / "old.txt").exists()
    assert names(target) == [MARKER, "new.txt"]
    assert names(tmp_path) == ["run"]


def names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_marker_says_swept_wrote_the_folder(tmp_path: Path) -> None:
    with atomic_directory(tmp_path / "run", kind="motion"):
        pass
    found = marker(tmp_path / "run")
    assert found is not None and found["kind"] == "motion" and found["pid"] == os.getpid()


def test_target_that_is_a_file_is_refused(tmp_path: Path) -> None:
    target = tmp_path / "run"
    target.write_text("a file")
    with pytest.raises(OutputError, match="exists and is not a folder"), atomic_directory(target):
        pass
    assert target.read_text() == "a file"


def test_a_users_folder_is_never_replaced(tmp_path: Path) -> None:
    mydocs = tmp_path / "mydocs"
    mydocs.mkdir()
    (mydocs / "thesis.txt").write_text("years of work")
    with pytest.raises(OutputError, match="not a swept output"), atomic_directory(mydocs):
        pytest.fail("the body must not run")
    assert names(mydocs) == ["thesis.txt"] and names(tmp_path) == ["mydocs"]


def test_an_empty_folder_is_used(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    with atomic_directory(tmp_path / "empty") as work:
        (work / "a").write_text("a")
    assert names(tmp_path / "empty") == [MARKER, "a"]


def test_a_folder_that_gains_user_files_meanwhile_is_kept(tmp_path: Path) -> None:
    target = tmp_path / "out"
    target.mkdir()
    with pytest.raises(OutputError, match="not a swept output"), atomic_directory(target) as work:
        (work / "a").write_text("a")
        (target / "mine.txt").write_text("the user's")
    assert names(target) == ["mine.txt"] and names(tmp_path) == ["out"]


@pytest.mark.parametrize("name", [".", "..", "sub/..", ""])
def test_dot_names_are_refused(tmp_path: Path, monkeypatch, name: str) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(OutputError), atomic_directory(name):
        pass
    assert names(tmp_path) == []


def test_the_working_folder_and_its_parents_are_refused(tmp_path: Path, monkeypatch) -> None:
    inner = tmp_path / "a" / "b"
    inner.mkdir(parents=True)
    (tmp_path / "a" / MARKER).write_text('{"id": "x"}')  # even a marked one
    monkeypatch.chdir(inner)
    for target in (inner, tmp_path / "a", Path("../../a")):
        with pytest.raises(OutputError, match="working folder"):
            check_target(target)


def test_a_symbolic_link_is_refused(tmp_path: Path) -> None:
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    with pytest.raises(OutputError, match="symbolic link"):
        check_target(tmp_path / "link")


def test_a_parent_that_is_a_file_is_one_error(tmp_path: Path) -> None:
    (tmp_path / "afile").write_text("x")
    with (
        pytest.raises(OutputError, match="cannot create its parent"),
        atomic_directory(tmp_path / "afile" / "out"),
    ):
        pass


def test_a_parent_without_write_access_is_one_error(tmp_path: Path, monkeypatch) -> None:
    """As a read-only parent answers (simulated: the tests may run as root)."""
    real = Path.mkdir

    def refused(self, *args, **kwargs):
        if self.name.startswith(".out.tmp-"):
            raise PermissionError(13, "Permission denied", str(self))
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Path, "mkdir", refused)
    with (
        pytest.raises(OutputError, match="out: cannot write beside it \\(Permission denied\\)"),
        atomic_directory(tmp_path / "out"),
    ):
        pass
    assert names(tmp_path) == []


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_parent_is_one_error(tmp_path: Path) -> None:
    parent = tmp_path / "ro"
    parent.mkdir()
    parent.chmod(0o555)
    try:
        with (
            pytest.raises(OutputError, match="cannot write beside"),
            atomic_directory(parent / "out"),
        ):
            pass
    finally:
        parent.chmod(0o755)


KILLED = """
import os, sys
from swept.output.atomic import atomic_directory
with atomic_directory(sys.argv[1]) as work:
    (work / "half.txt").write_text("half")
    os.kill(os.getpid(), 9)
"""


def test_a_killed_runs_temporary_folder_is_removed_by_the_next(tmp_path: Path) -> None:
    target = tmp_path / "out"
    done = subprocess.run([sys.executable, "-c", KILLED, str(target)], timeout=60)
    assert done.returncode == -signal.SIGKILL
    (left,) = tmp_path.iterdir()
    assert left.name.startswith(".out.tmp-") and (left / MARKER).is_file()
    foreign = tmp_path / ".out.tmp-notswept"  # not named as swept names them: kept
    foreign.mkdir()
    with atomic_directory(target) as work:
        (work / "a").write_text("a")
    assert names(tmp_path) == [".out.tmp-notswept", "out"]


def test_a_live_runs_temporary_folder_is_kept(tmp_path: Path) -> None:
    target = tmp_path / "out"
    with atomic_directory(target) as work:
        assert remove_stale(target) == [] and work.exists()


def _writer(target: str, barrier, queue, tag: str) -> None:
    try:
        with atomic_directory(target) as work:
            (work / "report.json").write_text("{}")
            (work / "who").write_text(tag)
            barrier.wait()
        queue.put("ok")
    except BaseException as exc:  # the reproducer's check: what each writer got
        queue.put(f"{type(exc).__name__}: {exc}")


@pytest.mark.parametrize("existing", [False, True])
def test_two_concurrent_writers_leave_one_whole_folder(tmp_path: Path, existing: bool) -> None:
    """tests/fuzz_repro/concurrent-atomic-race.py, 10 rounds each way."""
    context = multiprocessing.get_context("fork")
    for i in range(10):
        target = tmp_path / f"t{i}" / "out"
        if existing:
            with atomic_directory(target) as work:
                (work / "OLD").write_text("x")
        else:
            target.parent.mkdir()
        barrier, queue = context.Barrier(2), context.Queue()
        writers = [
            context.Process(target=_writer, args=(str(target), barrier, queue, t)) for t in "AB"
        ]
        for w in writers:
            w.start()
        for w in writers:
            w.join(60)
        results = sorted(queue.get(timeout=10) for _ in writers)
        assert results[1] == "ok"
        assert results[0].startswith("OutputError:") and "another swept run" in results[0]
        assert names(target) == [MARKER, "report.json", "who"]
        assert names(target.parent) == ["out"]
