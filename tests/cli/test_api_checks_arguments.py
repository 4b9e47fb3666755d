"""The Python API checks its arguments as the CLI does, by the same limits
(issue 27 items 11-13)."""

import numpy as np
import pytest

import optdesign as od
from optdesign.errors import UserError
from tests.conftest import PROBLEMS

YE = PROBLEMS / "ye2023.yaml"


@pytest.fixture(scope="module")
def ye():
    return od.load_problem(YE)


def _import_every_module():
    """Every optdesign module, so that none is first imported below while simulate, nlpsol or
    default_rng are patched: `from ..model import simulate` there kept the stand-in for the rest
    of the worker's tests (cam/run.py, first imported by the synthesise_cam case)."""
    import importlib
    import pkgutil

    for m in pkgutil.walk_packages(od.__path__, "optdesign."):
        if not m.name.endswith("__main__"):
            importlib.import_module(m.name)


@pytest.mark.parametrize("call, message", [
    (lambda p: od.yield_of(p, "baseline", samples=10**9), "samples: must be between 100 and 1000000, got 1000000000"),
    (lambda p: od.yield_of(p, "baseline", samples=-1), "samples: must be between 100 and 1000000, got -1"),
    (lambda p: od.yield_of(p, "baseline", samples=1.5), "samples: must be an integer, got 1.5"),
    (lambda p: od.yield_of(p, "baseline", samples=0), "samples: must be between 100"),  # was the default, silently
    (lambda p: od.yield_of(p, "baseline", samples="200"), "samples: must be a number, got '200'"),
    (lambda p: od.codesign(p, samples=-5), "samples: must be between 100 and 100000, got -5"),
    (lambda p: od.codesign(p, samples=10**6), "samples: must be between 100 and 100000"),  # 35 CPU-minutes
    (lambda p: od.loads(None), "problem: expected a Problem (optdesign.load_problem(path)), got NoneType"),
    (lambda p: od.loads(p, frequency=1e6), "frequency: must be between 0.5 and 100 Hz"),
    (lambda p: od.simulate(p, points=10**9), "points: must be between 8 and 100000"),
    (lambda p: od.synthesise_cam(p, nodes=101), "nodes: must be even, got 101"),
    (lambda p: od.with_settings("problems/ye2023.yaml"), "problem: expected a Problem"),
])
def test_the_api_refuses_what_the_cli_refuses_before_any_work(ye, call, message, monkeypatch):
    # nothing made first (codesign's cam, 59.6 GiB of samples): every result a
    # Study keeps, every IPOPT solve, Monte Carlo draw and simulation raises
    # (was a 2 s wall-clock bound, which a first run's imports could miss)
    import casadi

    import optdesign.model
    from optdesign.pipeline.study import Study

    _import_every_module()  # one first imported while patched would keep `work` under its own name

    def work(*args, **kwargs):
        raise AssertionError("work began before the arguments were checked")

    for owner, name in [(Study, "_keep"), (casadi, "nlpsol"), (np.random, "default_rng"),
                        (optdesign.model, "simulate")]:
        monkeypatch.setattr(owner, name, work)
    with pytest.raises(UserError, match="^" + message.replace("(", r"\(").replace(")", r"\)")):
        call(ye)


def test_with_settings_takes_a_field_by_its_alias_on_a_file_that_sets_it(ye):
    """Issue 27 item 12: tolerances={'yield': 0.9} failed with 'tolerances.target_yield: unknown key'."""
    assert "target_yield" in ye.tolerances.model_fields_set  # ye2023.yaml sets tolerances.yield
    assert od.with_settings(ye, tolerances={"yield": 0.9}).tolerances.target_yield == 0.9
    assert od.with_settings(ye, tolerances={"target_yield": 0.8}).tolerances.target_yield == 0.8
