"""One writer per results folder: an OS lock on ``DIR/.lock``, held for the whole of a league's run.

The lock is ``flock(2)`` on the file (POSIX; taken without waiting). The kernel drops it when the
holder's last descriptor closes, so a holder killed with SIGKILL frees it at once: a lock never goes
stale, and no pid check or lock timeout is needed. The file itself stays; while held it names the
holder (pid, host, start time), which is what a second process reports::

    tpot-tournament: out/q: in use by another tpot-tournament (pid 4242 on host, since 2026-12-16T15:03:38+00:00);
    wait for it to finish, or choose another --out

The descriptor is opened close-on-exec, and a forked child (the process executor forks its workers)
closes its copy at once, so worker processes never inherit (and never prolong) the lock.
"""

from __future__ import annotations

import datetime as _dt
import fcntl
import os
import socket
import weakref
from pathlib import Path

LOCK_FILE = ".lock"


class FolderBusy(Exception):
    """Another process holds the folder's lock; the message names it."""


_held: "weakref.WeakSet[FolderLock]" = weakref.WeakSet()


def _close_in_child() -> None:
    """In a forked child: closes the copies of the locks' descriptors. Only a close: flock's LOCK_UN here
    would release the parent's lock too (the two descriptors share one open file)."""
    for lock in list(_held):
        if lock._fd is not None:
            os.close(lock._fd)
            lock._fd = None
    _held.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_close_in_child)


class FolderLock:
    """``with FolderLock(out):`` holds the folder's lock (FolderBusy when another process holds it)."""

    def __init__(self, folder: str | os.PathLike):
        self.folder = Path(folder)
        self.path = self.folder / LOCK_FILE
        self._fd: int | None = None

    def acquire(self) -> None:
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _read_holder(fd)
            os.close(fd)
            raise FolderBusy(f"{self.folder}: in use by another tpot-tournament ({holder}); wait for it to finish, "
                             f"or choose another --out") from None
        except BaseException:
            os.close(fd)
            raise
        now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
        text = f"pid {os.getpid()} on {socket.gethostname()}, since {now}\n".encode()
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, text, 0)
        except BaseException:
            os.close(fd)
            raise
        self._fd = fd
        _held.add(self)

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)          # closing the descriptor drops the lock
            self._fd = None
        _held.discard(self)

    def __enter__(self) -> "FolderLock":
        self.acquire()
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def _read_holder(fd: int) -> str:
    try:
        text = os.pread(fd, 200, 0).decode("utf-8", "replace").strip()
    except OSError:
        text = ""
    return text if text.startswith("pid ") and "\n" not in text else "its pid is not recorded yet"
