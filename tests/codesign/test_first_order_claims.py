"""Issue 27: the co-design claims no test could fail (docs/methods.md, "Co-design").

- the first-order p95 is mean + the ONE-sided 95th percentile, z = 1.645 (not 1.96);
- the back-off gives each of four tails (two wings, two ends of a band) a
  quarter of the failure budget: k = z(1 - (1 - yield) / 4);
- the keep rule compares the Monte Carlo yield AND its p95 stuck/slack.

The NLP is built (0.4 s) at a circle's warm start, where the circle's own
first order (design.propagation, design.yield_: exact CasADi gradients of
the closure model) is an independent judge of its sigmas. Expected numbers
come from the normal table and the model notes, not from the code under test.
"""

from types import SimpleNamespace

import numpy as np
import pytest

from optdesign.codesign import nlp as codesign_nlp
from optdesign.codesign.run import Route, better
from optdesign.design.propagation import first_order
from optdesign.design.yield_ import peak_first_order
from optdesign.problem.load import load_problem
from tests.codesign.conftest import CIRCLE, ROBUST
from tests.conftest import PROBLEMS

Z95 = 1.644854  # normal table: P(Z <= z) = 0.95
Z975 = 1.959964  # P(Z <= z) = 0.975
Z995 = 2.575829  # P(Z <= z) = 0.995
Z95_OF_UNIFORM = 0.45  # U(0, 1): its 95th percentile 0.95 less its mean 0.5



def variant(precision_deg=0.0, target_yield=None):
    pr = load_problem(PROBLEMS / "ye2023.yaml", {})
    tol = pr.tolerances
    tol = tol.model_copy(update={"assembly": tol.assembly.model_copy(update={"precision_deg": precision_deg}),
                                 **({} if target_yield is None else {"target_yield": target_yield})})
    return pr.model_copy(update={"tolerances": tol, "robust": pr.robust.model_copy(update={"nodes": 72})})


def at_start(nl, expr):
    """An NLP expression at its warm start (no solve)."""
    return float(np.asarray(nl.opti.value(expr, nl.opti.initial())).ravel()[0])


def named_at_start(nl):
    return {c.name: np.asarray(nl.opti.value(c.expr, nl.opti.initial())).ravel() for c in nl.opti.named}


def built(precision_deg=0.0, target_yield=None):
    """The NLP at the circle's warm start (0.4 s; built in each test that reads it, so that mutmut's
    coverage, which sees a fixture's calls in its first reader only, runs every reader)."""
    return codesign_nlp.build(variant(precision_deg, target_yield), ROBUST, CIRCLE)


# --- the first-order p95's quantile --------------------------------------------------

def test_first_order_p95_is_mean_plus_one_sided_z_sigma():
    fo = peak_first_order(variant(0.0), ROBUST)
    assert fo["sigma_um"] > 1.0
    assert fo["p95_um"] - fo["nominal_um"] == pytest.approx(Z95 * fo["sigma_um"], rel=1e-5)


def test_first_order_p95_adds_the_phase_swing_of_2_r1_P():
    fo = peak_first_order(variant(1.0), ROBUST)
    swing = 1e3 * 2 * ROBUST.r1 * np.pi / 180  # um: the circle's lever arm times 1 deg (model notes, section 8)
    want = fo["nominal_um"] + swing / 2 + np.hypot(Z95 * fo["sigma_um"], Z95_OF_UNIFORM * swing)
    assert fo["phase_swing_um"] == pytest.approx(swing, rel=1e-9)
    assert fo["p95_um"] == pytest.approx(want, rel=1e-6)


def test_nlp_sigmas_at_a_circle_are_the_circles_first_order():
    nl = built()
    fo = first_order(variant(0.0), ROBUST)
    # the stroke: the vertex of the nodes' parabolas against the exact extremes (72 nodes: 0.05 %)
    assert np.degrees(at_start(nl, nl.sigma_stroke)) == pytest.approx(fo["stroke"]["sigma"], rel=2e-3)
    # the peak: w (S_hi - S_lo) / 2 to first order, independent left and right parts
    assert at_start(nl, nl.sigma_peak) == pytest.approx(peak_first_order(variant(0.0), ROBUST)["sigma_um"], rel=0.02)


@pytest.mark.parametrize("precision_deg", [0.0, 1.0])
def test_nlp_objective_is_the_one_sided_p95(precision_deg):
    """At a circle's warm start the smoothing term (no harmonics) and L's
    regularisation (L at its start) vanish: the objective is p95 / 100 um."""
    nl = built(precision_deg)
    z, sigma = at_start(nl, nl.z), at_start(nl, nl.sigma_peak)
    swing = 1e3 * 2 * ROBUST.r1 * np.radians(precision_deg)
    want = z + swing / 2 + np.hypot(Z95 * sigma, Z95_OF_UNIFORM * swing) if swing else z + Z95 * sigma
    assert 100 * at_start(nl, nl.opti.f) == pytest.approx(want, rel=1e-6)


# --- the back-off: a quarter of the failure budget per tail ------------------------------

def test_backoff_gives_each_tail_a_quarter_of_the_failure_budget():
    assert codesign_nlp.backoff_k(0.9) == pytest.approx(Z975, abs=1e-6)  # 0.1 / 4 = 0.025 per tail
    assert codesign_nlp.backoff_k(0.98) == pytest.approx(Z995, abs=1e-6)  # 0.02 / 4 = 0.005


def test_every_backed_off_rule_moves_by_k_sigma():
    """Between target yields 0.95 and 0.8 every backed-off row moves by
    (k(0.95) - k(0.8)) times the rule's own first-order sigma, the stroke's band too."""
    k = {0.95: 2.241403, 0.8: 1.644854}  # z(1 - 0.05/4) = z(0.9875), z(1 - 0.2/4) = z(0.95)
    g95, g80 = named_at_start(built()), named_at_start(built(0.0, 0.8))
    sig = first_order(variant(0.0), ROBUST)["sigma"]  # each rule's sigma in its own units (degrees for strokes)
    moved = {name: float((g80[name] - g95[name])[0]) / (k[0.95] - k[0.8]) for name in g95 if name.endswith("_backed_off")}
    assert set(moved) >= {"wingtip_clearance_backed_off", "span_backed_off", "stroke_min_backed_off"}
    for name, m in moved.items():
        assert m == pytest.approx(sig[name.removesuffix("_backed_off")], rel=3e-3), name
    band = float((g80["stroke_window"] - g95["stroke_window"])[0]) / (k[0.95] - k[0.8])
    assert band == pytest.approx(sig["stroke_min"], rel=3e-3)


# --- the keep rule: the Monte Carlo's yield and its p95, both -------------------------------

def route(yield_, p95, nominal=15.0, p99=None, samples=1000):
    """A route whose Monte Carlo gives these figures (the keep rule reads no other)."""
    figures = lambda nom: {"nominal": nom, "p50": 0.8 * p95, "p95": p95, "p99": p95 + 5 if p99 is None else p99}  # noqa: E731
    mc = SimpleNamespace(value=yield_, samples=samples, stuck_slack_um=figures)
    return Route("codesign", ROBUST, CIRCLE, nominal, 160.0, mc)


@pytest.mark.parametrize("cand, seq, kept", [
    ((0.95, 20.0), (0.95, 21.0), True),  # the same yield, a smaller p95
    ((0.95, 21.0), (0.95, 21.0), True),  # a tie keeps the co-design
    ((0.95, 21.0 * (1 + 1e-10)), (0.95, 21.0), True),  # within precision.TIE
    ((0.95, 21.001), (0.95, 21.0), False),  # a larger p95
    ((0.97, 21.5), (0.95, 21.0), False),  # a higher yield does not buy a larger p95 (both, no trade)
    ((0.949, 15.0), (0.95, 21.0), False),  # one build in 1000 fewer passes: a smaller p95 does not buy it
    ((0.9496, 21.0), (0.95, 21.0), True),  # within half a build of 1000
    ((0.9494, 21.0), (0.95, 21.0), False),  # beyond it
])
def test_keep_rule_needs_the_yield_and_the_p95(cand, seq, kept):
    assert better(route(*cand), route(*seq)) is kept


def test_keep_rule_reads_the_p95_not_the_nominal_or_the_p99():
    seq = route(0.95, 21.0, nominal=15.0, p99=30.0)
    assert not better(route(0.95, 22.0, nominal=10.0, p99=25.0), seq)
    assert better(route(0.95, 20.0, nominal=18.0, p99=35.0), seq)


@pytest.mark.parametrize("samples", [None, 720])
def test_the_profile_rows_at_a_circle_start(samples):
    """A circle: h = r1 and h' = h'' = 0 at every normal angle, so each shape row is known by hand:
    radius of curvature r1 (held above roc, with some room on the coarse grid), inner envelope
    h - r1/2, outer (0.995 (d - r0 - r3 - 0.1))^2 - r1^2; the warm start closes at every node."""
    nl = codesign_nlp.build(variant(), ROBUST, CIRCLE, samples=samples)
    rows = {c.name: c for c in nl.opti.named}
    value = {n: np.asarray(nl.opti.value(c.expr, nl.opti.initial())).ravel() for n, c in rows.items()}
    n = samples or 180
    r1, roc = ROBUST.r1, variant().manufacturing.min_radius_of_curvature
    assert value["radius_of_curvature"].shape == (n,) and np.allclose(value["radius_of_curvature"], r1, rtol=1e-12)
    lower = rows["radius_of_curvature"].lower
    assert (roc < lower <= 1.05 * roc) if samples is None else (lower == pytest.approx(1.001 * roc))
    inner = value["envelope_inner"]
    assert inner.shape == (n,)
    if samples is None:  # the coarse grid keeps room for the dips between its samples
        assert np.all(inner < 0.5 * r1) and np.all(inner > 0.499 * r1)
    else:
        assert np.allclose(inner, 0.5 * r1, rtol=1e-12)
    reach = ROBUST.d - ROBUST.r0 - ROBUST.r3 - 0.1  # 0.1 mm clear of the bearing (as the cam stage)
    assert np.allclose(value["envelope_outer"], (0.995 * reach) ** 2 - r1**2, rtol=1e-12)
    assert value["closure"].shape == (3 * 72,) and np.abs(value["closure"]).max() < 1e-9
    for side in ("stroke_window_lo", "stroke_window_hi"):
        assert value[side].shape == (72,) and value[side].min() == pytest.approx(0.0, abs=1e-12)
