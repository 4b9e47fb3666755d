"""How a build is assembled: the phase between the two rollers (model notes, section 8).

A build's strings are set at one value of the pair sum S = theta_L + theta_R
(zero mismatch there); its stuck/slack is the lever arm times S - centre.
``phase: adjusted`` aims at each build's own best centre (the middle of its
S range), ``fixed`` at the nominal build's; a person hits the aim within
+-P (``precision_deg``), uniformly. One model for every Monte Carlo (circle,
cam, co-design) and for the first-order p95.
"""

from statistics import NormalDist

import numpy as np

PHASE_STREAM = 29  # the phase errors' own random stream: the part draws stay as they were
Z_ONE_SIDED_95 = NormalDist().inv_cdf(0.95)  # P(Z <= z) = 0.95, 1.645: a 95th percentile, mean + z sigma
UNIFORM_TAIL = 0.45  # 0.95 - 0.5: the p95 of U(0, 1) above its mean


def phase_units(n: int, seed: int) -> np.ndarray:
    """Each build's phase error in units of P: uniform on [-1, 1], from its own stream."""
    return np.random.default_rng([seed, PHASE_STREAM]).uniform(-1.0, 1.0, size=n)


def phase_errors(assembly, n: int, seed: int, precision_deg: float | None = None) -> np.ndarray:
    """Each build's phase error [rad], uniform within +-precision_deg (zeros
    at 0); ``precision_deg`` another P for the same builds (a sweep over P)."""
    P = assembly.precision_deg if precision_deg is None else precision_deg
    if P <= 0:
        return np.zeros(n)
    return np.radians(P) * phase_units(n, seed)


def centres(phase: str, best, nominal, error):
    """The pair sum S at which each build's strings are set [rad]: its own
    ``best`` (phase adjusted) or the ``nominal`` build's (fixed), plus its
    phase ``error``."""
    return (best if phase == "adjusted" else nominal) + error


def p95(nominal, sigma, swing):
    """First-order p95 of a peak nominal + sigma Z + swing U (Z normal, U
    uniform on [0, 1]): a phase error e within +-P adds the lever arm times
    |e| to the best assembly's peak, so swing = arm P. mean + the two parts'
    tails in quadrature: exact at swing = 0 (nominal + 1.645 sigma) and at
    sigma = 0 (nominal + 0.95 swing), within 1.2 % between (a test). Works on
    numbers and CasADi symbols alike."""
    if isinstance(swing, (int, float)) and swing == 0:  # perfect adjustment: the normal tail alone
        return nominal + Z_ONE_SIDED_95 * sigma
    return nominal + 0.5 * swing + ((Z_ONE_SIDED_95 * sigma) ** 2 + (UNIFORM_TAIL * swing) ** 2 + 1e-18) ** 0.5
