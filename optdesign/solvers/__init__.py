"""The one solver path: every NLP of the package is solved here, with one set
of IPOPT options (``ipopt_options``), one result header (``Header``) and one
Ctrl-C guard (``interrupts_raised``); the design search and the cam on
``Opti``, the loads collocation on ``ParametricNLP``; the collocation pieces
they share in ``collocation``."""

from .ipopt import Header, interrupts_raised, ipopt_options
from .opti import DERIVATIVES, Opti, OptiSolution, Violation, what_broke
from .parametric import ParametricNLP, ParametricSolution
from .result import SolveResult

__all__ = ["DERIVATIVES", "Header", "Opti", "OptiSolution", "ParametricNLP", "ParametricSolution", "SolveResult",
           "Violation", "interrupts_raised", "ipopt_options", "what_broke"]
