"""The pipeline's stages as library functions, for the command line and
notebooks alike.

A stage takes a Problem and returns a result object; it writes nothing. The
stages that need a derived result (an optimum, a cam) are one-shot wrappers
over a ``Study`` (pipeline/study.py), which makes each result once and keeps
it: to reuse results across stages, use one Study. The writers in optdesign/report/stages.py
write a result into an OutputDir and return the one line the CLI prints.
Logs and progress bars follow ``optdesign.options`` (set once, by the CLI or
a notebook's ``with using(Options(verbose=True)):``), not arguments.
"""

import math
import numbers

from .. import limits
from ..design import optimize as _design
from ..errors import UserError
from ..model import Design, Kinematics
from ..model.kinematics import DEFAULT_SIMULATE_POINTS
from ..model.sweep import DEFAULT_SWEEP_POINTS
from ..problem import Problem, design_of
from .study import AnimationResult, CamResult, Study, checked


def design_search(problem: Problem):
    """The design search (design.optimize.design_search): a SolveResult."""
    return _design.design_search(checked(problem))


def optimize(problem: Problem, result=None):
    """The design stage (design.optimize.optimize): the search, judged; an Outcome."""
    return _design.optimize(checked(problem), result)


def simulate(problem: Problem, design: Design | None = None, points: int = DEFAULT_SIMULATE_POINTS) -> Kinematics:
    """Kinematics of ``design`` (default: the problem's baseline)."""
    from ..model import simulate as simulate_design

    checked(problem, points=(points, limits.SIMULATE_POINTS))
    return simulate_design(design or design_of(problem), points)


def sweep(problem: Problem, param: str, values, points: int = DEFAULT_SWEEP_POINTS, design=None):
    """Simulate the design (default: the baseline) over values of one parameter
    (part radii as the file's, run and written at pitch: problem.pitch)."""
    from ..model.sweep import sweep as sweep_design
    from ..problem.pitch import pitch_radius

    values = list(values)  # as the CLI's START:STOP:COUNT: 2 to 1000 finite numbers
    checked(problem, points=(points, limits.SWEEP_POINTS), **{"number of values": (len(values), limits.SWEEP_COUNT)})
    for v in values:
        if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v):
            raise UserError(f"values: {v!r} is not a finite number")
    return sweep_design(design or design_of(problem), param, [pitch_radius(param, v, problem) for v in values], points)


def yield_of(problem: Problem, which: str = "optimum", samples: int | None = None):
    """The yield stage (Study.yields): Monte Carlo of the ``which`` design under the
    problem's tolerances, with first-order variance shares (design.yield_.YieldStudy)."""
    return Study(problem).yields(which, samples)


def synthesise_cam(problem: Problem, which: str = "baseline", *, method: str = "transcription",
                   nodes: int | None = None, point_bearing: bool = False, waveform=None,
                   waveform_tolerance: float | None = None) -> CamResult:
    """The cam stage (Study.cam): transcription and march for the ``which``
    design, each judged by the forward simulator, with the stroke verdict."""
    return Study(problem).cam(which, method=method, nodes=nodes, point_bearing=point_bearing, waveform=waveform,
                              waveform_tolerance=waveform_tolerance)


def with_settings(problem: Problem, **sections) -> Problem:
    """A copy of ``problem`` with some settings changed and validated again,
    e.g. with_settings(p, solver={"starts": 2}, cam={"nodes": 72})."""
    from ..problem import parse_problem
    from ..problem.pitch import as_read

    checked(problem)
    data = as_read(problem).model_dump(exclude_unset=True, by_alias=True)  # as a file says it: tolerances.yield
    for section, changes in sections.items():
        if isinstance(changes, dict):  # a field by its name or its alias, once (target_yield or yield)
            fields = getattr(type(problem).model_fields.get(section), "annotation", None)
            alias = {n: f.alias for n, f in getattr(fields, "model_fields", {}).items() if f.alias}
            changes = {alias.get(k, k): v for k, v in changes.items()}
        data[section] = {**data.get(section, {}), **changes} if isinstance(changes, dict) else changes
    return parse_problem(data, f"{problem.name} (with_settings)")


def plot_kinematics(k: Kinematics, title: str = ""):
    """The kinematics page of simulate's PDF as a matplotlib Figure."""
    from ..report.kinematics import plot_kinematics_page

    class Keep(list):  # stands in for the PDF that the page is saved to
        savefig = list.append

    figures = Keep()
    plot_kinematics_page(figures, k, title or "kinematics")
    return figures[0]


def loads(problem: Problem, which: str = "baseline", roller: str = "circle", *, frequency=None, voltage=None,
          sweep=None):
    """The loads stage (Study.loads): a LoadsResult, or a list of them over ``sweep`` [Hz]."""
    return Study(problem).loads(which, roller, frequency=frequency, voltage=voltage, sweep=sweep)


def animate(problem: Problem, which: str = "baseline", roller: str = "circle") -> AnimationResult:
    """The animate stage (Study.animation): the frames of mechanism.gif
    (the writer is report.stages.write_animation_result)."""
    return Study(problem).animation(which, roller)


def codesign(problem: Problem, samples: int | None = None):
    """The co-design stage (Study.codesign, issue 13): a CodesignResult (the
    writer is report.stages.write_codesign_result)."""
    return Study(problem).codesign(samples)
