"""run-all: for each problem file, the steps of ``STEPS`` in order into the
problem's folder, which is committed as ONE unit: all of it is new, or none of
it (a failure commits only failure.json over the old set).

A step is ``Step(name, function, writes)``: function(run) takes its stage's
result from ``run.study`` (the problem's Study: what an earlier step made is
kept there, so nothing is made twice), writes into ``run.out`` (``run.out.sub("folder")`` for a subfolder) and returns
its message line(s); ``writes`` are the top-level names it writes. Adding a
stage to run-all is one line in ``STEPS``. What the steps that run do not
write stays as it was: other commands' subfolders, and the files of steps left
out by ``stages``.

Problems run one after another (``jobs=1``) or in a process pool; each
problem's bytes are the same either way, and so is the printed output (in file
order).
"""

import multiprocessing
import os
import signal
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

from .. import options, output
from ..errors import SolveFailed, UserError
from ..model import GeometryError
from ..output import OutputDir, keep_matching
from ..problem import Problem, load_problem
from .outputs import INSIDE, MARKERS, UNITS, WRITES, Writes
from .study import Study


@dataclass
class Run:
    """One problem's pass through the steps."""

    problem: Problem
    out: OutputDir  # the problem's folder, committed as one unit
    study: Study  # the problem's results, each made once


@dataclass(frozen=True)
class Step:
    name: str
    run: Callable  # Run -> message line(s)
    writes: tuple[str, ...] = ()  # top-level names (patterns) it writes into the problem's folder


def optimize_step(run: Run) -> str:
    from ..report.stages import write_optimize

    return write_optimize(run.out, run.study.outcome, run.study.figures)


def cam_step(run: Run) -> str:
    from ..report.stages import write_cam_result

    return "\n".join(write_cam_result(run.out.sub(f"cam-{which}"), run.study.cam(which))
                     for which in run.problem.cam.designs)


def loads_step(run: Run) -> str:
    """Loads at the problem's operating point: baseline and optimum, circle and cam (the cam step's cam)."""
    from ..report.stages import write_loads_result

    return "\n".join(write_loads_result(run.out.sub(f"loads-{which}-{roller}"), run.study.loads(which, roller))
                     for which in ("baseline", "optimum") for roller in ("circle", "cam"))


def codesign_step(run: Run) -> str:
    """The robust co-design (issue 13) into codesign/: from the study's robust
    design and the cams of the robust design and of the baseline (the cam
    step's, when it made them), so nothing is searched twice."""
    from ..report.stages import write_codesign_result

    return write_codesign_result(run.out.sub("codesign"), run.study.codesign())


STEPS = [
    Step("optimize", optimize_step, WRITES["optimize"].files),
    Step("cam", cam_step, ("cam-*",)),
    Step("loads", loads_step, ("loads-*",)),
    # after loads: it needs only optimize's robust design and cam's cams, and nothing reads it
    Step("codesign", codesign_step, ("codesign",)),
]
STAGE_NAMES = tuple(s.name for s in STEPS)
# What the steps import where they run (the CLI starts fast without them): run-all's forkserver
# imports them once, and each worker forked from it has them (1.3 CPU-s of each worker's 1.8).
STEP_IMPORTS = tuple(f"optdesign.{m}" for m in (
    "design.optimize", "design.figures", "cam.run", "loads.run", "codesign", "report.stages",
    "report.design_report", "report.cam_report", "report.loads_report", "report.codesign_report")) + ("scipy.integrate",)
# run-all's row of the ownership table: whatever its steps write.
WRITES["run-all"] = Writes("", tuple(dict.fromkeys(w for s in STEPS for w in s.writes)))


def steps_named(names) -> list[Step]:
    """The steps ``names`` (a list, or "optimize,cam"), in run-all's order; an unknown one is a UserError."""
    if names is None:
        return list(STEPS)
    if isinstance(names, str):
        names = [n.strip() for n in names.split(",")]
    known = [s.name for s in STEPS]
    unknown = [n or "(an empty name)" for n in names if n not in known]  # 'optimize,' said '(none given)'
    if unknown or not names:
        raise UserError(f"--stages {','.join(names)!s}: unknown stage {', '.join(unknown) or '(none given)'}; "
                        f"use some of {','.join(known)}")
    return [s for s in STEPS if s.name in names]


def _keep(steps: list[Step]):
    """What a pass keeps of the old folder: every unit, and all that its steps do not write."""
    units, written = keep_matching(*UNITS), keep_matching(*(w for s in steps for w in s.writes))
    return lambda name: units(name) or not written(name)


def run_problem(path, results_root, steps=None) -> list[str]:
    """The steps on one problem file into RESULTS/<name>/; its message lines."""
    problem = load_problem(path)
    steps = list(steps or STEPS)
    lines = []
    with OutputDir(Path(results_root) / problem.name, keep=_keep(steps), owns=WRITES["run-all"].files,
                   ours=MARKERS, inside=INSIDE) as out:
        run = Run(problem, out, Study(problem))
        for step in steps:
            try:
                lines.append(step.run(run))
            except SolveFailed as exc:
                if not out.failed:  # the old set stays, with what broke
                    out.record_failure(problem.name, step.name, str(exc))
                raise
    return lines


def _named(path, exc):
    """``exc`` with the problem file in its message (once)."""
    if str(path) in str(exc):
        return exc
    try:
        return type(exc)(f"{path}: {exc}")
    except TypeError:
        return exc


def _one(path, results_root, steps) -> tuple[list[str], Exception | None]:
    try:
        return run_problem(path, results_root, steps), None
    except (UserError, SolveFailed, GeometryError) as exc:
        return [], _named(path, exc)
    except OSError as exc:  # the file system refused a path: this problem's one line, the others still run
        where = f"{exc.filename}: " if exc.filename else ""
        return [], UserError(f"{path}: {where}{exc.strerror or exc}")


def _worker_start() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # idle workers ignore Ctrl-C; a task takes it


def _worker_task(path, results_root, stage_names, opts: options.Options):
    """One problem in a worker: (lines, error, folders committed)."""
    try:
        with options.using(opts), output.interrupts_noted():
            lines, exc = _one(path, results_root, steps_named(stage_names))
        if output.INTERRUPTS:  # a Ctrl-C some library caught: this problem committed nothing
            raise KeyboardInterrupt
        return lines, exc, [str(p) for p in output.COMMITTED]
    except SystemError as err:  # its cause would not survive the pickle back to the parent
        if output.caused_by_interrupt(err):
            raise KeyboardInterrupt from None
        raise
    finally:  # interrupts_noted has put back the idle worker's SIG_IGN
        output.COMMITTED.clear()


def default_jobs(problems: int) -> int:
    return max(1, min(os.cpu_count() or 1, problems))


def run_all(folder, results_root, echo=print, *, jobs: int | None = None, stages=None) -> list:
    """Every *.yaml in ``folder``: [(path, error or None)]. A bad or failing
    problem does not stop the rest; an interrupt stops all. ``jobs``: worker
    processes (default min(cores, problems); 1 runs here); ``stages``: the
    step names to run (default all)."""
    steps = steps_named(stages)
    if not Path(folder).is_dir():
        raise UserError(f"{folder}: {'not a folder' if Path(folder).exists() else 'no such folder'} "
                        "(run-all takes the folder of the problem files)")
    files = sorted(p for p in Path(folder).glob("*.yaml") if not p.name.startswith("."))  # not .hidden.yaml
    if not files:
        raise UserError(f"{folder}: no *.yaml problem files")
    jobs = default_jobs(len(files)) if jobs is None else jobs
    if jobs < 1:
        raise UserError(f"-j {jobs}: must be at least 1")
    problems = _one_folder_each(files, results_root)
    outcomes = []
    if jobs == 1 or len(files) == 1:
        for path in files:
            lines, exc = _one(path, results_root, steps)
            for line in lines:
                echo(line)
            outcomes.append((path, exc))
        return outcomes
    with output.folder_made(results_root):  # the workers share it: none of them removes it
        return _pool_run(files, problems, results_root, steps, jobs, echo)


def _one_folder_each(files, results_root) -> dict:
    """Two problem files of one name would write one folder (the later one
    over the earlier, or two workers at once): a UserError before any work.
    A file that does not load is left to its own turn, which reports it.
    Returns {path: Problem} of the files that load (the pool's order reads them)."""
    seen, loaded = {}, {}
    for path in files:
        try:
            loaded[path] = load_problem(path)
        except (UserError, GeometryError):
            continue
        name = loaded[path].name
        if name in seen:
            raise UserError(f"{path}: name {name!r} is also {seen[name]}'s; both would write "
                            f"{Path(results_root) / name}: give each problem file its own name")
        seen[name] = path
    return loaded


def expected_work(problem: Problem | None) -> float:
    """A problem's rough relative cost, for the pool's order: each discrete choice
    is a search of its own, and a loaded stroke judges each search and cam by the
    loads stage at every point (about ten times the kinematic work, ye2023-flight
    against ye2023). A file that does not load (None) costs nothing: its turn reports it."""
    from ..design.choices import choices_of, has_choices

    if problem is None:
        return 0.0
    searches = len(choices_of(problem)) if has_choices(problem) else 1
    points = max(1, len(problem.loads.points or ())) if problem.stroke.judged == "loaded" else 0
    return (1 + searches) * (1 + 2 * points)


def longest_first(files, problems: dict) -> list:
    """``files`` by the expected_work of their ``problems`` (_one_folder_each's), largest first
    (ties in file order): the pool starts the long problem at once instead of leaving it
    to run alone at the end."""
    return sorted(files, key=lambda p: -expected_work(problems.get(p)))


def _pool_run(files, problems, results_root, steps, jobs, echo) -> list:
    names = [s.name for s in steps]
    context = multiprocessing.get_context("forkserver" if "forkserver" in multiprocessing.get_all_start_methods()
                                          else "spawn")
    if context.get_start_method() == "forkserver":  # the workers' imports once, in the server: 1.8 CPU-s each
        context.set_forkserver_preload([__name__, *STEP_IMPORTS])
    workers = min(jobs, len(files))
    pool = ProcessPoolExecutor(workers, mp_context=context, initializer=_worker_start)
    waiting, futures, outcomes = longest_first(files, problems), {}, []
    try:
        while len(outcomes) < len(files):
            # a task goes to the pool only when a worker is free: one submitted early waits in the pool's
            # call queue, where a Ctrl-C cannot cancel it (a worker then ran a whole problem after it)
            while waiting and sum(not f.done() for f in futures.values()) < workers:
                p = waiting.pop(0)
                futures[p] = pool.submit(_worker_task, str(p), str(results_root), names, options.current())
            wait([f for f in futures.values() if not f.done()], return_when=FIRST_COMPLETED)
            while len(outcomes) < len(files) and files[len(outcomes)] in futures \
                    and futures[files[len(outcomes)]].done():  # read (and printed) in file order
                path = files[len(outcomes)]
                lines, exc, committed = _result(futures[path])
                output.COMMITTED.extend(Path(c) for c in committed)
                for line in lines:
                    echo(line)
                outcomes.append((path, exc))
    except KeyboardInterrupt:
        _stop(pool, list(futures.values()))
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return outcomes


def _result(future):
    try:
        return future.result()
    except output.InterruptedAfterCommit as exc:  # a worker committed, then stopped
        output.COMMITTED.append(Path(str(exc)))
        raise KeyboardInterrupt from None


def _stop(pool: ProcessPoolExecutor, futures) -> None:
    """Ctrl-C: no new problem starts, running ones get SIGINT (they write
    nothing new); what a worker committed before it stopped is recorded."""
    for f in futures:
        f.cancel()
    for pid in list(getattr(pool, "_processes", {}) or {}):
        try:
            os.kill(pid, signal.SIGINT)
        except ProcessLookupError:
            pass
    for f in futures:
        if f.cancelled():
            continue
        try:
            _, _, committed = f.result()
            output.COMMITTED.extend(Path(c) for c in committed)
        except output.InterruptedAfterCommit as exc:
            output.COMMITTED.append(Path(str(exc)))
        except BaseException:  # noqa: BLE001, S110 (interrupted or failed: nothing of it committed)
            pass
