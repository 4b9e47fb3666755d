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
