"""Solver plumbing shared by the design search and the cam synthesis."""

from .opti import Opti, OptiSolution, Violation, what_broke
from .result import SolveResult

__all__ = ["Opti", "OptiSolution", "SolveResult", "Violation", "what_broke"]
