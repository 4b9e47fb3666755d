"""The robust objective's first-order p95 against the Monte Carlo's (issue 13 item 4)."""

import numpy as np
import pytest

from optdesign.design.yield_ import monte_carlo, peak_first_order
from optdesign.model import Design

# ye2023's robust design (results/ye2023/design.json before issue 13) and Table 2
DESIGNS = [Design(r0=1.5173189918877776, r1=1.0654526048258965, r3=2.216351076212769, d=11.41821746337095, L=34.7),
           Design(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)]


@pytest.mark.parametrize("design", DESIGNS)
def test_first_order_p95_within_10_percent_of_the_monte_carlo(ye2023, design):
    fo = peak_first_order(ye2023, design)
    mc = monte_carlo(ye2023, design, 4000)
    p95 = np.nanpercentile(mc.builds.peak_um, 95)
    # measured: 200.3 against 202.0 um (robust), 279.9 against 281.7 um (Table 2)
    assert fo["p95_um"] == pytest.approx(p95, rel=0.10)
    # the independent r1 errors dominate the spread (model notes, section 8)
    top = max(fo["share"], key=fo["share"].get)
    assert top.startswith("r1_") or top == "r0"
