"""OutputDir: a run writes its new set into a staging folder, and the commit
replaces the old set with it as one unit (see the package's doc)."""

import csv
import json
import os
import secrets
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from .. import precision
from ..errors import NumericalError, SolveFailed, UserError
from .folders import OLD, STAGING, _link_tree, _make_parents, _reason, _remove, _remove_empty, check_target, recover
from .interrupts import COMMITTED, INTERRUPTS, _no_interrupts
from .locks import FolderLock, _locked

FAILURE = "failure.json"  # what every command writes when it exits 3: record_failure, its one writer
SLOW_COMMIT = "OPTDESIGN_TEST_SLOW_COMMIT"  # test only: pause (s) after each commit step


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
            text = json.dumps(precision.tree(data), indent=2, sort_keys=False, default=_json_default, allow_nan=False)
        except ValueError:
            key, value = _non_finite(json.loads(json.dumps(data, default=_json_default)))
            raise NumericalError(f"{self.target / name}: {key} came out {value}, not a finite number; "
                                 "nothing written") from None
        self.path(name).write_text(text + "\n", encoding="utf-8")

    def write_csv(self, name: str, columns: dict) -> None:
        """Columns of equal length, each at the precision its name states (precision.py)."""
        header = list(columns)
        cells = [precision.column(c, columns[c]) for c in header]
        with open(self.path(name), "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(header)
            w.writerows(zip(*cells, strict=True))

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
