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

This package is the floor (layer 0): it imports only ``errors`` and
``precision`` (the one rounding of every number it writes). Its modules, by job:
``folders`` (checks, recovery), ``locks``, ``interrupts`` and ``commit`` (OutputDir).
"""

from .commit import FAILURE, SLOW_COMMIT, OutputDir, SubDir
from .folders import OLD, STAGING, check_target, folder_made, keep_matching, recover
from .interrupts import COMMITTED, INTERRUPTS, InterruptedAfterCommit, caused_by_interrupt, interrupts_noted, stop_if_interrupted
from .locks import LOCK, FolderLock

__all__ = ["COMMITTED", "FAILURE", "INTERRUPTS", "LOCK", "OLD", "SLOW_COMMIT", "STAGING", "FolderLock",
           "InterruptedAfterCommit", "OutputDir", "SubDir", "caused_by_interrupt", "check_target", "folder_made",
           "interrupts_noted", "keep_matching", "recover", "stop_if_interrupted"]
