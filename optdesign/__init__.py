"""optdesign: design of string-based flapping-wing drive mechanisms.

The public API, for notebooks and scripts (each name loads on first use, so
``import optdesign`` stays light and never touches matplotlib's backend)::

    import optdesign as od
    problem = od.with_settings(od.load_problem("problems/ye2023.yaml"), solver={"starts": 2})
    k = od.simulate(problem)                  # kinematics of the baseline
    o = od.optimize(problem)                  # design search, judged by the exact model
    cam = od.synthesise_cam(problem, "optimum", o)
    fig = od.plot_kinematics(k)               # a matplotlib Figure
"""

__version__ = "0.1.0"

_EXPORTS = {
    "load_problem": "optdesign.problem",
    "parse_problem": "optdesign.problem",
    "Problem": "optdesign.problem",
    "Design": "optdesign.model",
    "Kinematics": "optdesign.model",
    "simulate": "optdesign.pipeline",
    "sweep": "optdesign.pipeline",
    "optimize": "optdesign.pipeline",
    "design_search": "optdesign.pipeline",
    "synthesise_cam": "optdesign.pipeline",
    "with_settings": "optdesign.pipeline",
    "run_all": "optdesign.pipeline",
    "plot_kinematics": "optdesign.pipeline",
    "OutputDir": "optdesign.report.output",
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
