"""The pipeline as library functions, for the command line and notebooks alike.

A stage takes a Problem (and a design or an upstream result) and returns a
result object; it writes nothing. The writers in optdesign/report/stages.py
write a result into an OutputDir and return the one line the CLI prints.

``run_all`` runs, for each problem file, the steps of ``RUN_ALL`` in order
into the problem's folder, which is committed as ONE unit: all of it is new,
or none of it (a failure commits only failure.json over the old set). A step is ``Step(name, function)`` where function(run) runs
its stage (reading upstream results from ``run.results``, e.g.
``run.results["optimize"]``), stores its result in ``run.results[name]``,
writes into ``run.out`` (``run.out.sub("folder")`` for a subfolder) and
returns its message line(s). Adding a stage to run-all is one line in
``RUN_ALL``.
"""

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from .design.optimize import Outcome, design_search
from .design.optimize import optimize as _optimize
from .errors import SolveFailed, UserError
from .model import Design, GeometryError, Kinematics
from .problem import Problem, design_of, load_problem
from .report.output import OutputDir, keep_matching

SIMULATE_POINTS = 3600  # crank angles of simulate (and of every judged design)
SWEEP_POINTS = 720


def no_progress(desc: str):
    """A progress factory that shows nothing: desc -> (iterable -> iterable)."""
    return iter


def tqdm_progress(desc: str):
    """A tqdm bar on a terminal, quiet elsewhere."""
    from tqdm import tqdm

    return lambda items: tqdm(items, desc=desc, unit="run", leave=False, disable=None)


# --- stages ------------------------------------------------------------------


def simulate(problem: Problem, design: Design | None = None, points: int = SIMULATE_POINTS) -> Kinematics:
    """Kinematics of ``design`` (default: the problem's baseline)."""
    from .model import simulate as simulate_design

    return simulate_design(design or design_of(problem), points)


def sweep(problem: Problem, param: str, values, points: int = SWEEP_POINTS, progress=iter, design=None):
    """Simulate the design (default: the baseline) over values of one parameter."""
    from .model.sweep import sweep as sweep_design

    return sweep_design(design or design_of(problem), param, values, points, progress)


def optimize(problem: Problem, progress=iter, verbose: bool = False) -> Outcome:
    """The design search, then the exact model's judgement of optimum and baseline."""
    return _optimize(problem, progress, verbose)


@dataclass
class CamResult:
    problem: Problem
    which: str  # "baseline" or "optimum"
    method: str  # whose profile is exported: "transcription" or "march"
    outcome: object  # cam.run.CamOutcome

    @property
    def title(self) -> str:
        return f"{self.problem.name} ({self.which})"


def design_for(problem: Problem, which: str, upstream: Outcome | None = None, progress=iter,
               verbose: bool = False) -> Design:
    """The baseline, the nominal optimum, or the robust design (from
    ``upstream`` when given); a search that fails raises SolveFailed."""
    from .design.robust import robust_search

    if which == "baseline":
        return design_of(problem)
    if which not in ("optimum", "robust"):
        raise UserError(f"--design {which!r}: use baseline, optimum or robust")
    result = upstream.result if upstream is not None else design_search(problem, progress, verbose)
    if not result.success:
        raise SolveFailed(f"{problem.name}: no optimum: {result.message}")
    if which == "optimum":
        return result.design
    found = upstream.robust.search if upstream is not None else robust_search(problem, result.design, verbose=verbose)
    if not found.success:
        raise SolveFailed(f"{problem.name}: no robust design: {found.message}")
    return found.point.design


def yield_of(problem: Problem, which: str = "optimum", samples: int | None = None, upstream: Outcome | None = None,
             progress=iter, verbose: bool = False):
    """The yield stage: Monte Carlo of the ``which`` design under the
    problem's tolerances, with first-order variance shares (design.yield_.YieldStudy)."""
    from .design.yield_ import yield_study

    design = design_for(problem, which, upstream, progress, verbose)
    return yield_study(problem, design, which, samples, progress)


def synthesise_cam(problem: Problem, which: str = "baseline", upstream: Outcome | None = None, *,
                   method: str = "transcription", nodes: int | None = None, point_bearing: bool = False,
                   waveform=None, waveform_tolerance: float | None = None, verbose: bool = False, where: str = "",
                   progress=iter) -> CamResult:
    """The cam stage: transcription and march for the ``which`` design, each
    judged by the forward simulator. ``waveform``: (alpha, flap) [rad], as
    cam.waveform.load_waveform reads it; ``waveform_tolerance`` [deg] overrides
    cam.waveform_tolerance_deg (the verdict: ``result.outcome.check_waveform``)."""
    from .cam.run import cam_spec, run_cam

    design = design_for(problem, which, upstream, progress, verbose)
    spec = cam_spec(problem, design, nodes, point_bearing, waveform, where)
    return CamResult(problem, which, method, run_cam(problem, design, spec, verbose, waveform_tolerance))


def with_settings(problem: Problem, **sections) -> Problem:
    """A copy of ``problem`` with some settings changed and validated again,
    e.g. with_settings(p, solver={"starts": 2}, cam={"nodes": 72})."""
    from .problem import parse_problem

    data = problem.model_dump(exclude_unset=True)
    for section, changes in sections.items():
        data[section] = {**data.get(section, {}), **changes} if isinstance(changes, dict) else changes
    return parse_problem(data, f"{problem.name} (with_settings)")


def plot_kinematics(k: Kinematics, title: str = ""):
    """The kinematics page of simulate's PDF as a matplotlib Figure."""
    from .report.kinematics import plot_kinematics_page

    class Keep(list):  # stands in for the PDF that the page is saved to
        savefig = list.append

    figures = Keep()
    plot_kinematics_page(figures, k, title or "kinematics")
    return figures[0]


def loads(problem: Problem, which: str = "baseline", roller: str = "circle", upstream: Outcome | None = None, *,
          frequency=None, voltage=None, sweep=None, cam_outcome=None, verbose=False, where="", progress=iter):
    """The loads stage (optdesign/loads/run.py): a LoadsResult, or a list of them over ``sweep`` [Hz]."""
    from .loads.run import loads as run_loads
    from .loads.run import sweep_frequency

    design = design_for(problem, which, upstream, progress, verbose)
    if sweep is not None:
        return sweep_frequency(problem, design, sweep, which, roller, progress, verbose, where)
    return run_loads(problem, design, which, roller, frequency, voltage, verbose, where, cam_outcome)


# --- run-all -----------------------------------------------------------------


@dataclass
class Run:
    """One problem's pass through RUN_ALL."""

    problem: Problem
    out: OutputDir  # the problem's folder, committed as one unit
    where: str = ""  # the problem file, for messages
    verbose: bool = False
    progress: Callable = no_progress  # desc -> (iterable -> iterable)
    results: dict = field(default_factory=dict)  # step name -> its result


@dataclass(frozen=True)
class Step:
    name: str
    run: Callable  # Run -> message line(s)


def optimize_step(run: Run) -> str:
    from .report.stages import write_optimize

    o = optimize(run.problem, run.progress(f"{run.problem.name}: starts"), run.verbose)
    run.results["optimize"] = o
    return write_optimize(run.out, o)


def cam_step(run: Run) -> str:
    from .report.stages import write_cam_result

    lines = []
    for which in run.problem.cam.designs:
        r = synthesise_cam(run.problem, which, run.results.get("optimize"), verbose=run.verbose, where=run.where)
        run.results[f"cam-{which}"] = r
        lines.append(write_cam_result(run.out.sub(f"cam-{which}"), r))
    return "\n".join(lines)


def loads_step(run: Run) -> str:
    """Loads at the problem's operating point: baseline and optimum, circle and cam."""
    from .report.stages import write_loads_result

    lines = []
    for which in ("baseline", "optimum"):
        for roller in ("circle", "cam"):
            cam = run.results.get(f"cam-{which}")
            r = loads(run.problem, which, roller, run.results.get("optimize"), verbose=run.verbose,
                      where=run.where, cam_outcome=cam.outcome if cam and roller == "cam" else None)
            lines.append(write_loads_result(run.out.sub(f"loads-{which}-{roller}"), r))
    return "\n".join(lines)


RUN_ALL = [
    Step("optimize", optimize_step),
    Step("cam", cam_step),
    Step("loads", loads_step),
]
RUN_ALL_KEEPS = ("sweep-*", "animation-*")  # what run-all leaves of a problem's old folder: other commands' units
OPTIMIZE_KEEPS = ("cam-*", "loads-*", "sweep-*", "animation-*")  # what optimize leaves (cam writes cam-*/ into its folder)
SIMULATE_FILES = ("kinematics.csv", "kinematics.pdf", "summary.json")  # simulate's share of RESULTS/<name>/
# What each command writes at the top of its folder (OutputDir's ``owns``: anything else there is refused).
OWNS = {
    "optimize": ("design.json", "report.pdf", "tradeoff.csv", "region_*.pdf", "figure5_replica.pdf",
                 "kinematics.csv", "kinematics.pdf", "summary.json", "baseline", "failure.json"),
    "sweep": ("sweep.csv", "fit.json", "sweep.pdf"),
    "cam": ("profile.csv", "profile.dxf", "profile.svg", "summary.json", "cam.pdf"),
    "loads": ("loads.csv", "summary.json", "loads.pdf", "sweep.csv", "sweep.pdf"),
    "yield": ("yield.json", "samples.csv", "yield.pdf"),
    "animate": ("mechanism.gif",),
}
OWNS["run-all"] = (*OWNS["optimize"], "cam-*", "loads-*")


def run_problem(path, results_root, verbose=False, progress=no_progress, steps=None) -> list[str]:
    """RUN_ALL on one problem file into RESULTS/<name>/; its message lines."""
    problem = load_problem(path)
    lines = []
    with OutputDir(Path(results_root) / problem.name, keep=keep_matching(*RUN_ALL_KEEPS),
                   owns=OWNS["run-all"]) as out:
        run = Run(problem, out, str(path), verbose, progress)
        for step in steps or RUN_ALL:
            try:
                lines.append(step.run(run))
            except SolveFailed as exc:
                if not out.failed:  # the old set stays, with what broke
                    out.fail_with("failure.json", {"problem": problem.name, "success": False,
                                                   "stage": step.name, "message": str(exc)})
                raise
    return lines


def run_all(folder, results_root, verbose=False, progress=no_progress, echo=print) -> list:
    """Every *.yaml in ``folder``, one after another: [(path, error or None)].
    A bad or failing problem does not stop the rest; an interrupt stops all."""
    files = sorted(Path(folder).glob("*.yaml"))
    if not files:
        raise UserError(f"{folder}: no *.yaml problem files")
    outcomes = []
    for path in files:
        try:
            for line in run_problem(path, results_root, verbose, progress):
                echo(line)
            outcomes.append((path, None))
        except (UserError, SolveFailed, GeometryError) as exc:
            outcomes.append((path, exc))
    return outcomes
