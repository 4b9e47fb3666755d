"""The output-ownership tables: what each command writes into its folder, and
what it keeps of the old one. Every rule about which results folder a command
may replace is read from here (by the CLI, run-all and OutputDir's checks),
so adding a command or a file is one row.

``RESULTS/<name>/`` is shared: simulate, optimize and run-all write its top
level; each other command writes its own subfolder (``UNITS``), which the
shared-folder commands keep as they found it. A command may always replace a
folder that it made itself, and refuses one that holds what no command of its
row writes or keeps (a user's notes, the results root): nothing is deleted
that another command wrote.
"""

import json
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ..errors import SolveFailed, UserError
from ..output import FAILURE, OutputDir, keep_matching


@dataclass(frozen=True)
class Writes:
    """One command's share of the results: its default folder under
    ``RESULTS/<name>/`` (a format of the command's choices; "" is the
    problem's folder itself) and the top-level names it writes there."""

    folder: str
    files: tuple[str, ...]


WRITES = {
    "simulate": Writes("", ("kinematics.csv", "kinematics.pdf", "summary.json")),
    "optimize": Writes("", ("design.json", "report.pdf", "tradeoff.csv", "choices.csv", "region_*.pdf", "figure5_replica.pdf",
                            "kinematics.csv", "kinematics.pdf", "summary.json", "baseline", FAILURE)),
    "sweep": Writes("sweep-{param}", ("sweep.csv", "fit.json", "sweep.pdf", FAILURE)),
    "cam": Writes("cam-{design}", ("profile.csv", "profile.dxf", "profile.svg", "summary.json", "cam.pdf", FAILURE)),
    "loads": Writes("loads-{design}-{roller}{sweep}", ("loads.csv", "summary.json", "loads.pdf", "sweep.csv",
                                                       "sweep.pdf", FAILURE)),
    "yield": Writes("yield-{design}", ("yield.json", "samples.csv", "yield.pdf", FAILURE)),
    "animate": Writes("animation-{design}-{roller}", ("mechanism.gif", FAILURE)),
    "codesign": Writes("codesign", ("codesign.json", "profile.csv", "profile.dxf", "profile.svg", "sequential",
                                    "codesign.pdf", FAILURE)),
}
# The subfolders of RESULTS/<name>/ that each belong to one command's run
# (``cam-*`` for a folder named by the command's choices, ``codesign`` for a fixed one).
UNITS = tuple(sorted({w.folder.split("{")[0] + "*" if "{" in w.folder else w.folder
                      for w in WRITES.values() if w.folder}))
# run-all's row (optimize's files and its steps' subfolders: cam-<design>/, loads-<design>-<roller>/, codesign/)
# is the union of what its steps write: pipeline/runall.py adds it beside the step table.

# The subfolders a command writes inside its own folder (not units of their own),
# and what each holds: a user's file in one is refused, not deleted, and no
# other command may write into one (found by a hostile user, issue 27 items 2, 3).
INSIDE = {"baseline": WRITES["simulate"].files, "sequential": ("profile.csv",)}

# What each command carries over from its old folder (the rest of the old set goes).
KEEPS = {
    # it shares a problem's folder (optimize's files, every command's subfolder): those stay, its own are new;
    # anything else (a results root's problem folders, a codesign/ folder's files) is not a problem's folder: refused
    "simulate": keep_matching(*UNITS, *(f for f in WRITES["optimize"].files if f not in WRITES["simulate"].files)),
    "optimize": keep_matching(*UNITS),
    "run-all": keep_matching(*UNITS),  # what run-all does not write this time stays: never deleted
}

# The names that mark a folder as optdesign's (a folder holding none of them is
# a user's, never replaced): every literal file name of the table.
MARKERS = tuple(sorted({n for w in WRITES.values() for n in w.files if "." in n and not any(c in n for c in "*?[")}))


def owns(command: str) -> tuple[str, ...]:
    return WRITES[command].files


def default_folder(command: str, **choices) -> str:
    """The command's folder under RESULTS/<name>/, e.g. default_folder("cam", design="robust")."""
    return WRITES[command].folder.format(**choices)


def results_folder(command: str, target, problem: str | None = None) -> OutputDir:
    """The OutputDir of ``command`` at ``target``, with its row's rules; with
    ``problem``, a folder whose records name another problem is refused."""
    if problem is not None:
        check_same_problem(Path(target), problem)
    return OutputDir(target, keep=KEEPS.get(command), owns=owns(command), ours=MARKERS, inside=INSIDE)


def check_same_problem(target: Path, problem: str) -> None:
    """UserError when a JSON record at the top of ``target`` (or failure.json)
    names another problem: a command would keep its files beside its own, one
    folder holding two problems' results (found by a hostile user: simulate
    into another problem's optimize folder)."""
    for name in MARKERS:
        if not name.endswith(".json") or not (target / name).is_file():
            continue
        try:
            other = json.loads((target / name).read_text(encoding="utf-8")).get("problem")
        except (OSError, ValueError, AttributeError):
            continue  # not a record this check can read: the ownership rules still apply
        if isinstance(other, str) and other != problem:
            raise UserError(f"{target}: holds the results of problem {other!r} ({name}), not of {problem!r}; "
                            "refusing to mix them (name this problem's own folder)")


@contextmanager
def failing_with_record(out: OutputDir, problem: str, stage: str):
    """Exit 3 always leaves failure.json (over the old set), never nothing."""
    try:
        yield out
    except SolveFailed as exc:
        if not out.failed:
            raise out.record_failure(problem, stage, str(exc)) from exc
        raise
