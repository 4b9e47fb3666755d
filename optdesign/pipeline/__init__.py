"""The pipeline: stages as library functions (``stages``) over one
``Study`` per problem (``study``), run-all
(``run_all``) and the tables of what each command writes and keeps
(``outputs``). Layer 10: it may import every layer below it."""

from .outputs import KEEPS, MARKERS, UNITS, WRITES, default_folder, failing_with_record, owns, results_folder
from .runall import STAGE_NAMES, STEPS, Run, Step, run_all, run_problem, steps_named
from .stages import (
    DEFAULT_SIMULATE_POINTS,
    DEFAULT_SWEEP_POINTS,
    AnimationResult,
    CamResult,
    animate,
    codesign,
    design_search,
    loads,
    optimize,
    plot_kinematics,
    simulate,
    sweep,
    synthesise_cam,
    with_settings,
    yield_of,
)
from .study import Study

__all__ = [
    "KEEPS", "MARKERS", "UNITS", "WRITES", "default_folder", "failing_with_record", "owns", "results_folder",
    "STAGE_NAMES", "STEPS", "Run", "Step", "run_all", "run_problem", "steps_named",
    "DEFAULT_SIMULATE_POINTS", "DEFAULT_SWEEP_POINTS", "AnimationResult", "CamResult", "animate", "codesign",
    "Study", "design_search", "loads", "optimize", "plot_kinematics", "simulate", "sweep", "synthesise_cam",
    "with_settings", "yield_of",
]
