"""One run at a time per folder: ``.lock-<name>`` beside it, held from a
run's checks to its commit, and a lock on a parent folder while a commit or
recovery changes it."""

import fcntl
import os
from contextlib import contextmanager
from pathlib import Path

from ..errors import UserError

LOCK = ".lock-"


@contextmanager
def _locked(folder: Path):
    """An exclusive lock on ``folder``: commits and recoveries in it take turns."""
    fd = os.open(folder, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


class FolderLock:
    """``.lock-<name>`` beside ``target``, held exclusively (and the parent's
    lock shared) until ``release``; a folder another run holds is refused."""

    def __init__(self, target: Path, ours=()):
        self.held: list[tuple[int, Path]] = []
        try:
            self._take(target, fcntl.LOCK_EX)
            # Every folder holding it too, shared, when it is a results folder itself or a run
            # holds it (so a run two levels inside a folder being written is refused, not deleted
            # by that run's commit); not the others (the working folder would get lock files).
            for up in target.parents:
                if up.parent == up:
                    break
                if (up.parent / f"{LOCK}{up.name}").exists() or any((up / n).exists() for n in ours):
                    try:
                        self._take(up, fcntl.LOCK_SH)
                    except PermissionError:
                        pass  # a folder the user cannot write beside: no run can commit it
        except BaseException:
            self.release()
            raise

    def _take(self, folder: Path, kind: int) -> None:
        path = folder.parent / f"{LOCK}{folder.name}"
        while True:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, kind | fcntl.LOCK_NB)
            except BlockingIOError:
                os.close(fd)
                what = folder if kind == fcntl.LOCK_EX else f"{folder} (a folder holding it)"
                raise UserError(f"{what}: another optdesign run is writing it now; wait for it to finish, "
                                "or name another output folder") from None
            try:
                same = os.fstat(fd).st_ino == os.stat(path).st_ino  # not unlinked by its last holder meanwhile
            except FileNotFoundError:
                same = False
            if same:
                self.held.append((fd, path))
                return
            os.close(fd)

    def release(self) -> None:
        while self.held:
            fd, path = self.held.pop()
            try:
                if _try_exclusive(fd):  # nobody else shares it: the file may go
                    path.unlink(missing_ok=True)
            finally:
                os.close(fd)


def _remove_stale_lock(path: Path) -> None:
    """A lock file no run holds (its run was killed): it goes."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        if _try_exclusive(fd):
            path.unlink(missing_ok=True)
    finally:
        os.close(fd)


def _try_exclusive(fd: int) -> bool:
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except BlockingIOError:
        return False
