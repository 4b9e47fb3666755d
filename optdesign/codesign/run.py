"""The co-design stage: the sequential route (robust geometry, then its cam),
the one robust NLP warm-started from it, and the article's route, each judged
by the cam Monte Carlo (forward simulator, independent parts)."""

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from .. import precision
from ..cam.run import axle_min, least_axis_distance
from ..cam.simulate import max_wrap_of, simulate_cam
from ..design.constraints import judged_loaded, kinematic_twin
from ..design.loaded import band_miss, loaded_record
from ..design.yield_ import CamYield, cam_monte_carlo
from ..errors import SolveFailed, UserError
from ..geometry.support import FourierSupport
from ..loads.rollers import CamRoller
from ..model import Design
from ..problem.schema import Problem
from . import nlp as codesign_nlp


@dataclass
class Route:
    """One way to a built mechanism: a geometry, its cam, and the judge's verdict."""

    name: str
    design: Design  # L: the cam's best assembly
    profile: FourierSupport
    nominal_um: float  # forward simulator, nominal build
    stroke_deg: float
    mc: CamYield
    wound: dict = field(default_factory=dict)  # the nominal build's wrap and axle clearance (forward simulator)
    nominal: object = None  # the nominal build's CamKinematics (720 crank angles): what the writer draws its pose from

    def record(self) -> dict:
        lo, hi = self.mc.interval
        s = self.mc.summary()
        return {"design": self.design.as_dict(), "stroke_deg": self.stroke_deg,
                "support_function": {"a": list(map(float, self.profile.a)), "b": list(map(float, self.profile.b))},
                "yield": {**s, "yield": self.mc.value, "interval_95": [lo, hi]},
                "stuck_slack_um": self.mc.stuck_slack_um(self.nominal_um), **self.wound,
                "precision_sweep": self.mc.precision_sweep()}

    def p95(self) -> float:
        return self.mc.stuck_slack_um(self.nominal_um)["p95"]


@dataclass
class CodesignResult:
    problem: Problem
    codesign: Route
    sequential: Route
    article: Route | None
    nlp: dict  # success, exit_status, iterations, time_s, objective, first-order figures
    fell_back: bool  # the NLP's design lost to the sequential one in the Monte Carlo: the sequential is kept
    two_bodies: bool = False  # left and right nominal profiles differ (not used: twins)
    timings: dict = field(default_factory=dict)
    article_failed: str | None = None  # why there is no article route (its cam could not be made or judged)
    loaded: list | None = None  # stroke.judged: loaded: the co-design cam's judged loaded stroke at each point


# The assembly precisions P [deg] at which every route's builds are judged again (the same builds):
# from perfect re-phasing to a rough hand (issue 26). They cost one peak per build each, no Newton solve.
PRECISION_SWEEP = (0.0, 0.25, 0.5, 1.0, 2.0)


def _judged_route(problem, name, design, profile, samples) -> Route:
    k = simulate_cam(profile, design, 720)
    mc = cam_monte_carlo(problem, profile, design, samples, precisions=PRECISION_SWEEP)
    return Route(name, design, profile, 1e3 * k.stuck_slack_peak, float(np.degrees(k.stroke_left)), mc,
                 wound(problem, profile, k), k)


def wound(problem: Problem, profile: FourierSupport, k) -> dict:
    """The judge's wrap and axle figures of a nominal build (its 720-angle
    simulation): each strand's largest wrap from its anchor [turns], and the
    profile's least distance from the axis [mm] against what it must clear."""
    th, pe, pc = k.taut_left
    return {"max_wrap_turns": max_wrap_of(k.taut_left) / (2 * np.pi),
            "min_wrap_turns": float(np.min(np.minimum(th - pe, th - pc)) / (2 * np.pi)),
            "least_axis_distance_mm": least_axis_distance(profile),
            "axle_min_mm": axle_min(problem)}


# The co-design NLP converges in 110-600 iterations on ye2023 and
# nano-hummingbird; on sjtu2022, which starts infeasible (its stroke's back-off
# is wider than its band), it had not converged at 1 500 (60-80 s) before the
# stage kept the sequential route.
NLP_MAX_ITER = 800


def better(a: Route, b: Route) -> bool:
    """a is at least as good as b as the Monte Carlo judges: a yield not
    lower (within one build) and a p95 stuck/slack not larger (beyond precision.TIE)."""
    return a.mc.value >= b.mc.value - 0.5 / a.mc.samples and not precision.beats(b.p95(), a.p95())


def codesign(problem: Problem, cam: Callable[[str], tuple], samples: int | None = None,
             article: bool = True) -> CodesignResult:
    """The robust co-design of geometry and cam (issue 13 item 5). ``cam(which)``:
    (design with its cam's best L, profile) of the cam stage's cam of the
    robust design (the sequential route, "robust") and of the baseline (the
    article's route, "baseline", when ``article``); a Study's ``made_cam``."""
    refuse_unmodelled(problem)
    t0 = time.perf_counter()
    flight = problem if judged_loaded(problem) else None
    if flight is not None:  # the Monte Carlo judges the kinematic twin; the NLP holds the loaded band if robust.loaded_band says
        problem = kinematic_twin(problem)
    n = samples or problem.robust.samples
    # the sequential route is the cam stage's own cam (at cam.nodes): the reference the co-design is judged against
    seq_design, seq_profile = cam("robust")
    t1 = time.perf_counter()
    sequential = _judged_route(problem, "sequential", seq_design, seq_profile, n)
    t2 = time.perf_counter()

    held = flight if flight is not None and flight.robust.loaded_band == "held" else None
    nl, sol, prof = _solve_nlp(problem, seq_design, seq_profile, loaded=held)
    t3 = time.perf_counter()
    info = {"success": sol.success, "exit_status": sol.exit_status, "iterations": sol.iterations,
            "time_s": sol.time_s, "nodes": nl.N, "harmonics": nl.K, "objective": problem.robust.objective}
    if nl.loaded:  # the NLP's own figures (40 nodes); what is reported is the judge's (``loaded``)
        info["loaded_stroke_nlp_deg"] = {pt["name"]: float(sol.value(pt["stroke"])) for pt in nl.loaded}
    if not sol.success:
        info["what_broke"] = sol.what_broke().removeprefix("; worst: ")
    route, fell_back, loaded = sequential, True, None
    if sol.success:
        g = {k: float(sol.value(v)) for k, v in nl.geometry.items()}
        info.update(nominal_peak_nlp_um=float(sol.value(nl.z)), sigma_peak_um=float(sol.value(nl.sigma_peak)),
                    stroke_deg_nlp=float(np.degrees(sol.value(nl.stroke))),
                    sigma_stroke_deg=float(np.degrees(sol.value(nl.sigma_stroke))))
        try:
            design = Design(**g)
            # judged at the NLP's own string length: it chose L with the profile (and the stroke with both)
            cand = _judged_route(problem, "codesign", design, prof, n)
            if better(cand, sequential):
                record = None if flight is None else _loaded_of(flight, cand)
                if _in_band(flight, record, info):
                    route, fell_back, loaded = cand, False, record
        except ValueError as exc:  # the forward simulator cannot run it: keep the sequential route
            info["judge_failed"] = str(exc)
    if fell_back:
        route = replace(sequential, name="codesign")
    t4 = time.perf_counter()
    art, art_failed = None, None
    if article:
        try:
            ad, ap = cam("baseline")
            art = _judged_route(problem, "article", ad, ap, n)
        except (SolveFailed, ValueError) as exc:  # the other routes stand; the record says why this one is missing
            art_failed = str(exc)
    t5 = time.perf_counter()
    timings = {"robust_cam_s": t1 - t0, "sequential_s": t2 - t1, "nlp_s": t3 - t2, "judge_s": t4 - t3,
               "article_s": t5 - t4, "total_s": t5 - t0}
    if flight is not None and loaded is None:  # a kept co-design's record is the one _in_band judged
        loaded = _loaded_of(flight, route)
    return CodesignResult(problem, route, sequential, art, info, fell_back, two_bodies=False, timings=timings,
                          article_failed=art_failed, loaded=loaded)


def _loaded_of(flight, route: Route) -> list:
    """The loads stage's loaded record of a route's cam at every point."""
    return loaded_record(flight, route.design, CamRoller(route.profile, route.design, route.design.L))


def _in_band(flight, record, info: dict) -> bool:
    """Under stroke.judged: loaded, a route is kept only if the loads stage puts
    its cam's loaded stroke (``record``, _loaded_of) in the band at every point
    (info says by how much it missed)."""
    if flight is None:
        return True
    worst, miss = band_miss(flight, record)
    if miss > 0:
        info["loaded_band_missed"] = {"point": worst["point"], "by_deg": miss}
    return miss <= 0


def refuse_unmodelled(problem: Problem) -> None:
    """The co-design NLP's first-order p95 holds each build's best phase
    (within +-precision_deg) and no form error: what it does not model is one
    line, not a figure that silently ignores it (issue 27, defect 16)."""
    tol = problem.tolerances
    if tol.assembly.phase == "fixed":
        raise UserError("tolerances.assembly.phase: fixed is not modelled by the co-design NLP (it re-phases "
                        "each build); use phase: adjusted with precision_deg")
    if tol.cam_form > 0:
        raise UserError(f"tolerances.cam_form: {tol.cam_form:g} mm is not modelled by the co-design NLP "
                        "(its p95 holds no form error); set 0 for codesign")


def _solve_nlp(problem: Problem, warm: Design, profile: FourierSupport, samples=None, loaded=None):
    """The co-design NLP from the sequential route: (nlp, solution, its profile).
    The profile's shape is held on the coarse grid; an answer whose shape
    fails the fine check is solved again on the cam transcription's grid.
    ``loaded``: the problem judged loaded, whose band the NLP holds (build)."""
    nl = codesign_nlp.build(problem, warm, profile, samples=samples, loaded=loaded)
    # expanded (SX) graph: 2.4x faster iterations at 72 nodes; adaptive barrier: 143 instead of 569 iterations on ye2023
    sol = nl.opti.run(max_iter=min(problem.solver.max_iter * 5, NLP_MAX_ITER), tol=1e-5,
                      expand=True, mu_strategy="adaptive")
    cv = np.asarray(sol.value(nl.c), float).ravel()
    prof = FourierSupport(cv[: nl.K + 1], np.concatenate([[0.0], cv[nl.K + 1 :]]))
    if samples is None and sol.success:
        g = Design(**{k: float(sol.value(v)) for k, v in nl.geometry.items()})
        if not codesign_nlp.profile_holds(problem, prof, g):
            return _solve_nlp(problem, warm, profile, codesign_nlp.FINE_SAMPLES, loaded)
    return nl, sol, prof
