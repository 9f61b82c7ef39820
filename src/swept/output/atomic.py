"""Atomic writes: a failed run never leaves a half-written file or output folder, and swept
never replaces a folder it did not write.

Every output folder holds a marker file, :data:`MARKER` (a small JSON), that says swept wrote
it; an existing folder is replaced only when it holds one (or is empty). The new folder is
built in a hidden sibling ``.NAME.tmp-HOST-PID-ID`` and renamed into place under a lock on
the parent folder; a run killed on the way leaves such siblings, which the next run for the
same folder removes once their process is gone (or after :data:`STALE_AGE` seconds).
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import json
import os
import re
import shutil
import socket
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from importlib import metadata
from pathlib import Path

from swept.errors import OutputError

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: no lock, the rest still holds
    fcntl = None  # type: ignore[assignment]

MARKER = ".swept-output"
STALE_AGE = 24 * 3600.0
_FULL = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM}
_HOST = hashlib.sha1(socket.gethostname().encode()).hexdigest()[:8]
_SIBLING = re.compile(
    r"\.(?P<name>.+)\.(?:tmp|old)-(?P<host>[0-9a-f]{8})-(?P<pid>\d+)-[0-9a-f]{12}"
)


def _sibling(path: Path, tag: str) -> Path:
    """A fresh hidden name beside ``path`` (same folder, so ``os.replace`` is a rename) that
    says which host and process made it."""
    return path.with_name(f".{path.name}.{tag}-{_HOST}-{os.getpid()}-{uuid.uuid4().hex[:12]}")


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` via a temporary sibling file and ``os.replace``.

    Readers see either the old file or the whole new one, never a part. The file gets the
    usual permissions (0o666 less the umask), unlike ``tempfile``'s private 0o600.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _sibling(path, "tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def write_text_atomic(path: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically (see :func:`write_bytes_atomic`)."""
    return write_bytes_atomic(path, text.encode(encoding))


def marker(folder: Path) -> dict | None:
    """The marker of a folder swept wrote, or None (no marker, or not swept's)."""
    try:
        with (folder / MARKER).open("rb") as f:
            data = json.loads(f.read(4096))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and isinstance(data.get("id"), str) else None


def check_target(target: str | os.PathLike[str]) -> Path:
    """The absolute output folder for ``target`` if swept may write it; else OutputError.

    Allowed: a path that does not exist yet, an empty folder, a previous swept output. Not
    a file, a symbolic link, a folder of someone else's files, nor the working folder or one
    that holds it (renaming it would pull the ground from under the user's shell). Cheap, so
    the command line checks it before any long computation.
    """
    raw = Path(target)
    if raw.name in ("", ".", ".."):
        raise OutputError(f"{target}: not a folder name swept can write into (give a new name)")
    try:
        final = (Path.cwd() / raw).parent.resolve() / raw.name
        cwd = Path.cwd().resolve()
    except (OSError, RuntimeError) as exc:
        raise OutputError(f"{target}: cannot resolve the output path ({exc})") from None
    if cwd == final or final in cwd.parents:
        raise OutputError(f"{target}: the output folder must not be or hold the working folder")
    if final.is_symlink():
        raise OutputError(f"{target}: is a symbolic link; swept writes a real folder")
    if final.exists() and not final.is_dir():
        raise OutputError(f"{target}: exists and is not a folder")
    ancestor = next(p for p in final.parents if p.exists())
    if not ancestor.is_dir():
        raise OutputError(f"{target}: cannot create its parent folder ({ancestor} is a file)")
    if final.is_dir() and marker(final) is None and _has_entries(final):
        raise OutputError(
            f"{target}: exists and is not a swept output (no {MARKER} in it); swept replaces "
            "only its own folders: give a new --out or remove it"
        )
    return final


def _has_entries(folder: Path) -> bool:
    """Whether ``folder`` holds anything (True where it cannot be read: keep it)."""
    try:
        with os.scandir(folder) as entries:
            return next(entries, None) is not None
    except OSError:
        return True


@contextmanager
def atomic_directory(target: str | os.PathLike[str], kind: str = "run") -> Iterator[Path]:
    """Build an output folder in a temporary sibling and move it to ``target`` on success.

    Yields the temporary folder (its marker already written) to write into. If the body
    raises, the temporary folder is removed and ``target`` is left as it was. On success an
    existing ``target`` (see :func:`check_target`) is swapped out at the end, then deleted.
    If another run replaced ``target`` meanwhile, this one's folder is discarded with an
    OutputError: exactly one complete folder is left, never a mix.
    """
    final = check_target(target)
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{target}: cannot create its parent folder ({exc.strerror})") from None
    remove_stale(final)
    before = _identity(final)
    work = _sibling(final, "tmp")
    try:
        work.mkdir()
    except OSError as exc:
        raise OutputError(f"{target}: cannot write beside it ({exc.strerror})") from None
    try:
        _write_marker(work, kind)
        try:
            yield work
        except OSError as exc:
            if exc.errno not in _FULL:
                raise
            raise OutputError(f"{target}: cannot write the output ({exc.strerror})") from None
        _commit(work, final, before, target)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise


def _write_marker(folder: Path, kind: str) -> None:
    try:
        version = metadata.version("swept")
    except metadata.PackageNotFoundError:
        version = "unknown"
    data = {
        "swept": version,
        "kind": kind,
        "id": uuid.uuid4().hex,
        "pid": os.getpid(),
        "created": time.time(),
    }
    (folder / MARKER).write_text(json.dumps(data) + "\n", encoding="utf-8")


def _identity(final: Path) -> str | None:
    """Which swept run wrote ``final`` (its marker id), None where there is no output yet."""
    found = marker(final)
    return found["id"] if found else None


def _commit(work: Path, final: Path, before: str | None, target: object) -> None:
    """Swap ``work`` in for ``final`` under the parent's lock, if nobody else did meanwhile."""
    with _locked(final.parent):
        now = _identity(final)
        if now is not None and now != before:
            raise OutputError(
                f"{target}: another swept run wrote this folder meanwhile; this run's output "
                "was discarded"
            )
        check_target(final)
        old = None
        if final.exists():
            old = _sibling(final, "old")
            os.replace(final, old)
        try:
            os.replace(work, final)
        except BaseException:
            if old is not None:
                os.replace(old, final)
            raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


@contextmanager
def _locked(folder: Path) -> Iterator[None]:
    """An exclusive lock on ``folder`` (flock on its descriptor; nothing is written)."""
    if fcntl is None:
        yield
        return
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        yield
        return
    try:
        with contextlib.suppress(OSError):
            fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


def remove_stale(final: Path) -> list[Path]:
    """Remove the hidden siblings of ``final`` that killed swept runs left; returns them.

    Only folders named as :func:`_sibling` names them for this ``final``, holding a swept
    marker (or nothing), whose process is gone from this host or that are older than
    :data:`STALE_AGE`.
    """
    removed: list[Path] = []
    try:
        entries = list(os.scandir(final.parent))
    except OSError:
        return removed
    now = time.time()
    for entry in entries:
        match = _SIBLING.fullmatch(entry.name)
        if not match or match["name"] != final.name:
            continue
        path = Path(entry.path)
        try:
            if entry.is_symlink() or not entry.is_dir():
                continue
            age = now - entry.stat(follow_symlinks=False).st_mtime
        except OSError:
            continue
        gone = match["host"] == _HOST and not _alive(int(match["pid"]))
        if not (gone or age > STALE_AGE) or (marker(path) is None and _has_entries(path)):
            continue
        shutil.rmtree(path, ignore_errors=True)
        removed.append(path)
    return removed


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True
