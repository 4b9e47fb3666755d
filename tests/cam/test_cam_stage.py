"""The cam stage at the library level: the point bearing, a solve that fails,
and the tangent-point retreat report."""

import numpy as np
import pytest

from optdesign.cam.run import cam_spec, run_cam
from optdesign.cam.smoothing import certify, polar_to_xy
from optdesign.cam.transcription import retreat_nodes
from optdesign.errors import SolveFailed
from optdesign.model import simulate
from optdesign.report.cam_report import summary


def small(problem, **solver):
    cam = problem.cam.model_copy(update={"harmonics": 3, "march_steps": 60})
    return problem.model_copy(update={"cam": cam, "solver": problem.solver.model_copy(update=solver)})


@pytest.fixture(scope="module")
def point_bearing(ye2023):
    from optdesign.model import Design

    problem = small(ye2023)
    design = Design(**problem.design.model_dump())
    spec = cam_spec(problem, design, nodes=48, point_bearing=True)
    return run_cam(problem, design, spec)


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_point_bearing_cam_works_on_r3_zero(point_bearing, table2):
    o = point_bearing
    assert o.spec.point_bearing and o.design.r3 == 0.0 and o.design.r0 == table2.r0
    # The circle is judged with the point bearing: stroke 2 r0 / r1 exactly.
    assert o.circle.stroke_left == pytest.approx(2 * 1.7 / 1.2, abs=1e-11)
    assert o.circle.stuck_slack_peak == pytest.approx(simulate(table2.with_(r3=0.0)).stuck_slack_peak, abs=2.5e-7)
    # The transcription beats the circle at the circle's stroke (within the spec's 0.5 deg).
    assert o.transcription.stuck_slack_peak < 0.5 * o.circle.stuck_slack_peak
    assert abs(np.degrees(o.transcription.stroke_left - o.circle.stroke_left)) <= 0.5 + 0.1  # nodes 7.5 deg apart


def test_retreat_nodes_are_where_contact_and_roller_turn_the_same_way():
    """Hand-made nodes: the roller swings as sin, the contact (roller frame)
    runs against it, except at nodes 10-12, where it runs with it."""
    N = 60
    alpha = 2 * np.pi * np.arange(N) / N
    theta = 0.5 * np.sin(alpha)
    contact = -0.3 * np.sin(alpha)
    contact[10:13] = 0.3 * np.sin(alpha[10:13]) + 0.2  # same sense as theta there
    plain = -0.3 * np.sin(alpha)
    assert retreat_nodes(np.vstack([theta, plain + theta, plain + theta - 0.4])) == []
    X = np.vstack([theta, contact + theta, contact + theta - 0.4])
    got = retreat_nodes(X)  # central differences: the ends of the stretch blur by a node
    assert {10, 11} <= set(got) <= set(range(9, 14)), got


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_summary_reports_the_retreat_at_its_crank_angles(point_bearing):
    o = point_bearing
    prof = o.solution.profile
    phi = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    rho = prof.h(phi)  # any convex outline will do for the certificate here
    s = summary(o, "transcription", "baseline", certify(*polar_to_xy(rho)))
    r = s["retreat"]
    assert r["nodes"] == len(o.solution.retreat_nodes)
    assert r["crank_deg"] == pytest.approx([360.0 * i / o.spec.nodes for i in o.solution.retreat_nodes], abs=1e-12)
    assert 0 <= r["stuck_slack_there_um"] <= 1e3 * o.transcription.stuck_slack_peak + 1e-9
    assert s["point_bearing"] is True and s["design"]["r3"] == 0.0
    assert s["march_steps_missing_the_ellipse"] == o.march_misses


def test_a_cam_solve_that_fails_raises_solve_failed(ye2023, table2):
    problem = small(ye2023, max_iter=1)  # the cam gets 5 IPOPT iterations
    spec = cam_spec(problem, table2, nodes=48)
    with pytest.raises(SolveFailed, match="the cam transcription did not converge"):
        run_cam(problem, table2, spec)
