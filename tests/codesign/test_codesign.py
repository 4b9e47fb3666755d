"""The robust co-design against its sequential warm start, as a fresh Monte Carlo judges both."""

import numpy as np
import pytest

from optdesign.design.yield_ import cam_monte_carlo
from optdesign.model import Design
from optdesign.pipeline import Study
from optdesign.problem.load import load_problem
from tests.codesign.conftest import ROBUST
from tests.conftest import PROBLEMS


@pytest.mark.slow
def test_codesign_is_never_worse_than_its_sequential_warm_start():
    pr = load_problem(PROBLEMS / "ye2023.yaml", {})
    pr = pr.model_copy(update={"cam": pr.cam.model_copy(update={"nodes": 120, "harmonics": 4}),
                               "robust": pr.robust.model_copy(update={"nodes": 72, "samples": 500})})
    r = Study(pr, designs={"robust": ROBUST}).codesign(article=False)
    # a fresh judge: other builds (seed 99) than the ones the stage chose by
    fresh = {name: cam_monte_carlo(pr, route.profile, route.design, 1000, seed=99)
             for name, route in (("codesign", r.codesign), ("sequential", r.sequential))}
    p95 = {n: np.percentile(m.builds.peak_um, 95) for n, m in fresh.items()}
    se = np.sqrt(0.25 / 1000)
    assert fresh["codesign"].value >= fresh["sequential"].value - 2 * se
    assert p95["codesign"] <= p95["sequential"] * 1.02


def test_profile_check_on_the_fine_grid_catches_a_dip_between_coarse_samples():
    # the coarse NLP holds the radius of curvature at PROFILE_SAMPLES angles; the
    # fine check must see a dip of the outline between them
    from optdesign.codesign.nlp import PROFILE_SAMPLES, profile_holds
    from optdesign.geometry.support import FourierSupport

    pr = load_problem(PROBLEMS / "ye2023.yaml", {})
    design = Design(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)
    assert profile_holds(pr, FourierSupport.circle(1.2, 6), design)
    # h = 1.2 + b sin(K phi), K = PROFILE_SAMPLES / 2: h + h'' = 1.2 - 1.0 sin(K phi) is
    # 1.2 at every coarse sample and 0.2 (< 0.3) between them
    K = PROFILE_SAMPLES // 2
    b = np.zeros(K + 1)
    b[K] = 1.0 / (K * K - 1)
    ripple = FourierSupport(np.r_[1.2, np.zeros(K)], b)
    coarse = np.linspace(0, 2 * np.pi, PROFILE_SAMPLES, endpoint=False)
    assert np.min(ripple.at(coarse).h + ripple.at(coarse).d2h) > 1.19
    assert not profile_holds(pr, ripple, design)


@pytest.mark.parametrize("tol, field", [({"assembly": "fixed"}, "tolerances.assembly.phase: fixed"),
                                        ({"cam_form": 0.005}, "tolerances.cam_form: 0.005 mm")])
def test_codesign_refuses_what_its_nlp_does_not_model_in_one_line(tol, field):
    from optdesign.errors import UserError

    pr = load_problem(PROBLEMS / "ye2023.yaml", {})
    pr = pr.model_copy(update={"tolerances": pr.tolerances.model_validate({**pr.tolerances.model_dump(by_alias=True),
                                                                            **tol})})
    with pytest.raises(UserError) as e:
        Study(pr, designs={"robust": ROBUST}).codesign(article=False)
    assert str(e.value).startswith(field) and "\n" not in str(e.value)


def test_profile_check_holds_the_axle_clearance():
    # a profile whose least distance from the axis is below max(axle radius + wall, r1_min) fails the check
    from optdesign.cam.run import axle_min
    from optdesign.codesign.nlp import profile_holds
    from optdesign.geometry.support import FourierSupport

    pr = load_problem(PROBLEMS / "ye2023.yaml", {})
    assert axle_min(pr) == pytest.approx(max(0.5 + 0.2, 0.8))
    design = Design(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)
    assert profile_holds(pr, FourierSupport.circle(0.81, 6), design)
    assert not profile_holds(pr, FourierSupport.circle(0.79, 6), design)
