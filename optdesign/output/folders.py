"""The folders of a results set: the checks before any work (may this
target be replaced?), making and removing parent folders, the recovery of
what killed runs left, and the hard-linked copy of kept entries."""

import errno
import fnmatch
import os
import shutil
from contextlib import contextmanager
from pathlib import Path

from ..errors import UserError
from .locks import LOCK, _locked, _remove_stale_lock

STAGING, OLD = ".staging-", ".old-"


def keep_matching(*patterns):
    """``keep`` for OutputDir: old top-level entries whose names match stay."""
    return lambda name: any(fnmatch.fnmatchcase(name, p) for p in patterns)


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


def _plumbing(name: str) -> bool:
    """This module's own hidden entries (staging, old sets, locks)."""
    return name.startswith((STAGING, OLD, LOCK))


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
