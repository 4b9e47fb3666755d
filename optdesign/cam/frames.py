"""The poses of mechanism.gif's frames: both rollers' loops at each frame's
crank angle, from the closure code (model.closure.drive_loop for circular
rollers, cam.simulate.solve_taut for cams). report/animate.py draws them.

The poses and the string are at pitch radii (the line's centre line); a line
of diameter t > 0 wraps parts t/2 inside it: ``part`` and ``part_r3`` are
the roller outline and the bearing as made (problem.pitch)."""

from dataclasses import dataclass

import numpy as np

from ..geometry.support import FourierSupport
from ..model import Design, drive_loop, simulate
from ..model.closure import SIDES
from .simulate import simulate_cam, solve_taut

FRAMES = 72  # 5 degrees of crank per frame


@dataclass(frozen=True)
class MechanismFrames:
    """Poses of both rollers' loops at each frame's crank angle."""

    design: Design
    profile: FourierSupport  # the roller body, roller frame (E at normal angle 0)
    roller: str  # "circle" or "cam"
    alpha: np.ndarray  # crank angles [rad]
    poses: dict  # side -> [theta; psi_e; psi_c] (3 x frames) [rad]
    flap: dict  # side -> flapping angle [rad]
    stuck_slack: np.ndarray  # [mm], > 0 stuck
    wing_length: float  # [mm]
    string_diameter: float = 0.0  # t [mm]: the parts lie t/2 inside the pitch curves

    @property
    def part(self) -> FourierSupport:
        """The roller as made: the pitch curve offset inward by t/2."""
        return self.profile.offset(-0.5 * self.string_diameter)

    @property
    def part_r3(self) -> float:
        """The bearing's outer radius as made [mm] (0: a pin)."""
        return max(self.design.r3 - 0.5 * self.string_diameter, 0.0)


def mechanism_frames(design: Design, wing_length: float, profile: FourierSupport | None = None,
                     frames: int = FRAMES, string_diameter: float = 0.0) -> MechanismFrames:
    """Circular rollers of radius r1 (``profile`` None), or both rollers
    carrying ``profile``, at the best assembly the forward simulator finds;
    ``design`` and ``profile`` at pitch radii, a line ``string_diameter`` thick."""
    if frames % 2 or frames < 8:
        raise ValueError(f"frames must be even and >= 8, got {frames}")
    if profile is None:
        k = simulate(design, frames)
        loops = {s: drive_loop(k.alpha, s, **design.as_dict()) for s in SIDES}
        poses = {s: np.vstack([lp.theta, lp.psi_ext, lp.psi_crossed]) for s, lp in loops.items()}
        return MechanismFrames(design, FourierSupport.circle(design.r1), "circle", k.alpha, poses,
                               {"left": k.flap_left, "right": k.flap_right}, k.stuck_slack, wing_length, string_diameter)
    ck = simulate_cam(profile, design, frames, assemble=True)
    poses = {s: solve_taut(profile, ck.alpha, s, design.r0, design.r3, design.d, ck.L) for s in SIDES}
    return MechanismFrames(design, profile, "cam", ck.alpha, poses,
                           {"left": ck.flap_left, "right": ck.flap_right}, ck.stuck_slack, wing_length, string_diameter)
