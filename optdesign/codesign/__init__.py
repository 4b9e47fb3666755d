"""The robust co-design of geometry and cam (issue 13): ``codesign(problem)``
returns a CodesignResult; its writer is ``optdesign.report.codesign_report.write_codesign``
(the report layer sits above this one)."""

from .run import CodesignResult, Route, codesign

__all__ = ["CodesignResult", "Route", "codesign"]
