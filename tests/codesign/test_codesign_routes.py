"""The co-design stage's routes and failures, with its cams (a Study's
made_cam: the cam stage's cam of each design) given by stand-ins: which cam
each route asks for, and what a cam's failure leaves (one message, the other
routes standing). The NLP and the Monte Carlo run for real (3 s)."""

import numpy as np

from optdesign.codesign import codesign
from optdesign.errors import SolveFailed
from optdesign.geometry.support import FourierSupport
from optdesign.model import Design
from tests.codesign.conftest import CIRCLE, ROBUST
from tests.conftest import TABLE2


def test_by_default_the_article_route_is_table_2_with_its_own_cam(small):
    asked = []

    def cam(which):  # a Study's made_cam: the cam stage's cam of the named design
        asked.append(which)
        return (ROBUST, CIRCLE) if which == "robust" else (Design(**TABLE2), FourierSupport(
            np.array([TABLE2["r1"], 0.0]), np.array([0.0, 0.0])))

    r = codesign(small, cam, samples=200)
    assert asked == ["robust", "baseline"]  # the sequential route's cam, then the article's: Table 2
    assert r.article.name == "article" and r.article.design == Design(**TABLE2) and r.article_failed is None
    assert r.sequential.design == ROBUST


def test_an_article_cam_that_fails_leaves_the_other_routes(small):
    def cam(which):
        if which == "baseline":
            raise SolveFailed("ye2023: the cam transcription did not converge (IPOPT Maximum_Iterations_Exceeded)")
        return ROBUST, CIRCLE

    r = codesign(small, cam, samples=200)
    assert r.article is None and "did not converge" in r.article_failed
    assert r.codesign is not None and r.sequential.design == ROBUST


def test_without_the_article_route_only_the_sequential_cam_is_asked_for(small):
    asked = []
    r = codesign(small, lambda which: asked.append(which) or (ROBUST, CIRCLE), samples=200, article=False)
    assert asked == ["robust"] and r.article is None and r.sequential.design == ROBUST
