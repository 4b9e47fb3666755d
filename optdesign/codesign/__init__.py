"""The robust co-design of geometry and cam (issue 13): ``codesign(problem)``
returns a CodesignResult; ``write_codesign(result, out)`` writes its folder."""

from .run import CodesignResult, Route, codesign
from .writer import write_codesign

__all__ = ["CodesignResult", "Route", "codesign", "write_codesign"]
