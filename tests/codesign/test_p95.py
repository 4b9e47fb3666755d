"""The robust objective's first-order p95 against the Monte Carlo's (issue 13 item 4)."""

import numpy as np
import pytest

from optdesign.design.yield_ import monte_carlo, peak_first_order
from optdesign.model import Design

# ye2023's robust design (results/ye2023/design.json before issue 13) and Table 2
DESIGNS = [Design(r0=1.5173189918877776, r1=1.0654526048258965, r3=2.216351076212769, d=11.41821746337095, L=34.7),
           Design(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)]


@pytest.mark.parametrize("design", DESIGNS)
def test_first_order_p95_within_half_a_sigma_of_the_monte_carlo(ye2023, design):
    ye2023 = perfect(ye2023)
    fo = peak_first_order(ye2023, design)
    mc = monte_carlo(ye2023, design, 4000)
    p95 = np.nanpercentile(mc.builds.peak_um, 95)
    # measured: 200.3 against 202.1 um (robust, sigma 6.3 um: 0.30 sigma), 279.9 against
    # 281.7 um (Table 2, sigma 6.5 um: 0.28 sigma). A plain 10 % bound passed sigma = 0
    # (p95 = the nominal 189.9 um, 1.9 sigma off) and shared parts (191.1 um).
    assert abs(fo["p95_um"] - p95) < 0.5 * fo["sigma_um"]
    # the independent r1 errors dominate the spread (model notes, section 8)
    top = max(fo["share"], key=fo["share"].get)
    assert top.startswith("r1_")


def perfect(problem, precision_deg=0.0):
    """The problem with its assembly's precision replaced (ye2023 states 1 deg)."""
    tol = problem.tolerances
    how = tol.assembly.model_copy(update={"precision_deg": precision_deg})
    return problem.model_copy(update={"tolerances": tol.model_copy(update={"assembly": how})})


def test_first_order_p95_holds_the_phase_error(ye2023):
    # ye2023 states P = 1 deg: each build's phase within +-1 deg of its best adds 2 r1 |e| (37 um at most for
    # the robust design). Measured: 228.2 against the Monte Carlo's 231.7 um; without the phase term the
    # first order is 200.3 (31 um off), without its mean (swing/2) 209.6
    assert ye2023.tolerances.assembly.precision_deg == 1.0
    design = DESIGNS[0]
    fo = peak_first_order(ye2023, design)
    mc = monte_carlo(ye2023, design, 4000)
    p95 = np.nanpercentile(mc.builds.peak_um, 95)
    assert fo["phase_swing_um"] == pytest.approx(1e3 * 2 * design.r1 * np.radians(1.0))
    assert abs(fo["p95_um"] - p95) < 0.15 * fo["phase_swing_um"]
