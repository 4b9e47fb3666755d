"""The pipeline's stages as library functions, for the command line and
notebooks alike.

A stage takes a Problem (and a design or an upstream result) and returns a
result object; it writes nothing. The writers in optdesign/report/stages.py
write a result into an OutputDir and return the one line the CLI prints.
Logs and progress bars follow ``optdesign.options`` (set once, by the CLI or
a notebook's ``with using(Options(verbose=True)):``), not arguments.
"""

import math
import numbers
from dataclasses import dataclass

from .. import limits
from ..design.optimize import Outcome
from ..design.optimize import design_search as design_search  # the design search and optimize stages, as they are
from ..design.optimize import optimize as optimize
from ..errors import SolveFailed, UserError
from ..model import JUDGE_POINTS, Design, Kinematics
from ..model.kinematics import DEFAULT_SIMULATE_POINTS
from ..model.sweep import DEFAULT_SWEEP_POINTS
from ..problem import Problem, design_of


def checked(problem, **sizes):
    """The API checks its arguments as the CLI does, by the same limits (issue 27 item 11):
    ``problem`` a Problem, each size (name=(value, Limit)) an integer within its limit, or None."""
    if not isinstance(problem, Problem):
        raise UserError(f"problem: expected a Problem (optdesign.load_problem(path)), got {type(problem).__name__}")
    for name, (value, limit) in sizes.items():
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise UserError(f"{name}: must be a number, got {value!r}")
        if isinstance(limit.lower, int) and not float(value).is_integer():
            raise UserError(f"{name}: must be an integer, got {value!r}")
        limit.check(value, name)
    return problem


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


@dataclass
class CamResult:
    problem: Problem
    which: str  # "baseline" or "optimum"
    method: str  # whose profile is exported: "transcription" or "march"
    outcome: object  # cam.run.CamOutcome

    @property
    def title(self) -> str:
        return f"{self.problem.name} ({self.which})"


def chosen(problem: Problem, which: str, upstream: Outcome | None = None) -> Problem:
    """The problem a design other than the baseline belongs to: with discrete
    choices in the bounds (lists, catalogues), the best choice's (upstream's
    when given), so the robust search, the cam, the loads and the co-design
    run on the chosen entry."""
    from ..design.choices import has_choices
    from ..design.optimize import choose

    if which == "baseline" or not has_choices(problem):
        return problem
    if upstream is not None:
        return upstream.problem
    best = choose(problem).best  # one enumeration per process
    if best.problem is None:
        raise SolveFailed(f"{problem.name}: no optimum: every choice of the bounds is ruled out; "
                          f"{best.choice.label} by {best.misfit[0]} by {best.misfit[1]:.4g} {best.misfit[2]}")
    return best.problem


def design_for(problem: Problem, which: str, upstream: Outcome | None = None) -> Design:
    """The baseline, the nominal optimum, or the robust design (from
    ``upstream`` when given); a search that fails raises SolveFailed."""
    from ..design.robust import robust_search

    problem = chosen(problem, which, upstream)
    if which == "baseline":
        return design_of(problem)
    if which not in ("optimum", "robust"):
        raise UserError(f"--design {which!r}: use baseline, optimum or robust")
    result = upstream.result if upstream is not None else design_search(problem)
    if not result.success:
        raise SolveFailed(f"{problem.name}: no optimum: {result.message}")
    if which == "optimum":
        return result.design
    found = upstream.robust.search if upstream is not None else robust_search(problem, result.design)
    if not found.success:
        raise SolveFailed(f"{problem.name}: no robust design: {found.message}")
    return found.point.design


def yield_of(problem: Problem, which: str = "optimum", samples: int | None = None, upstream: Outcome | None = None):
    """The yield stage: Monte Carlo of the ``which`` design under the
    problem's tolerances, with first-order variance shares (design.yield_.YieldStudy)."""
    from ..design.yield_ import yield_study

    checked(problem, samples=(samples, limits.YIELD_SAMPLES))
    problem = chosen(problem, which, upstream)
    design = design_for(problem, which, upstream)
    return yield_study(problem, design, which, samples)


def synthesise_cam(problem: Problem, which: str = "baseline", upstream: Outcome | None = None, *,
                   method: str = "transcription", nodes: int | None = None, point_bearing: bool = False,
                   waveform=None, waveform_tolerance: float | None = None) -> CamResult:
    """The cam stage: transcription and march for the ``which`` design, each
    judged by the forward simulator. ``waveform``: (alpha, flap) [rad], as
    cam.waveform.load_waveform reads it; ``waveform_tolerance`` [deg] overrides
    cam.waveform_tolerance_deg (the verdict: ``result.outcome.check_waveform``)."""
    from ..cam.run import cam_spec, run_cam

    checked(problem, nodes=(nodes, limits.CAM_NODES))
    problem = chosen(problem, which, upstream)
    design = design_for(problem, which, upstream)
    spec = cam_spec(problem, design, nodes, point_bearing, waveform)
    return CamResult(problem, which, method, run_cam(problem, design, spec, waveform_tolerance))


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


def loads(problem: Problem, which: str = "baseline", roller: str = "circle", upstream: Outcome | None = None, *,
          frequency=None, voltage=None, sweep=None, cam_outcome=None):
    """The loads stage (optdesign/loads/run.py): a LoadsResult, or a list of them over ``sweep`` [Hz]."""
    from ..loads.run import loads as run_loads
    from ..loads.run import sweep_frequency

    checked(problem, frequency=(frequency, limits.LOADS_FREQUENCY), voltage=(voltage, limits.LOADS_VOLTAGE))
    problem = chosen(problem, which, upstream)
    design = design_for(problem, which, upstream)
    if sweep is not None:
        return sweep_frequency(problem, design, sweep, which, roller)
    return run_loads(problem, design, which, roller, frequency, voltage, cam_outcome=cam_outcome)


@dataclass
class AnimationResult:
    problem: Problem
    which: str
    roller: str
    frames: object  # report.animate.MechanismFrames

    @property
    def title(self) -> str:
        return f"{self.problem.name} ({self.which})"


def animate(problem: Problem, which: str = "baseline", roller: str = "circle",
            upstream: Outcome | None = None) -> AnimationResult:
    """The animate stage: the frames of mechanism.gif (the writer is report.stages.write_animation_result)."""
    from ..report.animate import animation_frames

    checked(problem)
    problem = chosen(problem, which, upstream)
    design = design_for(problem, which, upstream)
    return AnimationResult(problem, which, roller, animation_frames(problem, design, roller))


def codesign(problem: Problem, robust_design: Design | None = None, samples: int | None = None,
             article: bool | tuple = True, sequential: tuple | None = None, upstream: Outcome | None = None):
    """The co-design stage (issue 13): optdesign.codesign.codesign, a
    CodesignResult (the writer is report.stages.write_codesign_result).
    ``upstream``: an optimize Outcome whose robust design starts the
    sequential route (instead of searching it again); ``sequential``, and
    ``article`` in place of True: (design with its cam's best L, profile) when
    that cam is already made (run-all's cam step), so no cam is made twice."""
    from ..codesign import codesign as run_codesign

    checked(problem, samples=(samples, limits.CODESIGN_SAMPLES))  # before its cam is made
    problem = chosen(problem, "robust", upstream)  # the article's route keeps the baseline's design
    if article is True:  # the article's route starts from the problem's design: refused as every command refuses it
        simulate(problem, points=JUDGE_POINTS)
    if robust_design is None and sequential is None and upstream is not None:
        robust_design = design_for(problem, "robust", upstream)
    return run_codesign(problem, robust_design=robust_design, samples=samples, article=article,
                        sequential=sequential)


def made_cam(cam: "CamResult | None") -> tuple | None:
    """(design with its cam's best L, profile) of a cam stage's result, as codesign takes it."""
    if cam is None:
        return None
    o = cam.outcome
    return o.design.with_(L=o.transcription.L), o.solution.profile
