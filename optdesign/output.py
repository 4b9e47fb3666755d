"""Staged, atomic output: a results folder is the complete old set or the
complete new set, at every instant (or the next run restores one).

A run writes its whole new folder into ``.staging-<pid>-<token>-<name>``
beside the target. To commit, under a lock on the parent folder: the entries
it keeps from the old set (``keep``: other commands' subfolders, or all of
it for a failure record) are hard-linked in, then the target is renamed to
``.old-<pid>-<token>-<name>``, the staging folder to the target, and the old
one is deleted. Files of the old set that this run does not write do not
stay. Every run first recovers its parent: a missing target whose ``.old-``
copy exists gets it back; ``.old-`` copies beside a target and the
``.staging-`` folders of dead processes (SIGKILL) are deleted. The target's
path is checked (and its staging folder made) before any work.

Which old folders may be replaced: a folder that holds files but none of
``ours`` (the names that mark optdesign's results) is a user's and refused.
When the command names what it writes (``owns``, patterns of top-level
names), a target that holds any entry that is neither the command's own nor
kept by its ``keep`` is refused (UserError, exit 2, before any work): a user's
notes, another problem's or another command's results are never deleted. (The
safe rule of the two: carrying every foreign entry over would let stale files
of the same command stay.) The tables of who writes and keeps what are
optdesign/pipeline/outputs.py.

One run at a time per folder: from its checks to its commit a run holds
``.lock-<name>`` beside its target (and a shared lock on that of every folder
holding it that is a results folder or being written, so a run into
``RESULTS/<name>/`` and one into a subfolder of it, at any depth, do not
overlap either); a second run into a folder that is being written is refused
before any work, never silently the later commit.

This module is the package's floor (layer 0): it imports only ``errors``.
"""

import csv
import errno
import fcntl
import fnmatch
import json
import os
import secrets
import shutil
import signal
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .errors import NumericalError, SolveFailed, UserError

STAGING, OLD, LOCK = ".staging-", ".old-", ".lock-"
FAILURE = "failure.json"  # what every command writes when it exits 3: record_failure, its one writer
SLOW_COMMIT = "OPTDESIGN_TEST_SLOW_COMMIT"  # test only: pause (s) after each commit step


def keep_matching(*patterns):
    """``keep`` for OutputDir: old top-level entries whose names match stay."""
    return lambda name: any(fnmatch.fnmatchcase(name, p) for p in patterns)


class OutputDir:
    """``with OutputDir(target) as out:`` write through ``out``; on a clean
    exit (or after ``fail_with``) the new set replaces the target as one unit.
    ``keep(name)``: which top-level entries of the old set carry over."""

    def __init__(self, target, keep=None, owns=None, ours=None, inside=None):
        if str(target) == "":
            raise UserError("output folder: empty path")
        self.target = Path(target)
        if self.target.name in ("", ".", ".."):  # its staging folder's name would end in '..' (a 4 KB error at the end)
            raise UserError(f"{target}: ends in {self.target.name or '/'!r}; name the folder itself")
        self.keep = keep or (lambda name: False)
        self.owns = owns  # patterns of the top-level names the command writes (None: unchecked)
        self.ours = ours  # names that mark a folder as optdesign's results (None: unchecked)
        self.inside = inside or {}  # subfolder -> patterns of what a command writes in it (baseline/, sequential/)
        self._lock = None
        self.stage: Path | None = None
        self.files: list[str] = []
        self.dropped: set[str] = set()
        self.failed = False  # fail_with was called: commit the failure record
        self._made: list[Path] = []  # parent folders this run created

    # --- writing ---------------------------------------------------------

    def path(self, name: str) -> Path:
        """Where to write ``name`` (relative to the target) during the run."""
        p = self.stage / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if name not in self.files:
            self.files.append(name)
        return p

    def sub(self, folder: str) -> "SubDir":
        """A view that writes into ``folder`` of this output, in the same unit."""
        return SubDir(self, folder)

    def remove(self, name: str) -> None:
        """Do not carry top-level ``name`` over from the old set."""
        self.dropped.add(name.split("/")[0])

    def fail_with(self, name: str, data) -> None:
        """The run failed: the commit is the old set with only the JSON record
        ``name`` new, although the run ends with an exception."""
        for p in list(self.stage.iterdir()):
            shutil.rmtree(p) if p.is_dir() else p.unlink()
        self.files = []
        self.keep = lambda n: True
        self.write_json(name, data)
        self.failed = True

    def record_failure(self, problem: str, stage: str, message: str, *, say: str | None = None,
                       beside: bool = False, **extra) -> SolveFailed:
        """Write failure.json, the one record of an exit 3 (``problem``, ``success``,
        ``stage``, ``message``, then ``extra``): over the old set, or ``beside``
        the files this run wrote. Returns the SolveFailed to raise: ``say`` (or
        the message), ending with where the record is."""
        record = {"problem": problem, "success": False, "stage": stage, "message": message, **extra}
        if beside:
            self.write_json(FAILURE, record)
        else:
            self.fail_with(FAILURE, record)
        return SolveFailed(f"{say or message} (details: {self.target / FAILURE})")

    def write_json(self, name: str, data) -> None:
        """``data`` as JSON; a NaN or infinity (which JSON cannot hold) is a NumericalError naming its key."""
        try:
            text = json.dumps(data, indent=2, sort_keys=False, default=_json_default, allow_nan=False)
        except ValueError:
            key, value = _non_finite(json.loads(json.dumps(data, default=_json_default)))
            raise NumericalError(f"{self.target / name}: {key} came out {value}, not a finite number; "
                                 "nothing written") from None
        self.path(name).write_text(text + "\n", encoding="utf-8")

    def write_csv(self, name: str, columns: dict, fmt: str = "%.10g") -> None:
        header = list(columns)
        rows = np.column_stack([np.asarray(columns[c], dtype=float) for c in header])
        with open(self.path(name), "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(header)
            w.writerows([[fmt % v for v in row] for row in rows])

    # --- opening: checks before any work ----------------------------------

    def __enter__(self) -> "OutputDir":
        self._check()
        parent = self.target.parent
        self._made = _make_parents(parent, self.target)
        try:
            self._lock = FolderLock(self.target, self.ours or ())
            recover(parent)
            self._check()  # again: the recovery may have put back an old set that a killed run had moved aside
            self.stage = parent / f"{STAGING}{os.getpid()}-{secrets.token_hex(4)}-{self.target.name}"
            self.stage.mkdir()
        except OSError as exc:
            self._release()
            self._unmake()
            raise UserError(f"{self.target}: cannot write the output folder: {_reason(exc)}") from None
        except BaseException:
            self._release()
            self._unmake()
            raise
        return self

    def _check(self) -> None:
        check_target(self.target, self.owns, self.keep, self.ours, self.inside)

    def _release(self) -> None:
        if self._lock is not None:
            self._lock.release()
            self._lock = None

    # --- closing: commit or discard ----------------------------------------

    def __exit__(self, exc_type, exc, tb):
        swallowed = bool(INTERRUPTS) and not isinstance(exc, KeyboardInterrupt)  # a Ctrl-C a library caught
        # the failure a full disk must not hide: the exception, or the one whose record could not be written
        failure = exc if isinstance(exc, SolveFailed) else getattr(exc, "__context__", None)
        try:
            if not swallowed and (exc_type is None or self.failed):
                with _no_interrupts(self.target):
                    self._commit()
        except OSError as err:
            exc = err
        finally:
            self._release()  # its lock file goes first: then the folders this run made are empty again
            if self.stage.exists():
                shutil.rmtree(self.stage, ignore_errors=True)
                self._unmake()
        if isinstance(exc, OSError) and self._ours(exc.filename):
            if isinstance(failure, SolveFailed):  # a full disk keeps the failure's reason: exit 3
                head, sep, _ = str(failure).rpartition(" (details: ")  # the record is not there
                raise SolveFailed(f"{head if sep else failure}; {self._write_error(exc)}") from None
            raise self._write_error(exc) from None  # a full disk, say: one line, exit 2
        if swallowed:
            raise KeyboardInterrupt
        return False

    def _ours(self, filename) -> bool:
        return filename is None or str(filename).startswith((str(self.stage), str(self.target)))

    def _write_error(self, exc: OSError) -> UserError:
        where = str(exc.filename or self.target).replace(str(self.stage), str(self.target), 1)
        return UserError(f"{where}: cannot write the results: {_reason(exc)}; the old results are unchanged")

    def _commit(self) -> None:
        parent, old = self.target.parent, None
        with _locked(parent):
            if self.target.is_dir():
                written = {n.split("/")[0] for n in self.files}
                for entry in sorted(self.target.iterdir()):
                    n = entry.name
                    if n in written or n in self.dropped or n.startswith(".") or not self.keep(n):
                        continue
                    _link_tree(entry, self.stage / n)
                _pause("staged")
                old = parent / f"{OLD}{os.getpid()}-{secrets.token_hex(4)}-{self.target.name}"
                os.rename(self.target, old)
                _pause("old-moved-aside")
            os.rename(self.stage, self.target)
            COMMITTED.append(self.target)
            _pause("new-in-place")
        if old is not None:
            _remove(old)
            _pause("old-removed")

    def _unmake(self) -> None:
        _remove_empty(self._made)


class SubDir(OutputDir):
    """``folder`` inside an OutputDir: same staging, same commit."""

    def __init__(self, parent: OutputDir, folder: str):
        self.parent, self.folder = parent, folder
        self.target = parent.target / folder

    def path(self, name: str) -> Path:
        return self.parent.path(f"{self.folder}/{name}")

    def remove(self, name: str) -> None:
        self.parent.remove(self.folder)

    def fail_with(self, name: str, data) -> None:
        self.parent.fail_with(f"{self.folder}/{name}", data)


# --- checks ----------------------------------------------------------------


def check_target(target: Path, owns=None, keep=None, ours=None, inside=None) -> None:
    """UserError unless ``target`` can become an output folder: a folder or
    nothing, under folders, not the working folder, writable, and (when it
    holds files, with ``ours``) a folder of optdesign's own: one of ``ours``
    in it or in a subfolder; with ``owns``, every entry in it is one the
    command writes (``owns`` patterns) or keeps (``keep``), and every entry of
    a subfolder it writes (``inside``: name -> patterns) one the command
    writes there; not a subfolder of ``inside`` within a results folder (it
    belongs to the command that writes that folder)."""
    target = Path(target)
    inside = inside or {}
    if target.is_symlink():  # the commit renames the link, not the folder it names
        raise UserError(f"{target}: is a symbolic link (to {os.readlink(target)}); name the folder itself")
    for up in [target, *target.parents]:
        if up.exists() and not up.is_dir():
            what = "exists and is not a folder" if up == target else f"{up} is a file, not a folder"
            raise UserError(f"{target}: {what}")
    here = Path.cwd().resolve()
    if target.resolve() == here or target.resolve() in here.parents:
        raise UserError(f"{target}: is the working folder or holds it; name a folder for the results")
    if target.name in inside and ours and any((target.parent / r).exists() for r in ours):
        raise UserError(f"{target}: is the {target.name}/ subfolder of the results in {target.parent}, which "
                        "another command writes; refusing to replace it (name a folder of this command's own)")
    if target.is_dir():
        shown = [p for p in target.iterdir() if not p.name.startswith(".")]
        marked = ours is None or any((target / r).exists() or any(target.glob(f"*/{r}")) for r in ours)
        if shown and not marked:
            listed = ", ".join(ours[:6]) + (", ..." if len(ours) > 6 else "")
            raise UserError(f"{target}: exists and holds no optdesign results ({listed}); refusing to replace it")
        if owns is not None:
            keep = keep or (lambda name: False)
            foreign = sorted(p.name for p in target.iterdir()
                             if not keep_matching(*owns)(p.name) and not keep(p.name) and not _plumbing(p.name))
            if foreign:
                more = f" and {len(foreign) - 3} more" if len(foreign) > 3 else ""
                raise UserError(f"{target}: holds {', '.join(foreign[:3])}{more}, which this command neither "
                                "writes nor keeps; refusing to replace it (name the command's own folder)")
            for name, patterns in inside.items():
                sub = target / name
                if not (sub.is_dir() and keep_matching(*owns)(name)) or keep(name):
                    continue
                foreign = sorted(f"{name}/{p.name}" for p in sub.iterdir() if not keep_matching(*patterns)(p.name))
                if foreign:
                    more = f" and {len(foreign) - 3} more" if len(foreign) > 3 else ""
                    raise UserError(f"{target}: holds {', '.join(foreign[:3])}{more}, which this command does not "
                                    "write; refusing to replace it (move it out of the results folder)")
        for d in [target, *(p for p in target.rglob("*") if p.is_dir())]:
            if not os.access(d, os.W_OK | os.X_OK):
                raise UserError(f"{d}: not writable, so the old results could not be replaced")


def _make_parents(parent: Path, target: Path) -> list[Path]:
    missing = [p for p in [parent, *parent.parents] if not p.exists()][::-1]
    made = []
    try:
        for p in missing:
            p.mkdir()
            made.append(p)
    except OSError as exc:
        for p in reversed(made):
            p.rmdir()
        raise UserError(f"{target}: cannot make the output folder: {_reason(exc)}") from None
    return made


def _remove_empty(made: list[Path]) -> None:
    """Remove the folders ``made`` (outermost first in the list) that are empty, innermost first."""
    for d in reversed(made):
        try:
            d.rmdir()
        except OSError:
            break


@contextmanager
def folder_made(folder) -> None:
    """``folder`` (and its missing parents) made for a run whose writers share
    it, and removed on the way out if still empty: run-all's workers each
    unmake only what they made, so when they stop together an interrupted
    run would leave the results root behind, empty."""
    made = _make_parents(Path(folder), Path(folder))
    try:
        yield
    finally:
        _remove_empty(made)


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


# --- recovery ----------------------------------------------------------------


def recover(parent) -> None:
    """Restore or clean what killed runs left in ``parent`` (see the module doc)."""
    parent = Path(parent)
    if not parent.is_dir():
        return
    with _locked(parent):
        for p in sorted(parent.iterdir()):
            if p.name.startswith(LOCK):
                _remove_stale_lock(p)
                continue
            kind = STAGING if p.name.startswith(STAGING) else OLD if p.name.startswith(OLD) else None
            parts = p.name[len(kind):].split("-", 2) if kind else []
            if len(parts) != 3 or not parts[0].isdigit():
                continue
            pid, name = int(parts[0]), parts[2]
            if kind == STAGING and not _alive(pid):
                _remove(p)
            elif kind == OLD and not (parent / name).exists():
                os.rename(p, parent / name)  # killed between its two renames
            elif kind == OLD and not _alive(pid):
                _remove(p)  # killed while deleting the old set


def _remove(p: Path) -> None:
    """Delete a leftover: a folder's tree, or a link or file itself (never what a link names)."""
    if p.is_symlink() or not p.is_dir():
        p.unlink(missing_ok=True)
    else:
        shutil.rmtree(p, ignore_errors=True)


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@contextmanager
def _locked(folder: Path):
    """An exclusive lock on ``folder``: commits and recoveries in it take turns."""
    fd = os.open(folder, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


class InterruptedAfterCommit(KeyboardInterrupt):
    """Ctrl-C came during a commit, which was completed first: ``target``
    holds the complete new set."""

    def __init__(self, target: Path):
        super().__init__(str(target))
        self.target = target


# Every folder this process committed, in order: what an interrupt leaves on disk.
COMMITTED: list[Path] = []

# The SIGINTs of the run under ``interrupts_noted``. A library may catch the
# KeyboardInterrupt (CasADi turns one raised inside a Function call into a
# RuntimeError, which a caller can take for a failed evaluation); noted here,
# it still stops the run: no folder is committed once one is noted.
INTERRUPTS: list[int] = []


@contextmanager
def interrupts_noted():
    """A command's whole run: each SIGINT is noted, then raised as KeyboardInterrupt."""
    INTERRUPTS.clear()
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def note(signum, frame):
        INTERRUPTS.append(signum)
        raise KeyboardInterrupt

    def unraisable(info):  # raised in a destructor or weakref callback: noted, so not reported
        if not (INTERRUPTS and isinstance(info.exc_value, KeyboardInterrupt)):
            hook(info)

    previous, hook = signal.signal(signal.SIGINT, note), sys.unraisablehook
    sys.unraisablehook = unraisable
    _NOTING.append(True)
    try:
        yield
    finally:
        _NOTING.pop()
        signal.signal(signal.SIGINT, previous)
        sys.unraisablehook = hook


_NOTING: list = []  # one entry per interrupts_noted block running now


def stop_if_interrupted() -> None:
    """Raise KeyboardInterrupt if a Ctrl-C was noted, during the command that
    is running, that something caught (a library's ``except``, a destructor):
    called before each solve and at each step of a long loop, so such a Ctrl-C
    stops the run within a step instead of letting it go on to the end and
    commit nothing. After the command (INTERRUPTS still says what it met),
    nothing: a notebook's next command runs."""
    if _NOTING and INTERRUPTS:
        raise KeyboardInterrupt


@contextmanager
def _no_interrupts(target: Path):
    """SIGINT waits until the commit is done: the handler only records it for
    the commit's duration (a signal mask would hold only in this thread, and
    the signal may land in another one), and InterruptedAfterCommit follows."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    got = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: got.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if got:
        raise InterruptedAfterCommit(target)


def caused_by_interrupt(exc: BaseException) -> bool:
    """A KeyboardInterrupt is ``exc`` or its cause or context (or theirs): a
    Ctrl-C inside a CasADi call made from numpy or scipy surfaces as a
    SystemError "... returned a result with an exception set"."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def _plumbing(name: str) -> bool:
    """This module's own hidden entries (staging, old sets, locks)."""
    return name.startswith((STAGING, OLD, LOCK))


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


def _link_tree(src: Path, dest: Path) -> None:
    """``src`` copied to ``dest`` by hard links (a real copy where links fail)."""
    if src.is_dir() and not src.is_symlink():
        dest.mkdir()
        for p in src.iterdir():
            _link_tree(p, dest / p.name)
        return
    try:
        os.link(src, dest, follow_symlinks=False)
    except OSError as exc:
        if exc.errno not in (errno.EXDEV, errno.EPERM, errno.EMLINK, errno.ENOTSUP):
            raise
        shutil.copy2(src, dest, follow_symlinks=False)


def _pause(step: str) -> None:
    delay = os.environ.get(SLOW_COMMIT)
    if delay:
        print(f"optdesign-test: {step}", file=sys.stderr, flush=True)
        time.sleep(float(delay))


def _non_finite(data, key=""):
    """(dotted key, value) of the first NaN or infinity in ``data``, or None."""
    if isinstance(data, float) and not np.isfinite(data):
        return key or "<top level>", data
    items = data.items() if isinstance(data, dict) else enumerate(data) if isinstance(data, list) else ()
    for k, v in items:
        found = _non_finite(v, f"{key}.{k}" if key else str(k))
        if found:
            return found
    return None


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"cannot write {type(o).__name__} as JSON")
