"""The co-design tests' shared stand-ins: ye2023's robust geometry (as committed
before issue 13, results/ye2023/design.json), the circle of its r1 as a cam, and ye2023 at a 48-node
co-design NLP (function-scoped: mutmut credits a module fixture's calls to
its first reader only)."""

import numpy as np
import pytest

from optdesign.geometry.support import FourierSupport
from optdesign.model import Design
from optdesign.problem.load import load_problem
from tests.conftest import PROBLEMS

ROBUST = Design(r0=1.5173189918877776, r1=1.0654526048258965, r3=2.216351076212769, d=11.41821746337095, L=34.7)
CIRCLE = FourierSupport(np.array([ROBUST.r1, 0.0]), np.array([0.0, 0.0]))  # a cam that is the circle r1


@pytest.fixture
def small():
    pr = load_problem(PROBLEMS / "ye2023.yaml", {})
    return pr.model_copy(update={"robust": pr.robust.model_copy(update={"nodes": 48})})
