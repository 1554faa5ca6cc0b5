"""Writing a file atomically: the file holds either its old content or the new one, never a part.

The data goes to a temporary file in the same folder, is flushed to disk, and replaces the file
with one `os.replace` (atomic on POSIX and Windows within one file system). On any failure the
temporary file is removed and the old file is untouched.

- An existing file keeps its permission bits (a new one gets what a plain ``open`` would give).
- A symbolic link is written through: its target gets the new content, the link stays a link.
- A device or named pipe (``/dev/null``, ``/dev/stdout``) is written into, not replaced.
- The temporary file is ``.NAME.PID.ozomapf-tmp``. One left behind by a process that was killed
  while writing is removed by the next write of the same file (its process no longer runs).
- Every error is a :class:`SaveError` naming the path the caller gave, not the temporary file.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import stat
import time
from pathlib import Path

#: The suffix of the temporary files (see the module's docstring).
TMP_SUFFIX = ".ozomapf-tmp"
#: A temporary file older than this is stale even when its process id is in use again.
STALE_AFTER_S = 24 * 3600.0


class SaveError(OSError):
    """A file that cannot be written: ``str(e)`` is ``PATH: problem`` (the caller's path)."""

    def __init__(self, path: str, problem: str, errno: int = 0) -> None:
        super().__init__(errno, problem, path)
        self.path = path
        self.problem = problem

    def __str__(self) -> str:
        return f"{self.path}: {self.problem}"


def write_atomically(path: str | os.PathLike[str], data: str | bytes) -> None:
    """Writes ``data`` (text is written as UTF-8 with ``\\n`` line ends) to ``path``."""
    user = os.fspath(path)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    target = Path(os.path.realpath(user)) if os.path.islink(user) else Path(user)
    try:
        st: os.stat_result | None = target.stat()
    except FileNotFoundError:
        st = None
    except OSError as e:
        raise SaveError(user, e.strerror or str(e), e.errno or 0) from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise SaveError(user, "is a folder: give a file name")
    if st is not None and not stat.S_ISREG(st.st_mode):
        _write_into(user, target, raw)
        return
    folder = target.parent
    if not folder.is_dir():
        raise SaveError(user, f"the folder {folder} does not exist")
    mode = st.st_mode & 0o7777 if st is not None else _new_file_mode()
    remove_stale_temporaries(target)
    tmp = folder / f".{target.name}.{os.getpid()}.{secrets.token_hex(4)}{TMP_SUFFIX}"
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        try:
            _write_all(fd, raw)
            os.fsync(fd)
        finally:
            os.close(fd)
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except OSError as e:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise SaveError(user, _problem(e, folder), e.errno or 0) from None
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    _sync_folder(folder)


def remove_stale_temporaries(target: Path) -> list[Path]:
    """Removes the temporary files of earlier writes of ``target`` whose process is gone (or
    that are older than :data:`STALE_AFTER_S`); returns what it removed."""
    removed: list[Path] = []
    prefix = f".{target.name}."
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return removed
    now = time.time()
    for entry in entries:
        name = entry.name
        if not (name.startswith(prefix) and name.endswith(TMP_SUFFIX)):
            continue
        middle = name[len(prefix) : -len(TMP_SUFFIX)]
        pid_text = middle.split(".", 1)[0]
        try:
            old = now - entry.stat(follow_symlinks=False).st_mtime > STALE_AFTER_S
        except OSError:
            continue
        if old or not pid_text.isdigit() or not _running(int(pid_text)):
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed


def _running(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def _write_all(fd: int, raw: bytes) -> None:
    view = memoryview(raw)
    while view:
        n = os.write(fd, view)
        view = view[n:]


def _write_into(user: str, target: Path, raw: bytes) -> None:
    """A device or pipe: written into (there is nothing to replace)."""
    try:
        fd = os.open(target, os.O_WRONLY)
        try:
            _write_all(fd, raw)
        finally:
            os.close(fd)
    except OSError as e:
        raise SaveError(user, e.strerror or str(e), e.errno or 0) from None


def _problem(e: OSError, folder: Path) -> str:
    what = e.strerror or str(e)
    if isinstance(e, PermissionError):
        return f"{what} (cannot write in the folder {folder})"
    return what


def _new_file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _sync_folder(folder: Path) -> None:
    """Makes the rename itself durable where the platform allows opening a folder."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
