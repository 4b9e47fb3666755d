"""Closure of one drive-string loop on a roller of any convex profile.

The profile is a support function h in the roller's own frame; the roller is
turned by theta, so in the world the support function is h(psi - theta).
Both strands leave the profile with it on their right (as in model.closure):
the external one touches the bearing with the bearing on its right too, the
crossed one with it on the left. Unknowns per crank angle: theta and the two
strands' normal angles psi_e, psi_c. The string's ends are fixed at E, the
profile point of normal angle psi_E = 0 in the roller frame, so for a circle
theta is exactly the closure model's angle of E. Works on numbers and CasADi
symbols alike.
"""

from functools import cache

import casadi as ca
import numpy as np

from ..geometry import backend as B
from ..geometry.support import FourierSupport
from ..model.closure import roller_centre_x

PSI_E = 0.0  # normal angle of the string's anchor E on the profile (roller frame)


def bearing_offset(alpha, side, r0, d):
    """Bearing centre relative to the roller centre."""
    return r0 * B.cos(alpha) - roller_centre_x(side, d), r0 * B.sin(alpha)


def residuals(x, alpha, side, profile, r0, r3, d, L):
    """[tangency external, tangency crossed, string length] at x = (theta, psi_e, psi_c)."""
    theta, psi_e, psi_c = x
    px, py = bearing_offset(alpha, side, r0, d)
    phi_e, phi_c = psi_e - theta, psi_c - theta  # contact normals in the roller frame

    def along(psi):  # bearing offset along t(psi) = (-sin, cos)
        return -px * B.sin(psi) + py * B.cos(psi)

    def across(psi):
        return px * B.cos(psi) + py * B.sin(psi)

    ve, vc = profile.at(phi_e), profile.at(phi_c)
    tangent_e = across(psi_e) - (ve.h - r3)
    tangent_c = across(psi_c) - (vc.h + r3)
    straight = (ve.dh - along(psi_e)) + (vc.dh - along(psi_c))
    wound = 2 * profile.arc(PSI_E) - ve.arc - vc.arc
    length = straight + r3 * (B.pi + psi_e - psi_c) + wound - L
    return tangent_e, tangent_c, length


def moment_arm(x, profile):
    """String paid out per radian of roller turn [mm]: both strands' lever arms."""
    theta, psi_e, psi_c = x
    return profile.h(psi_e - theta) + profile.h(psi_c - theta)


def coefficients(profile: FourierSupport) -> np.ndarray:
    """[a0..aK, b1..bK]: the coefficient vector node_function takes."""
    return np.concatenate([np.asarray(profile.a, float), np.asarray(profile.b, float)[1:]])


@cache
def node_function(side: str, order: int) -> ca.Function:
    """One crank angle: (x = [theta, psi_e, psi_c], alpha, coefficients, [r0, r3, d, L])
    -> (closure residuals [3], lever arm), for the simulator and the NLP alike."""
    x = ca.SX.sym("x", 3)
    a = ca.SX.sym("alpha")
    c = ca.SX.sym("c", 2 * order + 1)
    p = ca.SX.sym("p", 4)
    prof = FourierSupport(c[: order + 1], ca.vertcat(0, c[order + 1 :]))
    F = ca.vertcat(*residuals(ca.vertsplit(x), a, side, prof, p[0], p[1], p[2], p[3]))
    return ca.Function("node", [x, a, c, p], [F, moment_arm(ca.vertsplit(x), prof)])
