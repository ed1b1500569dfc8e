"""Where results go: the output folder checked before any work, a lock per result name, and
the files of one result published all together or not at all.

A result NAME is written as files that refer to each other (``NAME.npz``, ``NAME.xdmf`` and
the ``NAME.h5`` the XDMF points to).  :func:`publish` writes them into a private temporary
folder beside their destination, under their final names, then moves them into place with
SIGINT and SIGTERM held back, so that a reader (or a later run) sees the previous complete
set or the new complete set, never a mixture.  A fault while writing (an interrupt, a full
disk, a file-size limit) removes the temporary folder and leaves the previous results as they
were.  :class:`ResultsLock` keeps a second run from writing the same NAME at the same time.
"""
from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import re
import shutil
import tempfile
import time
from pathlib import Path

from .atomic import umask
from .signals import checkpoint, signals_held
from ..errors import InputError

#: a result name: a portable file name (letters, digits, ".", "_", "-"; not starting with ".")
NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,99}")


def check_name(name: str, where: str = "name") -> str:
    """``name`` if it is a portable file name (:data:`NAME`), else InputError."""
    if not (isinstance(name, str) and NAME.fullmatch(name) and ".." not in name):
        raise InputError(f"{where} = {name!r} is out of range: allowed a file name matching "
                         f"{NAME.pattern} without '..' (no folders, no absolute paths)")
    return name


def check_output_dir(path) -> Path:
    """``path`` as a Path, once checked as an output folder, before any work: refused
    (InputError naming it and what to do) when it is a file, a dangling symbolic link, below
    a file, or not writable.  It is created when results are written, not here."""
    path = Path(path)
    if path.is_symlink() and not path.exists():
        raise InputError(f"--out {path}: a symbolic link to a missing folder; remove it or "
                         "point it at a folder")
    if path.exists() and not path.is_dir():
        raise InputError(f"--out {path}: exists and is not a folder; choose another --out")
    parent = path
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"--out {path}: {parent} is a file, so no folder can be made below "
                         "it; choose another --out")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"--out {path}: {parent} is not writable; choose another --out or "
                         "change its permissions")
    return path


def _holder(fd: int, wait: float = 1.0) -> str:
    """Who holds the lock on ``fd``: the pid and start time it writes just after locking,
    waited for up to ``wait`` s (a run refused in that instant would otherwise read nothing)."""
    deadline = time.monotonic() + wait
    while True:
        text = os.pread(fd, 200, 0).decode(errors="replace").strip()
        if text or time.monotonic() > deadline:
            return text or "another process"
        time.sleep(0.02)


class ResultsLock:
    """An exclusive, non-blocking lock on ``out/.NAME.lock`` for the duration of a run.

    A second run of the same NAME into the same folder is refused (InputError) with the pid
    and start time of the first.  On entry, temporary files left by a run that was killed
    (SIGKILL leaves them) are removed.
    """

    def __init__(self, out, name: str):
        self.out, self.name = Path(out), check_name(name)
        self.path = self.out / f".{name}.lock"
        self._fd = None

    def _acquire(self) -> int:
        """A descriptor of the lock file, locked; retried while the file we locked has been
        removed by a run that just ended (the lock is then on a name no one else sees)."""
        while True:
            try:                        # never through a link: it could point outside --out
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
            except OSError as err:
                if not self.path.is_symlink():
                    raise
                raise InputError(f"{self.path}: a symbolic link where a run keeps its lock "
                                 f"(to {os.readlink(self.path)}); allowed no file of that name: "
                                 "remove the link, or choose another --out") from err
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = _holder(fd)
                os.close(fd)
                raise InputError(f"{self.out / self.name}: results being written by {holder}; "
                                 "wait for that run to end, or choose another --out") from None
            with contextlib.suppress(FileNotFoundError):
                if os.stat(self.path).st_ino == os.fstat(fd).st_ino:
                    return fd
            os.close(fd)

    def __enter__(self):
        self.out.mkdir(parents=True, exist_ok=True)
        fd = self._acquire()
        os.ftruncate(fd, 0)
        os.write(fd, f"pid {os.getpid()}, started {time.strftime('%Y-%m-%d %H:%M:%S')}".encode())
        self._fd = fd
        for stale in self.out.glob(f".{self.name}.tmp*"):
            shutil.rmtree(stale, ignore_errors=True)
        return self

    def __exit__(self, *_):
        with contextlib.suppress(FileNotFoundError):     # removed while still locked, so a
            self.path.unlink()                            # waiting run sees a new file
        fcntl.flock(self._fd, fcntl.LOCK_UN)
        os.close(self._fd)


def publish(out, name: str, writers: dict) -> list[Path]:
    """Write ``{file name: write(path)}`` as one unit into ``out`` (see the module docstring).

    Files get the permissions the umask gives new files (0666 & ~umask).  An OSError while
    writing (full disk, file-size limit) is raised again naming the file it was writing.
    """
    out = Path(out)
    check_name(name)
    check_targets(out, writers)
    out.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=out, prefix=f".{name}.tmp"))
    try:
        for filename, write in writers.items():
            target = tmp / filename
            try:
                write(target)
            except OSError as err:
                raise OSError(err.errno, f"{err.strerror} while writing {out / filename}") from err
            os.chmod(target, 0o666 & ~umask())
        checkpoint()                                 # a signal swallowed while writing
        with signals_held():
            for filename in writers:
                os.replace(tmp / filename, out / filename)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return [out / f for f in writers]


def check_targets(out, filenames) -> None:
    """Refuse, before anything is written, a result file's name taken in ``out`` by a folder:
    its rename would fail after the others had replaced the previous set (a mixed set)."""
    for filename in filenames:
        target = Path(out) / filename
        if target.is_dir() and not target.is_symlink():
            raise InputError(f"{target}: a folder where a result file goes; allowed a file of "
                             "that name or none: move the folder, or choose another --out")


def disk_full(err: OSError) -> bool:
    """Whether ``err`` is a full disk or an exceeded file-size limit."""
    return err.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT)
