"""Read a problem file; every way it can be wrong becomes one UserError line."""

import difflib
from pathlib import Path

import yaml
from pydantic import BaseModel, ValidationError

from ..errors import UserError
from ..model import Design, GeometryError
from .schema import Problem


def _allowed_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    """Field names valid at ``loc`` (the parent of an unknown key)."""
    for part in loc:
        field = model.model_fields.get(part) if isinstance(part, str) else None
        ann = getattr(field, "annotation", None) if field else None
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            model = ann
        else:
            return []
    return [f.alias or n for n, f in model.model_fields.items()]


def _describe(err: dict) -> str:
    loc = tuple(err["loc"])
    path = ".".join(str(p) for p in loc) or "<top level>"
    if err["type"] == "extra_forbidden":
        valid = _allowed_keys(Problem, loc[:-1])
        near = difflib.get_close_matches(str(loc[-1]), valid, n=1)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        return f"{path}: unknown key{hint} (valid: {', '.join(valid)})"
    if err["type"] == "missing":
        return f"{path}: required field is missing"
    got = err.get("input")
    shown = f" (got {got!r})" if not isinstance(got, (dict, list)) else ""
    return f"{path}: {err['msg']}{shown}"


def parse_problem(data, source: str = "<problem>") -> Problem:
    if not isinstance(data, dict):
        kind = type(data).__name__ if data is not None else "empty"
        raise UserError(f"{source}: top level must be a mapping of keys, got {kind}")
    try:
        problem = Problem.model_validate(data)
    except ValidationError as exc:
        # A typo shows as an unknown key plus a missing one: name the typo.
        errors = sorted(exc.errors(), key=lambda e: e["type"] != "extra_forbidden")
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise UserError(f"{source}: {_describe(errors[0])}{more}") from None
    for path, message in cross_field_problems(problem):
        raise UserError(f"{source}: {path}: {message}")
    try:
        design_of(problem)
    except GeometryError as exc:
        raise UserError(f"{source}: design: {exc}") from None
    return problem


def cross_field_problems(problem: Problem):
    """(field path, message) for rules that tie one section to another."""
    explicit = problem.bounds.model_fields_set if "bounds" in problem.model_fields_set else ()
    for name in explicit:
        b = getattr(problem.bounds, name)
        v = getattr(problem.design, name)
        if not b.lower <= v <= b.upper:
            yield f"design.{name}", f"baseline {v:g} lies outside bounds.{name} [{b.lower:g}, {b.upper:g}]"
    for i, (x, y) in enumerate(problem.plots):
        if x == y:
            yield f"plots.{i}", f"pair ({x}, {y}) needs two different variables"


def load_problem(path, overrides: dict | None = None) -> Problem:
    """Load and validate ``path``; ``overrides`` replace design fields."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise UserError(f"{path}: cannot read problem file: {reason}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = getattr(exc, "problem", None) or "invalid YAML"
        raise UserError(f"{path}: YAML syntax error{where}: {what}") from None
    if overrides and isinstance(data, dict) and isinstance(data.get("design"), dict):
        data = {**data, "design": {**data["design"], **overrides}}
    return parse_problem(data, str(path))


def design_of(problem: Problem) -> Design:
    return Design(**problem.design.model_dump())


def parse_overrides(items: list[str] | None) -> dict:
    """``["r0=1.7", "d=10"]`` -> {"r0": 1.7, "d": 10.0}."""
    from ..model import PARAMS

    out = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or key not in PARAMS:
            raise UserError(f"--set {item!r}: expected NAME=VALUE with NAME in {', '.join(PARAMS)}")
        try:
            out[key] = float(value)
        except ValueError:
            raise UserError(f"--set {item!r}: {value!r} is not a number") from None
    return out
