"""One study per problem: each derived result computed once, by one path, and kept.

``Study(problem)`` is what the stages, run-all and notebooks share::

    s = od.Study(problem)
    s.outcome               # the optimize stage (search, exact judge, robust design)
    s.design("robust")      # a design by name: baseline, optimum, robust
    s.cam("optimum")        # the cam stage, with its stroke verdict (SolveFailed when refused)
    s.loads("optimum", "cam")  # on that same cam: a cam the cam stage refuses is refused here
    s.yields("robust")      # the Monte Carlo yield with first-order shares
    s.codesign()            # the robust co-design, from the robust design's and the baseline's cams
    s.animation("baseline", "cam")  # mechanism.gif's frames

A result asked for twice is the one made the first time (the key is its
arguments). ``designs``: known designs by name (e.g. {"robust": d}) in place
of their searches, for tests and benchmarks that hold them already.
"""

import numbers
from dataclasses import dataclass, replace

import numpy as np

from .. import limits
from ..errors import SolveFailed, UserError
from ..model import JUDGE_POINTS, Design
from ..problem import Problem, design_of

DESIGNS = ("baseline", "optimum", "robust")


def _check_roller(roller: str) -> None:
    """Before any cam is made for it (loads.run.check_roller, which make_roller calls too)."""
    from ..loads.run import check_roller

    check_roller(roller)


def checked(problem, **sizes):
    """The API checks its arguments as the CLI does, by the same limits (issue 27 item 11):
    ``problem`` a Problem, each size (name=(value, Limit)) an integer within its limit, or None."""
    if not isinstance(problem, Problem):
        raise UserError(f"problem: expected a Problem (optdesign.load_problem(path)), got {type(problem).__name__}")
    revalidated(problem)
    for name, (value, limit) in sizes.items():
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise UserError(f"{name}: must be a number, got {value!r}")
        if isinstance(limit.lower, int) and not float(value).is_integer():
            raise UserError(f"{name}: must be an integer, got {value!r}")
        limit.check(value, name)
    return problem


def revalidated(problem: Problem) -> None:
    """UserError when ``problem`` breaks the schema: pydantic's model_copy(update=...) skips
    validation, so a Problem made so (wing.mass_mg = 1e-300) reached the stages unchecked."""
    from ..problem import parse_problem
    from ..problem.pitch import as_read

    parse_problem(as_read(problem).model_dump(exclude_unset=True, by_alias=True), f"{problem.name} (Python API)")


@dataclass
class CamResult:
    problem: Problem
    which: str  # "baseline", "optimum" or "robust"
    method: str  # whose profile is exported: "transcription" or "march"
    outcome: object  # cam.run.CamOutcome

    @property
    def title(self) -> str:
        return f"{self.problem.name} ({self.which})"


@dataclass
class AnimationResult:
    problem: Problem
    which: str
    roller: str
    frames: object  # cam.frames.MechanismFrames

    @property
    def title(self) -> str:
        return f"{self.problem.name} ({self.which})"


class Study:
    """The derived results of one problem, each made on first use and kept."""

    def __init__(self, problem: Problem, designs: dict | None = None):
        self.problem = checked(problem)
        self._known = dict(designs or {})
        unknown = set(self._known) - set(DESIGNS)
        if unknown:
            raise UserError(f"designs: unknown design {', '.join(sorted(unknown))}; use some of {', '.join(DESIGNS)}")
        self._kept: dict = {}

    def _keep(self, key, make):
        if key not in self._kept:
            self._kept[key] = make()
        return self._kept[key]

    # --- designs ---------------------------------------------------------------

    @property
    def outcome(self):
        """The optimize stage's Outcome (design.optimize.optimize), on the search this study made."""
        from ..design.choices import has_choices
        from ..design.optimize import optimize

        def make():  # a search this study made already is not made again (the choices' table: once per process)
            if "search" in self._kept and not has_choices(self.problem):
                return optimize(self.problem, self._kept["search"])
            return optimize(self.problem)

        return self._keep("outcome", make)

    def figures(self):
        """What the optimize stage's report.pdf draws beyond the Outcome (design.figures.DesignFigures):
        the region grids, the backed-off margins, Figure 5's region and the parts page's Monte Carlos."""
        from ..design.figures import design_figures

        return self._keep("figures", lambda: design_figures(self.outcome))

    def _search(self):
        """(SolveResult) the design search of the chosen problem, the outcome's when it is made."""
        from ..design.choices import has_choices
        from ..design.optimize import choose, design_search

        if "outcome" in self._kept:
            return self._kept["outcome"].result
        problem = self.chosen("optimum")  # SolveFailed when every choice is ruled out
        if has_choices(self.problem):
            return choose(self.problem).best.result
        return self._keep("search", lambda: design_search(problem))

    def chosen(self, which: str) -> Problem:
        """The problem a design other than the baseline belongs to: with discrete
        choices in the bounds (lists, catalogues), the best choice's, so the
        robust search, the cam, the loads and the co-design run on the chosen entry."""
        from ..design.choices import has_choices
        from ..design.optimize import choose

        if which == "baseline" or not has_choices(self.problem):
            return self.problem
        if "outcome" in self._kept:
            return self._kept["outcome"].problem
        best = choose(self.problem).best  # one enumeration per process
        if best.problem is None:
            raise SolveFailed(f"{self.problem.name}: no optimum: every choice of the bounds is ruled out; "
                              f"{best.choice.label} by {best.misfit[0]} by {best.misfit[1]:.4g} {best.misfit[2]}")
        return best.problem

    def design(self, which: str) -> Design:
        """The baseline, the nominal optimum or the robust design; a search that fails raises SolveFailed."""
        if which not in DESIGNS:
            raise UserError(f"--design {which!r}: use baseline, optimum or robust")
        if which in self._known:
            return self._known[which]
        if which == "baseline":
            return design_of(self.problem)
        return self._keep(("design", which), lambda: self._searched(which))

    def _searched(self, which: str) -> Design:
        from ..design.robust import robust_search

        problem = self.chosen(which)
        if "outcome" in self._kept and self._kept["outcome"].result.success and which == "robust":
            found = self._kept["outcome"].robust.search
        else:
            result = self._search() if "optimum" not in self._known else None
            if result is not None and not result.success:
                raise SolveFailed(f"{problem.name}: no optimum: {result.message}")
            if which == "optimum":
                return result.design
            nominal = self._known.get("optimum") or result.design
            found = robust_search(problem, nominal)
        if not found.success:
            raise SolveFailed(f"{problem.name}: no robust design: {found.message}")
        return found.point.design

    # --- the derived results -------------------------------------------------------

    def yields(self, which: str = "optimum", samples: int | None = None):
        """The yield stage: Monte Carlo of the ``which`` design under the problem's
        tolerances, with first-order variance shares (design.yield_.YieldStudy)."""
        from ..design.yield_ import yield_study
        checked(self.problem, samples=(samples, limits.YIELD_SAMPLES))
        return self._keep(("yield", which, samples),
                          lambda: yield_study(self.chosen(which), self.design(which), which, samples))

    def cam(self, which: str = "baseline", *, method: str = "transcription", nodes: int | None = None,
            point_bearing: bool = False, waveform=None, waveform_tolerance: float | None = None) -> CamResult:
        """The cam stage: transcription and march for the ``which`` design, each
        judged by the forward simulator, with its stroke verdict (SolveFailed, exit 3,
        when the judged stroke misses). ``waveform``: (alpha, flap) [rad], as
        cam.waveform.load_waveform reads it; ``waveform_tolerance`` [deg] overrides
        cam.waveform_tolerance_deg (the verdict: ``result.outcome.check_waveform``)."""
        from ..cam.run import with_march

        checked(self.problem, nodes=(nodes, limits.CAM_NODES))
        key = (which, nodes, point_bearing, waveform)  # the tolerance is the verdict's, not the cam's
        outcome = self._keep(("cam", *self._cam_key(*key)),
                             lambda: with_march(self.chosen(which), self._transcribed(*key)))
        return CamResult(self.chosen(which), which, method, _against(outcome, waveform_tolerance))

    @staticmethod
    def _cam_key(which, nodes, point_bearing, waveform) -> tuple:
        wave = None if waveform is None else tuple(np.asarray(w, float).tobytes() for w in waveform)
        return which, nodes, point_bearing, wave

    def _transcribed(self, which: str, nodes=None, point_bearing=False, waveform=None):
        """The cam stage's transcription of ``which``, judged and past its stroke verdict (cam.run.Transcribed):
        the cam of loads, animate and the co-design, and of the cam stage, which adds its march.
        A prescribed waveform's tracking is against cam.waveform_tolerance_deg (Study.cam re-judges it)."""
        from ..cam.run import cam_spec, transcribe
        from ..design.constraints import judged_loaded
        from ..design.loaded import cam_in_band

        def make():
            problem, design = self.chosen(which), self.design(which)
            spec = cam_spec(problem, design, nodes, point_bearing, waveform)
            if judged_loaded(problem) and waveform is None:  # the cam's loaded stroke held in the band
                return cam_in_band(problem, design, spec)
            return transcribe(problem, design, spec)

        return self._keep(("transcribed", *self._cam_key(which, nodes, point_bearing, waveform)), make)

    def made_cam(self, which: str) -> tuple[Design, object]:
        """(design with its cam's best L, profile) of the cam stage's cam of ``which``."""
        t = self._transcribed(which)
        return t.design.with_(L=t.transcription.L), t.solution.profile

    def loads(self, which: str = "baseline", roller: str = "circle", *, frequency=None, voltage=None, sweep=None):
        """The loads stage (optdesign/loads/run.py) on the circle or on the cam
        stage's cam of the design: a LoadsResult, or a list of them over ``sweep`` [Hz]."""
        from ..loads.run import loads as run_loads
        from ..loads.run import make_roller, sweep_frequency
        checked(self.problem, frequency=(frequency, limits.LOADS_FREQUENCY), voltage=(voltage, limits.LOADS_VOLTAGE))
        if sweep is not None:  # as --sweep-frequency A:B:N's N (an empty list returned [], an int a TypeError)
            if isinstance(sweep, (str, bytes)) or not hasattr(sweep, "__len__"):
                raise UserError(f"sweep: a list of frequencies [Hz], got {sweep!r}")
            checked(self.problem, **{"number of sweep frequencies": (len(sweep), limits.SWEEP_COUNT)})
        _check_roller(roller)

        def make():
            problem, design = self.chosen(which), self.design(which)
            rol = make_roller(design, roller, self._transcribed(which) if roller == "cam" else None)
            if sweep is not None:
                return sweep_frequency(problem, rol, sweep, which)
            return run_loads(problem, rol, which, frequency, voltage)

        return self._keep(("loads", which, roller, frequency, voltage, None if sweep is None else tuple(sweep)), make)

    def codesign(self, samples: int | None = None, article: bool = True):
        """The co-design stage (issue 13): optdesign.codesign.codesign from the
        cam stage's cams of the robust design (the sequential route) and of the
        baseline (the article's route), a CodesignResult."""
        from ..codesign import codesign as run_codesign
        from ..model import simulate

        checked(self.problem, samples=(samples, limits.CODESIGN_SAMPLES))  # before its cam is made

        def make():
            problem = self.chosen("robust")  # the article's route keeps the baseline's design
            if article:  # the article's route starts from the problem's design: refused as every command refuses it
                simulate(design_of(problem), JUDGE_POINTS)
            return run_codesign(problem, self.made_cam, samples=samples, article=article)

        return self._keep(("codesign", samples, article), make)

    def animation(self, which: str = "baseline", roller: str = "circle") -> AnimationResult:
        """The animate stage: the frames of mechanism.gif, on circles or on the cam stage's cam."""
        from ..cam.frames import mechanism_frames

        def make():
            problem = self.chosen(which)
            line = problem.string.diameter
            if roller == "circle":
                return mechanism_frames(self.design(which), problem.wing.length, string_diameter=line)
            t = self._transcribed(which)
            return mechanism_frames(t.design, problem.wing.length, t.solution.profile, string_diameter=line)

        _check_roller(roller)
        return AnimationResult(self.chosen(which), which, roller, self._keep(("animation", which, roller), make))


def _against(outcome, tolerance_deg):
    """``outcome`` with its waveform's tracking judged against ``tolerance_deg``
    (None: cam.waveform_tolerance_deg, as transcribed); the peak and RMS are the cam's, unchanged."""
    if tolerance_deg is None or outcome.tracking is None:
        return outcome
    return replace(outcome, tracking=replace(outcome.tracking, tolerance_deg=float(tolerance_deg)))
