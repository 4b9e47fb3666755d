"""optdesign: design of string-based flapping-wing drive mechanisms.

The public API, for notebooks and scripts (each name loads on first use, so
``import optdesign`` stays light and never touches matplotlib's backend)::

    import optdesign as od
    problem = od.with_settings(od.load_problem("problems/ye2023.yaml"), solver={"starts": 2})
    k = od.simulate(problem)                  # kinematics of the baseline
    study = od.Study(problem)                 # each result below made once, then kept
    o = study.outcome                         # design search, judged by the exact model
    cam = study.cam("optimum")                # the cam stage, with its stroke verdict
    loads = study.loads("optimum", "cam")     # tension, torque and current over a turn, on that cam
    y = study.yields("optimum")               # Monte Carlo yield under the tolerances
    with od.using(od.Options(verbose=True)):  # solver logs for the block
        od.optimize(problem)
    fig = od.plot_kinematics(k)               # a matplotlib Figure
"""

import sys
import types

__version__ = "0.1.0"

_EXPORTS = {
    "load_problem": "optdesign.problem",
    "parse_problem": "optdesign.problem",
    "Problem": "optdesign.problem",
    "Design": "optdesign.model",
    "Kinematics": "optdesign.model",
    "simulate": "optdesign.pipeline",
    "sweep": "optdesign.pipeline",
    "Study": "optdesign.pipeline",
    "optimize": "optdesign.pipeline",
    "design_search": "optdesign.pipeline",
    "synthesise_cam": "optdesign.pipeline",
    "with_settings": "optdesign.pipeline",
    "run_all": "optdesign.pipeline",
    "plot_kinematics": "optdesign.pipeline",
    "loads": "optdesign.pipeline",
    "yield_of": "optdesign.pipeline",
    "animate": "optdesign.pipeline",
    "codesign": "optdesign.pipeline",  # optdesign.codesign (issue 13) through the pipeline's stage
    "Options": "optdesign.options",
    "using": "optdesign.options",
    "OutputDir": "optdesign.output",
    "OBJECTIVES": "optdesign.design.objectives",
    "UserError": "optdesign.errors",
    "SolveFailed": "optdesign.errors",
    "NumericalError": "optdesign.errors",
    "GeometryError": "optdesign.model",
    "ModelValidityError": "optdesign.model",
}
__all__ = ["__version__", *_EXPORTS]


def __getattr__(name):
    if name in _EXPORTS:
        import importlib

        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'optdesign' has no attribute {name!r}")


def __dir__():
    return sorted(__all__)


def _stage(name: str) -> property:
    """``od.loads`` and ``od.codesign`` are the stages (functions), although
    subpackages of the same name exist: importing ``optdesign.loads.run``
    binds the subpackage here, which the property ignores (the subpackage
    stays importable by its full name, from sys.modules)."""

    def get(module):
        import importlib

        return getattr(importlib.import_module(_EXPORTS[name]), name)

    return property(get, lambda module, value: None)


class _API(types.ModuleType):
    loads = _stage("loads")
    codesign = _stage("codesign")


sys.modules[__name__].__class__ = _API
