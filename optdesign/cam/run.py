"""The cam stage end to end: circle, march and transcription, all judged by
the forward simulator (never by the residuals of the problem that made them)."""

from dataclasses import dataclass

import numpy as np

from ..errors import SolveFailed, UserError
from ..geometry.support import FourierSupport
from ..limits import CAM_NODES, check_cam_memory
from ..model import JUDGE_POINTS, Design, simulate
from ..model.kinematics import crank_grid
from ..problem.schema import Problem
from ..solvers import what_broke
from .march import march_profile
from .simulate import CamKinematics, simulate_cam
from .smoothing import fit_support_convex, polar_to_xy, smooth_convex
from .transcription import CamSolution, CamSpec, synthesise
from .waveform import Tracking, at_nodes, tracking

MARCH_HARMONICS = 24  # the march's profile has a corner: more harmonics than the transcription's
CLEARANCE = 0.1  # mm between the cam's envelope and the bearing's closest approach


def cam_spec(problem: Problem, design: Design, nodes=None, point_bearing=False, waveform=None) -> CamSpec:
    """The transcription's settings; an envelope that cannot hold a profile is
    one UserError line naming the field (the CLI puts the problem file before it)."""
    c = problem.cam
    r3 = 0.0 if point_bearing else design.r3
    reach = design.d - design.r0 - r3 - CLEARANCE
    rmin = c.min_radius if c.min_radius is not None else 0.5 * design.r1
    rmax = c.max_radius if c.max_radius is not None else min(1.5 * design.r1, reach)
    roc = problem.manufacturing.min_radius_of_curvature
    if rmax > reach:
        raise UserError(f"cam.max_radius: {rmax:g} mm reaches the bearing (d - r0 - r3 - {CLEARANCE:g} = {reach:.4g} mm)")
    if rmax <= rmin:
        raise UserError(f"cam.max_radius: envelope too small for any profile: max_radius {rmax:g} <= min_radius {rmin:g} mm")
    if rmax < roc and c.max_radius is None:  # named by the field the file sets (issue 27 item 17)
        raise UserError(f"manufacturing.min_radius_of_curvature: {roc:g} mm is more than the cam's envelope "
                        f"(cam.max_radius, by default min(1.5 r1, d - r0 - r3 - {CLEARANCE:g}) = {rmax:g} mm): "
                        "no profile fits")
    if rmax < roc:
        raise UserError("cam.max_radius: envelope too small for any profile: "
                        f"{rmax:g} mm < the minimum radius of curvature {roc:g} mm")
    if not rmin <= design.r1 <= rmax:  # the file's own envelope against its roller first: the nearer cause
        raise UserError(f"cam: envelope [{rmin:g}, {rmax:g}] mm does not hold "
                        f"the roller (r1 = {design.r1:g} mm), the cam's warm start")
    check_axle_room(problem, rmax)
    if waveform is None:
        check_axle_stroke(problem, design.with_(r3=r3), np.radians(c.stroke_tolerance_deg))
    N = nodes or c.nodes
    CAM_NODES.check(N, "--nodes" if nodes else "cam.nodes")
    check_cam_memory(N, c.harmonics, "--nodes" if nodes else "cam.nodes")
    wave = None if waveform is None else at_nodes(*waveform, crank_grid(N))
    return CamSpec(nodes=N, harmonics=c.harmonics, min_radius_of_curvature=roc, min_radius=rmin,
                   max_radius=rmax, stroke_tolerance=np.radians(c.stroke_tolerance_deg),
                   smoothing=c.smoothing, roundness=c.roundness, point_bearing=point_bearing,
                   waveform=wave, axle_min=axle_min(problem), max_wrap=2 * np.pi * c.max_wrap_turns)


def axle_min(problem: Problem) -> float:
    """The (pitch) profile's least distance from its axis [mm]: the axle's radius
    (loads.losses.axle_radius) plus cam.axle_wall plus half the line (the part
    lies t/2 inside the pitch curve), and at least manufacturing.r1_min (which
    problem.pitch already moved out by t/2)."""
    wall = problem.loads.losses.axle_radius + problem.cam.axle_wall + 0.5 * problem.string.diameter
    return max(wall, problem.manufacturing.r1_min)


def _axle_field(problem: Problem, room: float) -> str:
    """The field (and its value) that puts axle_min beyond ``room`` [mm]."""
    lo = problem.loads.losses
    wall = lo.axle_radius + problem.cam.axle_wall + 0.5 * problem.string.diameter
    if wall < problem.manufacturing.r1_min:
        return f"manufacturing.r1_min: {problem.manufacturing.r1_min:g} mm"
    if lo.axle_radius + 0.5 * problem.string.diameter >= room:  # the axle alone leaves no room
        return f"loads.losses.axle_radius: {lo.axle_radius:g} mm"
    return f"cam.axle_wall: {problem.cam.axle_wall:g} mm"


def check_axle_room(problem: Problem, rmax: float) -> None:
    """UserError (exit 2, before any NLP) when the profile cannot both clear
    its axle (axle_min) and lie inside the envelope's rmax [mm]."""
    amin, lo = axle_min(problem), problem.loads.losses
    if amin < rmax:
        return
    raise UserError(f"{_axle_field(problem, rmax)} leaves the cam no room: its profile must keep {amin:.4g} mm from the axis "
                    f"(loads.losses.axle_radius {lo.axle_radius:g} + cam.axle_wall {problem.cam.axle_wall:g} "
                    f"+ string.diameter/2, and at least manufacturing.r1_min), but lie within its envelope "
                    f"(cam.max_radius, by default min(1.5 r1, d - r0 - r3 - {CLEARANCE:g})) of {rmax:.4g} mm: "
                    f"{amin - rmax:.4g} mm too much")


AXLE_STROKE_MARGIN = 0.01  # of the stroke: what a non-circular cam's string directions might add (none seen)


def check_axle_stroke(problem: Problem, design: Design, tolerance: float) -> None:
    """UserError (exit 2, before the NLP, issue 27) when axle_min lies beyond the
    roller r1: a profile whose every support value is >= axle_min pays out at
    least axle_min of string per radian, so its stroke is at most about the
    circle of radius axle_min's (the judge's stroke times radius is the same for
    every circle to 1e-4), and that circle misses the design's stroke."""
    amin = axle_min(problem)
    if amin <= design.r1:
        return
    try:
        target = simulate(design, JUDGE_POINTS).stroke_left
        most = simulate(design.with_(r1=amin), JUDGE_POINTS).stroke_left
    except ValueError:  # a circle that does not close: the NLP says why
        return
    short = target - tolerance - most * (1 + AXLE_STROKE_MARGIN)
    if short <= 0:
        return
    raise UserError(f"{_axle_field(problem, design.r1)} leaves the cam no room for its stroke: "
                    f"a profile at least {amin:.4g} mm from the axis everywhere (loads.losses.axle_radius "
                    f"+ cam.axle_wall + string.diameter/2, and at least manufacturing.r1_min) "
                    f"turns at most about {np.degrees(most):.4g} deg "
                    f"(the judged circle of {amin:.4g} mm), against the roller's {np.degrees(target):.4g} "
                    f"+- {np.degrees(tolerance):g} deg (r1 = {design.r1:g} mm): "
                    f"{np.degrees(target - tolerance - most):.3g} deg short")


def least_axis_distance(profile: FourierSupport) -> float:
    """The profile's least distance from its axis [mm]: its least support value (7200 normal angles)."""
    return float(np.min(profile.h(np.linspace(0, 2 * np.pi, 7200, endpoint=False))))


@dataclass
class CamOutcome:
    design: Design  # with r3 = 0 under --point-bearing
    circle: CamKinematics
    march: CamKinematics
    march_profile: FourierSupport
    march_misses: int  # march steps whose ray missed the ellipse (string too short)
    transcription: CamKinematics
    solution: CamSolution
    spec: CamSpec
    tracking: Tracking | None = None  # under a prescribed waveform: the judge's tracking error
    march_failure: str | None = None  # why the march gave no profile (then march is the circle)
    string_diameter: float = 0.0  # t [mm]: the profile is the pitch curve, the part lies t/2 inside
    loaded: list | None = None  # stroke.judged: loaded: the cam's judged loaded stroke at each point

    def profile(self, method: str) -> FourierSupport:
        return self.solution.profile if method == "transcription" else self.march_profile

    def kinematics(self, method: str) -> CamKinematics:
        return self.transcription if method == "transcription" else self.march

    def check_waveform(self, name: str = "cam") -> None:
        """SolveFailed (exit 3) when a prescribed waveform is missed beyond its tolerance."""
        t = self.tracking
        if t is not None and not t.met:
            raise SolveFailed(f"{name}: the cam misses the prescribed waveform: peak error {t.peak_deg:.3g} deg "
                              f"(RMS {t.rms_deg:.3g}) > tolerance {t.tolerance_deg:g} deg "
                              "(cam.waveform_tolerance_deg or --waveform-tolerance)")


@dataclass
class Transcribed:
    """The cam stage's transcription judged by the forward simulator, past its
    stroke verdict: what loads, animate and the co-design take (run_cam adds the march)."""

    design: Design  # with r3 = 0 under --point-bearing
    solution: CamSolution
    circle: CamKinematics
    transcription: CamKinematics
    spec: CamSpec
    tracking: Tracking | None = None
    loaded: list | None = None  # stroke.judged: loaded: the cam's judged loaded stroke at each point (design.loaded)


def transcribe(problem: Problem, design: Design, spec: CamSpec,
               waveform_tolerance_deg: float | None = None) -> Transcribed:
    """The transcription and the circle, each judged by the forward simulator;
    SolveFailed (exit 3) when the judged stroke misses cam.stroke_tolerance_deg.
    Under a prescribed waveform, also its tracking error, against
    ``waveform_tolerance_deg`` (default: the problem's cam.waveform_tolerance_deg)."""
    sol = synthesise(design, spec, max_iter=problem.solver.max_iter * 5)
    if not sol.success:
        raise SolveFailed(f"{problem.name}: the cam transcription did not converge "
                          f"(IPOPT {sol.exit_status}){what_broke(sol.violations)}")
    judged = sol.design  # the design the cam works on (r3 = 0 under point bearing)
    track = None
    if spec.waveform is not None:
        tol = problem.cam.waveform_tolerance_deg if waveform_tolerance_deg is None else waveform_tolerance_deg
        k = _judge(problem, "transcription", sol.profile, judged, False)  # at the L the NLP tracked at
        track = tracking(crank_grid(spec.nodes), spec.waveform, k.alpha, k.flap_left, tol)
    circle_k = _circle(problem, judged)
    cam_k = _judge(problem, "transcription", sol.profile, judged, True)
    if spec.waveform is None:
        check_stroke(problem.name, cam_k.stroke_left, circle_k.stroke_left if spec.stroke is None else spec.stroke,
                     spec.stroke_tolerance)
    return Transcribed(judged, sol, circle_k, cam_k, spec, track)


def with_march(problem: Problem, t: Transcribed) -> CamOutcome:
    """The cam stage's outcome: ``t`` and the article's march for the same design, judged alike."""
    circle = FourierSupport.circle(t.design.r1)
    try:
        march, misses, failure = *march_cam(t.design, problem.cam.march_steps, t.spec), None
    except ValueError as exc:  # the QP or the convex fit found no profile: say so, export none
        march, misses, failure = circle, 0, f"the march's profile cannot be made convex: {exc}"
    return CamOutcome(
        design=t.design,
        circle=t.circle,
        march=_judge(problem, "march", march, t.design, True),
        march_profile=march,
        march_misses=misses,
        transcription=t.transcription,
        solution=t.solution,
        spec=t.spec,
        tracking=t.tracking,
        march_failure=failure,
        string_diameter=problem.string.diameter,
        loaded=t.loaded,
    )


def run_cam(problem: Problem, design: Design, spec: CamSpec,
            waveform_tolerance_deg: float | None = None) -> CamOutcome:
    """Transcription, march and circle, each judged by the forward simulator (transcribe, then with_march)."""
    return with_march(problem, transcribe(problem, design, spec, waveform_tolerance_deg))


def check_stroke(name: str, judged: float, target: float, tolerance: float) -> None:
    """SolveFailed (exit 3) when the forward simulator's stroke misses the
    target by more than cam.stroke_tolerance_deg: the NLP's nodes are not the judge."""
    miss = abs(judged - target) - tolerance
    if miss > 1e-9:
        raise SolveFailed(f"{name}: the cam's judged stroke {np.degrees(judged):.3f} deg misses "
                          f"{np.degrees(target):.3f} +- {np.degrees(tolerance):g} deg (cam.stroke_tolerance_deg) "
                          f"by {np.degrees(miss):.3g} deg")


def march_cam(design: Design, steps: int, spec: CamSpec) -> tuple[FourierSupport, int]:
    """The article's march, made convex by the QP, as a support function
    whose radius of curvature keeps the QP's bound; and the number of steps
    whose ray missed the ellipse."""
    marched, m = march_profile(design, steps)
    rho = smooth_convex(marched, spec.min_radius_of_curvature)
    fit = fit_support_convex(*polar_to_xy(rho), max(spec.harmonics, MARCH_HARMONICS), spec.min_radius_of_curvature)
    return fit, m.misses


_CIRCLES: dict = {}  # (design, max_wrap_turns) -> the circle's judged figures


def _circle(problem, design) -> CamKinematics:
    """The circle of ``design`` judged as its cam is, once per process: stroke.judged:
    loaded transcribes a design's cam again up to design.loaded.CAM_ROUNDS times."""
    key = (design, problem.cam.max_wrap_turns)
    if key not in _CIRCLES:
        if len(_CIRCLES) >= 16:
            _CIRCLES.clear()
        _CIRCLES[key] = _judge(problem, "circle", FourierSupport.circle(design.r1), design, False)
    return _CIRCLES[key]


def _judge(problem, name, profile, design, assemble) -> CamKinematics:
    try:
        return simulate_cam(profile, design, assemble=assemble, max_wrap=2 * np.pi * problem.cam.max_wrap_turns)
    except ValueError as exc:
        raise SolveFailed(f"{problem.name}: the forward simulator cannot run the {name} profile: {exc}") from None
