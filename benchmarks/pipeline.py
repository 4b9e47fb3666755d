"""`make optimize`'s run-all: this tree against a baseline commit, in one process tree.

Target (issue 25, item 6): `make optimize` (run-all over problems/, every
stage, one worker per problem) under TARGET_WALL_S on this 2-core machine.
Each tree runs its own problems/ in a child process of this script, one
after the other, timed by wall clock (a busy machine slows both alike), and
the ratio of the two is printed beside the target.

``--cpu``: also each problem alone (run-all on a folder holding that one
file, -j 1, so that its CPU time is this script's children's): CPU-s and wall
per problem, for both trees, with their ratio; the total over the problems,
and the two-core floor it sets (total / 2), beside the target.

    .venv/bin/python benchmarks/pipeline.py [--baseline REV] [--jobs N] [--cpu] [--no-baseline]
"""

import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _args import OneLine

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "877e329"  # main as issue 25's speed pass found it
TARGET_WALL_S = 90.0
RUN = "import sys; from optdesign.cli import main; sys.exit(main(sys.argv[1:]))"


def timed_run(code_root: Path, args: list[str]) -> tuple[float, float]:
    """(wall s, CPU s of the child and the children it waited for) of one `optdesign ARGS`
    importing the package from ``code_root``. A process pool's workers are the
    forkserver's children, not counted: CPU is meaningful at -j 1 only."""
    env = dict(os.environ, PYTHONPATH=str(code_root))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", RUN, *args], cwd=code_root, env=env, check=True,
                   stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def default_jobs(root: Path) -> int:
    """The Makefile's JOBS: one worker per problem, up to the cores."""
    return max(1, min(len(list((root / "problems").glob("*.yaml"))), os.cpu_count() or 1))


def per_problem(root: Path, tmp: Path, tag: str) -> dict:
    """{problem file stem: (wall, CPU)} of run-all on each file alone, -j 1."""
    out = {}
    for f in sorted((root / "problems").glob("*.yaml")):
        one = tmp / f"{tag}-{f.stem}"
        one.mkdir()
        shutil.copy(f, one / f.name)
        for extra in (root / "problems").iterdir():  # what a problem file names beside it (catalogue/)
            if extra.is_dir():
                os.symlink(extra, one / extra.name)
        out[f.stem] = timed_run(root, ["run-all", str(one), "--results", str(tmp / f"{tag}-out-{f.stem}"), "-j", "1"])
    return out


def main() -> int:
    ap = OneLine(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default=BASELINE)
    ap.add_argument("--no-baseline", action="store_true", help="this tree only")
    ap.add_argument("--jobs", type=int, default=None, help="run-all -j (default: the Makefile's JOBS)")
    ap.add_argument("--cpu", action="store_true", help="also each problem alone at -j 1: CPU-s per problem")
    a = ap.parse_args()
    jobs = a.jobs or default_jobs(ROOT)
    with tempfile.TemporaryDirectory(prefix="optdesign-bench-") as tmp:
        tmp = Path(tmp)
        trees = {"this tree": ROOT}
        if not a.no_baseline:
            old = tmp / "baseline"
            old.mkdir()
            archive = subprocess.run(["git", "-C", str(ROOT), "archive", a.baseline], check=True,
                                     capture_output=True).stdout
            subprocess.run(["tar", "-x", "-C", str(old)], input=archive, check=True)
            trees[f"baseline {a.baseline}"] = old
        walls, cpus = {}, {}
        for i, (name, root) in enumerate(trees.items()):
            walls[name] = timed_run(root, ["run-all", str(root / "problems"), "--results", str(tmp / f"all{i}"),
                                           "-j", str(jobs)])[0]
            if a.cpu:
                cpus[name] = per_problem(root, tmp, f"t{i}")
    base = None if a.no_baseline else f"baseline {a.baseline}"
    mine = walls["this tree"]
    print(f"run-all problems -j {jobs} (make optimize): this tree {mine:.1f} s wall, target < {TARGET_WALL_S:g} s: "
          f"{'met' if mine < TARGET_WALL_S else 'NOT MET'}"
          + ("" if base is None else f"; {base} {walls[base]:.1f} s wall, ratio {mine / walls[base]:.2f}"))
    if a.cpu:
        total = {name: sum(c for _, c in rows.values()) for name, rows in cpus.items()}
        for stem, (wall, cpu) in cpus["this tree"].items():
            line = f"  {stem} alone (-j 1): {cpu:.1f} CPU-s, {wall:.1f} s wall"
            if base is not None and stem in cpus[base]:
                line += f"; baseline {cpus[base][stem][1]:.1f} CPU-s, ratio {cpu / cpus[base][stem][1]:.2f}"
            print(line)
        line = (f"  total {total['this tree']:.1f} CPU-s: two cores cannot go below {total['this tree'] / 2:.1f} s "
                f"(target < {TARGET_WALL_S:g} s: {'met' if total['this tree'] / 2 < TARGET_WALL_S else 'NOT MET'})")
        if base is not None:
            line += f"; baseline {total[base]:.1f} CPU-s, ratio {total['this tree'] / total[base]:.2f}"
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
