"""Closure of one drive-string loop on its roller (the article's Eqs. 1-5).

Both ends of a drive string are fixed at E on the roller. The two strands
wind on the roller in the same sense, leave it at touching points A (external
tangent) and D (crossed tangent), and loop round the far side of the bearing.
Both strands leave the roller with the roller on their right, so one set of
formulas serves the left roller (loop on top) and the right roller (loop
underneath). Works on numpy arrays and CasADi symbols alike.
"""

from dataclasses import dataclass

from ..geometry import backend as B
from ..geometry import tangent_pair

SIDES = ("left", "right")


@dataclass(frozen=True)
class Loop:
    theta: object  # CCW angle of E when the string is taut [rad]
    free: object  # |AB| + |CD| + arc on the bearing [mm]
    psi_ext: object  # polar angle of A about the roller centre [rad]
    psi_crossed: object  # polar angle of D about the roller centre [rad]
    spare: object  # L minus the shortest string that reaches [mm]; < 0: too short


def roller_centre_x(side, d):
    if side not in SIDES:
        raise ValueError(f"side must be one of {SIDES}, got {side!r}")
    return -d if side == "left" else d


def drive_loop(alpha, side, r0, r1, r3, d, L) -> Loop:
    """Taut loop of the ``side`` roller with the crank at ``alpha``."""
    cx = roller_centre_x(side, d)
    home = 0.0 if side == "left" else B.pi  # direction roller -> gear centre
    dx = r0 * B.cos(alpha) - cx
    dy = r0 * B.sin(alpha)
    ext, crossed = tangent_pair(dx, dy, r1, r3, ref_angle=home)
    wrap = B.pi + ext.psi - crossed.psi  # far side of the bearing, > pi
    free = ext.length + crossed.length + r3 * wrap
    theta = 0.5 * (ext.psi + crossed.psi) + (L - free) / (2.0 * r1)
    return Loop(
        theta=theta,
        free=free,
        psi_ext=ext.psi,
        psi_crossed=crossed.psi,
        spare=2.0 * r1 * (theta - ext.psi),
    )
