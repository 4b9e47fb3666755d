"""The cam stage end to end: circle, march and transcription, all judged by
the forward simulator (never by the residuals of the problem that made them)."""

from dataclasses import dataclass

import numpy as np

from ..errors import SolveFailed, UserError
from ..geometry.support import FourierSupport, fit_support
from ..model import Design
from ..model.kinematics import crank_grid
from ..problem.schema import Problem
from ..solvers import what_broke
from .march import march_profile
from .simulate import CamKinematics, simulate_cam
from .smoothing import polar_to_xy, smooth_convex
from .transcription import CamSolution, CamSpec, synthesise
from .waveform import at_nodes

CLEARANCE = 0.1  # mm between the cam's envelope and the bearing's closest approach


def cam_spec(problem: Problem, design: Design, nodes=None, point_bearing=False, waveform=None,
             where: str = "") -> CamSpec:
    """The transcription's settings; an envelope that cannot hold a profile is
    one UserError line naming ``where`` (the problem file) and the field."""
    c, source = problem.cam, f"{where}: cam" if where else "cam"
    r3 = 0.0 if point_bearing else design.r3
    reach = design.d - design.r0 - r3 - CLEARANCE
    rmin = c.min_radius if c.min_radius is not None else 0.5 * design.r1
    rmax = c.max_radius if c.max_radius is not None else min(1.5 * design.r1, reach)
    roc = problem.manufacturing.min_radius_of_curvature
    if rmax > reach:
        raise UserError(f"{source}.max_radius: {rmax:g} mm reaches the bearing (d - r0 - r3 - {CLEARANCE:g} = {reach:.4g} mm)")
    if rmax <= rmin:
        raise UserError(f"{source}.max_radius: envelope too small for any profile: max_radius {rmax:g} <= min_radius {rmin:g} mm")
    if rmax < roc:
        raise UserError(f"{source}.max_radius: envelope too small for any profile: "
                        f"{rmax:g} mm < the minimum radius of curvature {roc:g} mm")
    if not rmin <= design.r1 <= rmax:
        raise UserError(f"{source}: envelope [{rmin:g}, {rmax:g}] mm does not hold "
                        f"the roller (r1 = {design.r1:g} mm), the cam's warm start")
    N = nodes or c.nodes
    if N % 2 or N < 16:
        raise UserError(f"{where + ': ' if where else ''}--nodes: must be even and >= 16, got {N}")
    wave = None if waveform is None else at_nodes(*waveform, crank_grid(N))
    return CamSpec(nodes=N, harmonics=c.harmonics, min_radius_of_curvature=roc, min_radius=rmin,
                   max_radius=rmax, stroke_tolerance=np.radians(c.stroke_tolerance_deg),
                   smoothing=c.smoothing, roundness=c.roundness, point_bearing=point_bearing,
                   waveform=wave)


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

    def profile(self, method: str) -> FourierSupport:
        return self.solution.profile if method == "transcription" else self.march_profile

    def kinematics(self, method: str) -> CamKinematics:
        return self.transcription if method == "transcription" else self.march


def run_cam(problem: Problem, design: Design, spec: CamSpec, verbose=False) -> CamOutcome:
    sol = synthesise(design, spec, verbose=verbose, max_iter=problem.solver.max_iter * 5)
    if not sol.success:
        raise SolveFailed(f"{problem.name}: the cam transcription did not converge "
                          f"(IPOPT {sol.exit_status}){what_broke(sol.violations)}")
    judged = sol.design  # the design the cam works on (r3 = 0 under point bearing)
    march, misses = march_cam(judged, problem.cam.march_steps, spec)
    return CamOutcome(
        design=judged,
        circle=_judge(problem, "circle", FourierSupport.circle(judged.r1), judged, False),
        march=_judge(problem, "march", march, judged, True),
        march_profile=march,
        march_misses=misses,
        transcription=_judge(problem, "transcription", sol.profile, judged, True),
        solution=sol,
        spec=spec,
    )


def march_cam(design: Design, steps: int, spec: CamSpec) -> tuple[FourierSupport, int]:
    """The article's march, made convex by the QP, as a support function;
    and the number of steps whose ray missed the ellipse."""
    marched, m = march_profile(design, steps)
    rho = smooth_convex(marched, spec.min_radius_of_curvature)
    return fit_support(*polar_to_xy(rho), max(spec.harmonics, 24)), m.misses


def _judge(problem, name, profile, design, assemble) -> CamKinematics:
    try:
        return simulate_cam(profile, design, assemble=assemble)
    except ValueError as exc:
        raise SolveFailed(f"{problem.name}: the forward simulator cannot run the {name} profile: {exc}") from None
