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

Each strand pulls along its tangent line. The closure model (and the cam's
forward simulator) gives each strand's line by its left normal angle psi,
the line directed from the roller to the bearing with the roller on its
right, so the strand's unit vector is (sin psi, -cos psi) and per unit
tension the loop pulls its bearing by g = sum over both strands of
(-sin psi, cos psi) and its roller by -g (pulls(), model notes section 9).
The strands are microns from taut, so their lines are the taut ones.

Assembly (the model notes' conventions): the phase keeper holds both wings at
one flapping angle beta, theta_left = theta_left0 - beta and theta_right =
theta_right0 + beta, with the offsets of the kinematic best assembly; a
compliant keeper gives each wing its own beta.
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
class FourierSeries:
    """f(alpha) = c0 + sum_k ck cos k alpha + sk sin k alpha (numbers or CasADi)."""

    c: np.ndarray  # c0..cM
    s: np.ndarray  # s0 (unused)..sM

    @classmethod
    def fit(cls, values: np.ndarray, harmonics: int) -> "FourierSeries":
        n = values.size
        F = np.fft.rfft(values) / n
        m = min(harmonics, n // 2 - 1)
        return cls(np.concatenate([[F[0].real], 2 * F[1 : m + 1].real]),
                   np.concatenate([[0.0], -2 * F[1 : m + 1].imag]))

    def derivative(self) -> "FourierSeries":
        k = np.arange(self.c.size)
        return FourierSeries(np.concatenate([[0.0], (k * self.s)[1:]]), -k * self.c)

    def values(self, alpha) -> np.ndarray:
        """Numbers at the crank angles ``alpha`` (numpy, fast)."""
        a = np.atleast_1d(np.asarray(alpha, float))
        k = np.arange(self.c.size)[:, None] * a[None, :]
        return self.c @ np.cos(k) + self.s @ np.sin(k)

    def __call__(self, alpha):
        """cos k alpha and sin k alpha by the angle-addition recurrence: one cos and
        one sin, then four products per harmonic (small CasADi graphs)."""
        c1, s1 = B.cos(alpha), B.sin(alpha)
        ck, sk = c1, s1
        out = float(self.c[0]) + self.c[1] * ck + self.s[1] * sk if self.c.size > 1 else float(self.c[0])
        for k in range(2, self.c.size):
            ck, sk = ck * c1 - sk * s1, sk * c1 + ck * s1
            out = out + self.c[k] * ck + self.s[k] * sk
        return out


def pull_of(psi_e, psi_c):
    """The loop's pull on the bearing per unit tension: both strands' unit vectors toward the roller."""
    return -B.sin(psi_e) - B.sin(psi_c), B.cos(psi_e) + B.cos(psi_c)


class Roller:
    """Interface: taut(alpha, side) -> (theta_taut, a, b); pulls(alpha, side) ->
    (g_x, g_y); theta0[side]; r3 (the bearing radius)."""

    kind = "?"
    theta0: dict
    kinematic_stroke: float  # rad
    r3: float

    def taut(self, alpha, side):
        raise NotImplementedError

    def pulls(self, alpha, side):
        raise NotImplementedError

    def lever_arm(self) -> float:
        """The mean string paid out per radian of roller turn [mm] (2 r1 for a circle)."""
        raise NotImplementedError

    def key(self) -> tuple | None:
        """What fixes this roller's loads, as numbers (None: not numbers, e.g. a design NLP's symbols)."""
        return None

    def stretch(self, alpha, theta, side, s0):
        """The loop's stretch [mm]: > 0 stretched (tension), < 0 slack."""
        th, a, b = self.taut(alpha, side)
        D = theta - th
        return s0 + a * D + 0.5 * b * D * D

    def roller_angle(self, beta, side):
        return self.theta0["left"] - beta if side == "left" else self.theta0["right"] + beta

    def stretches(self, alpha, beta, s0):
        """Both loops' stretches; beta one angle (a rigid keeper) or the pair (left, right) (a compliant one)."""
        betas = beta if isinstance(beta, tuple) else (beta, beta)
        return tuple(self.stretch(alpha, self.roller_angle(b, side), side, s0) for b, side in zip(betas, ("left", "right")))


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

    @property
    def r3(self):
        return self.design.r3 if self.p is None else self.p[2]

    def _q(self):
        if self.p is None:
            return self.design.as_dict()
        return dict(zip(("r0", "r1", "r3", "d", "L"), (self.p[i] for i in range(5))))

    def taut(self, alpha, side):
        q = self._q()
        return drive_loop(alpha, side, **q).theta, 2.0 * q["r1"], 0.0

    def pulls(self, alpha, side):
        loop = drive_loop(alpha, side, **self._q())
        return pull_of(loop.psi_ext, loop.psi_crossed)

    def lever_arm(self) -> float:
        return 2.0 * float(self.design.r1)

    def key(self) -> tuple | None:
        return None if self.p is not None else (self.kind, *map(float, self.design.as_dict().values()))


class CamRoller(Roller):
    kind = "cam"

    def __init__(self, profile: FourierSupport, design: Design, L: float):
        self.profile, self.design, self.L = profile, design, float(L)
        self.r3 = float(design.r3)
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
            self.series[side] = tuple(FourierSeries.fit(v, FIT_HARMONICS) for v in (th, a, b, *pull_of(x[1], x[2])))
        self._arm = float(np.mean(self.series["left"][1].c[0]))

    def taut(self, alpha, side):
        th, a, b = self.series[side][:3]
        return th(alpha), a(alpha), b(alpha)

    def pulls(self, alpha, side):
        gx, gy = self.series[side][3:]
        return gx(alpha), gy(alpha)

    def lever_arm(self) -> float:
        return self._arm

    def key(self) -> tuple:
        return (self.kind, coefficients(self.profile).tobytes(), *map(float, self.design.as_dict().values()), self.L)

    def jet_values(self, alpha) -> np.ndarray:
        """The loads model's jet (model.JET rows) at numeric crank angles, from the
        series and their exact derivatives (one cos and sin table for all rows)."""
        C, S, _, const = self._jet_tables()
        a = np.atleast_1d(np.asarray(alpha, float))
        k = np.arange(C.shape[1])[:, None] * a[None, :]
        return np.vstack([C @ np.cos(k) + S @ np.sin(k), const[:, None] * np.ones((1, a.size))])

    def jet_at(self, alpha: float) -> np.ndarray:
        """jet_values at one crank angle as a flat array, the judge's right-hand side's call
        at every step (a sixth of jet_values' time there: one product with the stacked tables)."""
        _, _, CS, const = self._jet_tables()
        k = np.arange(CS.shape[1] // 2) * float(alpha)
        return np.concatenate((CS.dot(np.concatenate((np.cos(k), np.sin(k)))), const))

    def _jet_tables(self):
        """(cosine table, sine table, both side by side, the constant rows) of the jet's series and their derivatives."""
        if not hasattr(self, "_jet_cs"):
            fs = [g for side in ("left", "right") for f in self.series[side] for g in (f, f.derivative())]
            C, S = np.vstack([f.c for f in fs]), np.vstack([f.s for f in fs])
            self._jet_cs = (C, S, np.hstack([C, S]), np.array([self.theta0["left"], self.theta0["right"], self.r3]))
        return self._jet_cs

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
