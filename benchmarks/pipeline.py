"""run-all over problems/: this tree against a baseline commit, in one process tree.

Target (issue 15, item 4): `run-all --stages optimize,cam,loads` over problems/
takes <= 0.55x the baseline's run-all (the main before issue 15, whose run-all
ran exactly those stages, one problem after another). Both runs are child
processes of this script, one after the other, timed by wall clock (the
target's measure; a busy machine slows both). CPU time is shown for the
baseline only: run-all's process-pool workers are not children this script
can account for.

    .venv/bin/python benchmarks/pipeline.py [--baseline REV] [--jobs N ...]

``--jobs``: this tree's run-all -j, one run each (default: run-all's own
default, min(cores, problems)); the baseline has no -j (its run-all runs the
problems one after another) and runs once.
"""

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "9e5b5b4"  # main as issue 15 found it
TARGET = 0.55
RUN = "import sys; from optdesign.cli import main; sys.exit(main(sys.argv[1:]))"


def timed_run(code_root: Path, args: list[str]) -> tuple[float, float]:
    """(wall s, CPU s) of one `optdesign ARGS` importing the package from ``code_root``."""
    env = dict(os.environ, PYTHONPATH=str(code_root))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", RUN, *args], cwd=code_root, env=env, check=True,
                   stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default=BASELINE)
    ap.add_argument("--jobs", type=int, nargs="+", default=[None], help="this tree's -j, each (default: run-all's)")
    a = ap.parse_args()
    stages = ["--stages", "optimize,cam,loads"]
    with tempfile.TemporaryDirectory(prefix="optdesign-bench-") as tmp:
        old = Path(tmp) / "baseline"
        old.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", a.baseline], check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(old)], input=archive, check=True)
        # each tree runs its own problems/ (the problem file's loads section changed in between)
        base = timed_run(old, ["run-all", str(old / "problems"), "--results", str(Path(tmp) / "old")])
        new = {}
        for jobs in a.jobs:
            j = [] if jobs is None else ["-j", str(jobs)]
            new[jobs] = timed_run(ROOT, ["run-all", str(ROOT / "problems"), "--results", str(Path(tmp) / f"new{jobs}"),
                                         *stages, *j])
    print(f"baseline {a.baseline}: run-all {base[0]:.1f} s wall, {base[1]:.1f} s CPU")
    for jobs, (wall, _) in new.items():
        ratio = wall / base[0]
        how = "default -j" if jobs is None else f"-j {jobs}"
        print(f"this tree: run-all --stages optimize,cam,loads ({how}) {wall:.1f} s wall; "
              f"ratio (wall) {ratio:.2f}, target <= {TARGET}: {'met' if ratio <= TARGET else 'NOT MET'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
