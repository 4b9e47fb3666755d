"""Each roller's taut angle over the crank turn, and the stretch of its loop.

The stretch of one loop at crank angle alpha with its roller at theta is the
length it needs there less its rest length (model notes, section 7). It is
written once, for every profile, as the expansion about the taut angle

    s = s0 + a(alpha) D + b(alpha) D^2 / 2,   D = theta - theta_taut(alpha),

where a = dl/dtheta is the string paid out per radian (both strands) and b
its derivative. For a circle this is exact: theta_taut comes from the closure
model (numpy or CasADi), a = 2 r1, b = 0. For a cam, theta_taut, a and b come
from the forward simulator's closure (tangencies solved, string-length
residual differenced in theta) and are carried as periodic Fourier series in
alpha, so they too evaluate on numbers and CasADi symbols alike.

Assembly (the model notes' conventions): the phase keeper holds both wings at
one flapping angle beta, theta_left = theta_left0 - beta and theta_right =
theta_right0 + beta, with the offsets of the kinematic best assembly.
"""

from dataclasses import dataclass

import numpy as np

from ..cam.closure import coefficients
from ..cam.simulate import newton_function, simulate_cam, solve_taut
from ..geometry import backend as B
from ..geometry.support import FourierSupport
from ..model import JUDGE_POINTS, Design, drive_loop, simulate
from ..model.kinematics import crank_grid

FIT_POINTS = 1440  # forward-simulator samples behind a cam's Fourier series (even)
FIT_HARMONICS = 120
DTHETA = 0.01  # rad, the central difference of the cam's length residual


@dataclass(frozen=True)
class Periodic:
    """f(alpha) = c0 + sum_k ck cos k alpha + sk sin k alpha (numbers or CasADi)."""

    c: np.ndarray  # c0..cM
    s: np.ndarray  # s0 (unused)..sM

    @classmethod
    def fit(cls, values: np.ndarray, harmonics: int) -> "Periodic":
        n = values.size
        F = np.fft.rfft(values) / n
        m = min(harmonics, n // 2 - 1)
        return cls(np.concatenate([[F[0].real], 2 * F[1 : m + 1].real]),
                   np.concatenate([[0.0], -2 * F[1 : m + 1].imag]))

    def __call__(self, alpha):
        out = float(self.c[0])
        for k in range(1, self.c.size):
            out = out + self.c[k] * B.cos(k * alpha) + self.s[k] * B.sin(k * alpha)
        return out


class Roller:
    """Interface: taut(alpha, side) -> (theta_taut, a, b); theta0[side]."""

    kind = "?"
    theta0: dict
    kinematic_stroke: float  # rad

    def taut(self, alpha, side):
        raise NotImplementedError

    def stretch(self, alpha, theta, side, s0):
        """The loop's stretch [mm]: > 0 stretched (tension), < 0 slack."""
        th, a, b = self.taut(alpha, side)
        D = theta - th
        return s0 + a * D + 0.5 * b * D * D

    def roller_angle(self, beta, side):
        return self.theta0["left"] - beta if side == "left" else self.theta0["right"] + beta

    def stretches(self, alpha, beta, s0):
        return tuple(self.stretch(alpha, self.roller_angle(beta, side), side, s0) for side in ("left", "right"))


class CircleRoller(Roller):
    kind = "circle"

    def __init__(self, design: Design, p=None):
        """``p``: optional CasADi [r0, r1, r3, d, L] (the design NLP); numbers otherwise."""
        self.design = design
        self.p = p
        k = simulate(design, JUDGE_POINTS)
        self.theta0 = {"left": float(k.theta_left[0] + k.flap_left[0]),
                       "right": float(k.theta_right[0] - k.flap_right[0])}
        self.kinematic_stroke = float(k.stroke_left)

    def taut(self, alpha, side):
        if self.p is None:
            q = self.design.as_dict()
        else:
            q = dict(zip(("r0", "r1", "r3", "d", "L"), (self.p[i] for i in range(5))))
        return drive_loop(alpha, side, **q).theta, 2.0 * q["r1"], 0.0


class CamRoller(Roller):
    kind = "cam"

    def __init__(self, profile: FourierSupport, design: Design, L: float):
        self.profile, self.design, self.L = profile, design, float(L)
        alpha = crank_grid(FIT_POINTS)
        k = simulate_cam(profile, design.with_(L=self.L), FIT_POINTS)
        self.theta0 = {"left": float(k.theta_left[0] + k.flap_left[0]),
                       "right": float(k.theta_right[0] - k.flap_right[0])}
        self.kinematic_stroke = float(k.stroke_left)
        self.series = {}
        for side in ("left", "right"):
            x = solve_taut(profile, alpha, side, design.r0, design.r3, design.d, self.L)
            th = x[0]
            lp = self.exact_stretch(alpha, th + DTHETA, side, x)
            lm = self.exact_stretch(alpha, th - DTHETA, side, x)
            a = (lp - lm) / (2 * DTHETA)
            b = (lp + lm) / DTHETA**2  # the taut length residual is 0
            self.series[side] = tuple(Periodic.fit(v, FIT_HARMONICS) for v in (th, a, b))

    def taut(self, alpha, side):
        th, a, b = self.series[side]
        return th(alpha), a(alpha), b(alpha)

    def exact_stretch(self, alpha, theta, side, x0, s0=0.0, iters=30):
        """The forward simulator's string-length residual at (alpha, theta):
        the two tangencies solved by Newton at fixed theta (from x0)."""
        alpha = np.asarray(alpha, float)
        d = self.design
        fn = newton_function(side, self.profile.order, alpha.size)
        c, p = coefficients(self.profile), [d.r0, d.r3, d.d, self.L]
        x = np.array(x0, float)
        x[0] = theta
        for _ in range(iters):
            F, J, _ = fn(x, alpha.reshape(1, -1), c, p)
            F = np.asarray(F)
            J = np.asarray(J).T.reshape(-1, 3, 3).transpose(0, 2, 1)
            step = np.linalg.solve(J[:, :2, 1:], F[:2].T[:, :, None])[:, :, 0].T
            x[1:] -= step
            if np.max(np.abs(step)) < 1e-13:
                break
        return s0 + np.asarray(fn(x, alpha.reshape(1, -1), c, p)[0])[2]
