"""Staged, atomic output: a run's files appear together or not at all.

Files are written into a hidden staging folder beside the target and moved
into place with os.replace only when the whole run succeeded, so an
interrupted or failed run leaves the previous results untouched.
"""

import csv
import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np


class OutputDir:
    def __init__(self, target):
        self.target = Path(target)
        self.stage: Path | None = None
        self.files: list[str] = []
        self.stale: list[str] = []
        self.failed = False  # fail_with was called: commit the failure record

    def __enter__(self) -> "OutputDir":
        parent = self.target.parent
        parent.mkdir(parents=True, exist_ok=True)
        self.stage = Path(tempfile.mkdtemp(prefix=f".staging-{self.target.name}-", dir=parent))
        return self

    def path(self, name: str) -> Path:
        """Where to write ``name`` (relative to the target) during the run."""
        p = self.stage / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if name not in self.files:
            self.files.append(name)
        return p

    def remove(self, name: str) -> None:
        """Delete ``name`` from the target when the run commits."""
        self.stale.append(name)

    def sub(self, folder: str) -> "SubDir":
        """A view that writes into ``folder`` of this output, in the same unit."""
        return SubDir(self, folder)

    def fail_with(self, name: str, data) -> None:
        """The run failed: commit only the JSON record ``name`` over the earlier
        results, even though the run ends with an exception."""
        self.write_json(name, data)
        self.failed = True

    def write_json(self, name: str, data) -> None:
        text = json.dumps(data, indent=2, sort_keys=False, default=_json_default)
        self.path(name).write_text(text + "\n", encoding="utf-8")

    def write_csv(self, name: str, columns: dict, fmt: str = "%.10g") -> None:
        header = list(columns)
        rows = np.column_stack([np.asarray(columns[c], dtype=float) for c in header])
        with open(self.path(name), "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(header)
            w.writerows([[fmt % v for v in row] for row in rows])

    def __exit__(self, exc_type, exc, tb):
        try:
            if exc_type is None or self.failed:
                self.target.mkdir(parents=True, exist_ok=True)
                for name in self.files:
                    dest = self.target / name
                    dest.parent.mkdir(parents=True, exist_ok=True)
                    os.replace(self.stage / name, dest)
                for name in self.stale:
                    (self.target / name).unlink(missing_ok=True)
        finally:
            shutil.rmtree(self.stage, ignore_errors=True)
        return False


class SubDir(OutputDir):
    """``folder`` inside an OutputDir: same staging, same commit."""

    def __init__(self, parent: OutputDir, folder: str):
        self.parent, self.folder = parent, folder
        self.target = parent.target / folder

    def path(self, name: str) -> Path:
        return self.parent.path(f"{self.folder}/{name}")

    def remove(self, name: str) -> None:
        self.parent.remove(f"{self.folder}/{name}")

    def fail_with(self, name: str, data) -> None:
        self.parent.fail_with(f"{self.folder}/{name}", data)


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"cannot write {type(o).__name__} as JSON")
