"""Common tangents of two circles.

Convention: a tangent line is *directed* from the first circle ("from") to
the second ("to"), and the first circle lies on its right. The second circle
lies on its right too for the external tangent, on its left for the crossed
(internal) one. ``psi`` is the angle of the line's left normal; the line
touches the first circle at ``centre_from + r_from * (cos psi, sin psi)``.
"""

from dataclasses import dataclass

from . import backend as B


@dataclass(frozen=True)
class Tangent:
    psi: object  # normal angle = polar angle of the touching point on "from"
    length: object  # straight length between the two touching points


def relative_angle(ux, uy, vx, vy):
    """Angle of vector v measured from unit vector u, in (-pi, pi]."""
    return B.atan2(ux * vy - uy * vx, ux * vx + uy * vy)


def _direction(dx, dy, ref_angle):
    """Distance to (dx, dy) and its direction, measured from ``ref_angle``."""
    dist = B.sqrt(dx * dx + dy * dy)
    return dist, ref_angle + relative_angle(B.cos(ref_angle), B.sin(ref_angle), dx, dy)


def _tangent(dist, gamma, offset):
    return Tangent(psi=gamma + B.acos(offset / dist), length=B.sqrt(dist * dist - offset * offset))


def common_tangent(dx, dy, r_from, r_to, crossed, ref_angle=0.0):
    """Tangent from a circle at the origin to one at (dx, dy).

    ``ref_angle`` is the direction that (dx, dy) is measured from, so that
    psi stays continuous when (dx, dy) swings through +-pi (it must stay
    within +-pi/2 of ``ref_angle``).
    """
    return _tangent(*_direction(dx, dy, ref_angle), r_from + r_to if crossed else r_from - r_to)


def tangent_pair(dx, dy, r_from, r_to, ref_angle=0.0) -> tuple[Tangent, Tangent]:
    """(external, crossed) common tangents, as common_tangent gives them, from
    one distance and direction (the model's inner loop: a sqrt and an atan2
    fewer per crank angle and build)."""
    dist, gamma = _direction(dx, dy, ref_angle)
    return _tangent(dist, gamma, r_from - r_to), _tangent(dist, gamma, r_from + r_to)
