"""Errors the CLI turns into one line and an exit status, never a traceback."""


class UserError(Exception):
    """Bad input: a malformed problem file, bad option, impossible geometry."""

    exit_code = 2


class SolveFailed(Exception):
    """A solver did not reach a feasible optimum; the message lists why."""

    exit_code = 3


class NumericalError(SolveFailed, ValueError):
    """A number a solver needs came out NaN or infinite; the message names it."""
