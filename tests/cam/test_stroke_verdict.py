"""The cam's stroke is judged by the forward simulator, not by the NLP's nodes."""

import numpy as np
import pytest

from optdesign.cam.run import check_stroke
from optdesign.errors import SolveFailed


def test_a_judged_stroke_outside_the_tolerance_fails_naming_the_amount():
    target, tol = np.radians(160.0), np.radians(0.5)
    check_stroke("p", target + 0.99 * tol, target, tol)  # inside: no error
    with pytest.raises(SolveFailed, match=r"misses 160\.000 \+- 0\.5 deg .* by 0\.25 deg"):
        check_stroke("p", target + np.radians(0.75), target, tol)


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_few_nodes_still_give_the_judged_stroke_within_tolerance(small):
    """At 32 nodes (11.25 deg apart) the turning nodes miss the true turning
    points by O(h^2); the NLP's parabolic vertices with the circle's defect
    correction must still put the judge's stroke within cam.stroke_tolerance_deg
    of the circle's (+0.47 deg measured; it was +2.2 deg at 16 nodes when the
    NLP held the bare node stroke, and 16 nodes now fail the verdict)."""
    from optdesign import load_problem
    from optdesign.pipeline import synthesise_cam

    problem = load_problem(small[1])
    o = synthesise_cam(problem, "baseline", nodes=32).outcome  # raises SolveFailed beyond it
    miss = abs(np.degrees(o.transcription.stroke_left - o.circle.stroke_left))
    assert miss <= problem.cam.stroke_tolerance_deg
