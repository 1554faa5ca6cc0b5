"""The atomic writer behind every ``-o FILE`` and the server's Save
(ozomapf.server.savefile): the file's mode kept, a symlink written through, no temporary file
left that a later write does not remove, and errors naming the path the user gave."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import run_cli

from ozomapf.server.savefile import TMP_SUFFIX, SaveError, remove_stale_temporaries, write_atomically


def temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(TMP_SUFFIX))


def dead_pid() -> int:
    """The id of a process that has ended (and been reaped)."""
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_a_new_file_gets_the_umask_and_an_existing_file_keeps_its_mode(tmp_path: Path) -> None:
    path = tmp_path / "plan.json"
    umask = os.umask(0o022)
    try:
        write_atomically(path, "one\n")
        assert stat.S_IMODE(path.stat().st_mode) == 0o644
        path.chmod(0o600)
        write_atomically(path, "two\n")
        assert stat.S_IMODE(path.stat().st_mode) == 0o600 and path.read_text() == "two\n"
        path.chmod(0o640)
        assert run_cli("solve", "2x2_1a", "-o", path).code == 0
        assert stat.S_IMODE(path.stat().st_mode) == 0o640 and '"schema"' in path.read_text()
    finally:
        os.umask(umask)
    assert temporaries(tmp_path) == []


def test_a_symlink_is_written_through_and_stays_a_link(tmp_path: Path) -> None:
    real = tmp_path / "store" / "plan.json"
    real.parent.mkdir()
    real.write_text("old\n")
    real.chmod(0o600)
    link = tmp_path / "plan.json"
    link.symlink_to(real)
    assert run_cli("solve", "2x2_1a", "-o", link).code == 0
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert '"schema"' in real.read_text() and stat.S_IMODE(real.stat().st_mode) == 0o600
    assert temporaries(tmp_path) == [] and temporaries(real.parent) == []
    # A dangling link: its target is made, as a plain open() would.
    gone = tmp_path / "store" / "new.json"
    dangling = tmp_path / "new.json"
    dangling.symlink_to(gone)
    write_atomically(dangling, b"bytes\n")
    assert dangling.is_symlink() and gone.read_bytes() == b"bytes\n"


def test_a_killed_writers_temporary_file_is_removed_by_the_next_write(tmp_path: Path) -> None:
    """A temporary file of a process that no longer runs (a write killed half way) goes at the
    next write of that file; one of a live process (a write under way) and other files stay."""
    path = tmp_path / "show.html"
    stale = tmp_path / f".show.html.{dead_pid()}.0badc0de{TMP_SUFFIX}"
    stale.write_text("half a show")
    live = tmp_path / f".show.html.{os.getppid()}.0000cafe{TMP_SUFFIX}"
    live.write_text("being written")
    other = tmp_path / f".other.html.{dead_pid()}.00000000{TMP_SUFFIX}"
    other.write_text("another file's")
    write_atomically(path, "<html>\n")
    assert path.read_text() == "<html>\n"
    assert not stale.exists() and live.exists() and other.exists()
    assert remove_stale_temporaries(tmp_path / "other.html") == [other]


def test_a_write_killed_half_way_leaves_the_old_file_and_a_temporary_the_next_write_removes(tmp_path: Path) -> None:
    path = tmp_path / "big.json"
    path.write_text("old\n")
    script = (
        "import os, signal\n"
        "from ozomapf.server import savefile\n"
        "real = savefile._write_all\n"
        "def half(fd, raw):\n"
        "    os.write(fd, raw[: len(raw) // 2])\n"
        "    os.kill(os.getpid(), signal.SIGKILL)\n"
        "savefile._write_all = half\n"
        f"savefile.write_atomically({str(path)!r}, 'x' * 100000)\n"
    )
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, timeout=60)
    assert p.returncode == -9, p.stderr
    assert path.read_text() == "old\n"
    assert len(temporaries(tmp_path)) == 1
    write_atomically(path, "new\n")
    assert path.read_text() == "new\n" and temporaries(tmp_path) == []


@pytest.mark.parametrize(
    "target,words",
    [
        ("/proc/ozomapf-plan.json", "/proc/ozomapf-plan.json: "),  # a folder no one can write in
        ("/dev/full", "/dev/full: No space left on device"),
        ("{tmp}/no/such/folder/plan.json", "plan.json: the folder"),
        ("{tmp}", "is a folder"),
    ],
)
def test_errors_name_the_users_path_never_the_temporary_file(tmp_path: Path, target: str, words: str) -> None:
    path = target.replace("{tmp}", str(tmp_path))
    with pytest.raises(SaveError) as e:
        write_atomically(path, "x\n")
    assert str(e.value).startswith(path) and words.replace("{tmp}", str(tmp_path)) in str(e.value)
    assert TMP_SUFFIX not in str(e.value) and ".tmp" not in str(e.value)
    r = run_cli("solve", "2x2_1a", "-o", path)
    assert r.code == 2 and r.err.startswith(f"ozomapf: error: {path}") and ".tmp" not in r.err, r.err


def test_a_folder_without_write_permission_names_the_file(tmp_path: Path) -> None:
    """As a user (not root) a folder of mode 500 refuses the temporary file; root writes there
    anyway, so this checks whichever happens: the write works, or the error names the file."""
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        r = run_cli("solve", "2x2_1a", "-o", folder / "plan.json")
        if r.code == 0:
            assert (folder / "plan.json").is_file()
        else:
            assert r.code == 2 and f"{folder / 'plan.json'}: Permission denied" in r.err and ".tmp" not in r.err
        assert temporaries(folder) == []
    finally:
        folder.chmod(0o700)


def test_a_device_is_written_into_not_replaced() -> None:
    write_atomically("/dev/null", "gone\n")
    assert Path("/dev/null").is_char_device()
