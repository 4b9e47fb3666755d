"""The robust co-design against its sequential warm start, as a fresh Monte Carlo judges both."""

import numpy as np
import pytest

from optdesign.codesign import codesign
from optdesign.design.yield_ import cam_monte_carlo
from optdesign.model import Design
from optdesign.problem.load import load_problem
from tests.conftest import PROBLEMS

# ye2023's robust geometry before issue 13 (results/ye2023/design.json): the sequential route's start
ROBUST = Design(r0=1.5173189918877776, r1=1.0654526048258965, r3=2.216351076212769, d=11.41821746337095, L=34.7)


@pytest.mark.slow
def test_codesign_is_never_worse_than_its_sequential_warm_start():
    pr = load_problem(PROBLEMS / "ye2023.yaml", {})
    pr = pr.model_copy(update={"cam": pr.cam.model_copy(update={"nodes": 120, "harmonics": 4}),
                               "robust": pr.robust.model_copy(update={"nodes": 72, "samples": 500})})
    r = codesign(pr, ROBUST, article=False)
    # a fresh judge: other builds (seed 99) than the ones the stage chose by
    fresh = {name: cam_monte_carlo(pr, route.profile, route.design, 1000, seed=99)
             for name, route in (("codesign", r.codesign), ("sequential", r.sequential))}
    p95 = {n: np.percentile(m.builds.peak_um, 95) for n, m in fresh.items()}
    se = np.sqrt(0.25 / 1000)
    assert fresh["codesign"].value >= fresh["sequential"].value - 2 * se
    assert p95["codesign"] <= p95["sequential"] * 1.02
