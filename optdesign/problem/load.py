"""Read a problem file; every way it can be wrong becomes one UserError line."""

import difflib
import re
from pathlib import Path
from typing import get_args, get_origin

import yaml
from pydantic import BaseModel, ValidationError

from .. import limits, precision
from ..errors import UserError
from ..model import PARAMS, Design, GeometryError
from .pitch import at_pitch
from .schema import CHOICES, Problem


class _Loader(yaml.SafeLoader):
    """SafeLoader that refuses a key given twice in one mapping (PyYAML keeps the last)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            if key_node.tag == _MERGE:  # '<<: *base': its keys are the defaults the node's own ones override
                continue
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, (str, int, float, bool)) and key in seen:
                m = key_node.start_mark
                raise UserError(f"duplicate key {key!r} at line {m.line + 1}, column {m.column + 1}")
            seen.add(key)
        return super().construct_mapping(node, deep)


# Scalars as YAML 1.2 (its core schema) reads them, as the JSON Schema that
# problem files name does; PyYAML reads YAML 1.1, where 5e-3 is text, 012 is
# octal (10), 1:30 is base 60 (90), 0b11 is 3, 1_0 is 10 and yes is true. Here
# 5e-3 is a number, 012 is twelve, 0o17 and 0x1F are octal and hex, only
# true/false are booleans, and 1:30, 0b11, 1_000, yes and 2001-12-14 are text
# (so the schema refuses them, one line). An explicit tag (!!int, !!float,
# !!bool) reads only what YAML 1.2 reads under it; !!timestamp is refused.
_INT, _FLOAT, _BOOL = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float", "tag:yaml.org,2002:bool"
_TIMESTAMP, _MERGE = "tag:yaml.org,2002:timestamp", "tag:yaml.org,2002:merge"
INT_12 = re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$")
FLOAT_12 = re.compile(
    r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$")
BOOL_12 = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")
_Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in (_INT, _FLOAT, _BOOL, _TIMESTAMP)]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(_INT, INT_12, list("-+0123456789"))
_Loader.add_implicit_resolver(_FLOAT, FLOAT_12, list("-+0123456789."))
_Loader.add_implicit_resolver(_BOOL, BOOL_12, list("tTfF"))


def _refused(node, text, what):
    return yaml.constructor.ConstructorError(None, None, f"{text!r} is not a YAML 1.2 {what}", node.start_mark)


def _scalar(loader, node) -> str:
    text = loader.construct_scalar(node)
    if not isinstance(text, str):
        raise yaml.constructor.ConstructorError(None, None, "expected a scalar", node.start_mark)
    return text


def _int(loader, node) -> int:
    text = _scalar(loader, node)
    if not INT_12.match(text):  # an explicit !!int on text YAML 1.2 does not read as one (0b11, 1_000)
        raise _refused(node, text, "integer")
    digits, sign = text.lstrip("+-"), -1 if text.startswith("-") else 1
    base = {"0o": 8, "0x": 16}.get(digits[:2], 10)
    return sign * int(digits[2:] if base != 10 else digits, base)


def _float(loader, node) -> float:
    text = _scalar(loader, node)
    if INT_12.match(text):
        return float(_int(loader, node))
    if not FLOAT_12.match(text):  # !!float abc, !!float '', !!float 1:30
        raise _refused(node, text, "float")
    return yaml.SafeLoader.construct_yaml_float(loader, node)


def _bool(loader, node) -> bool:
    text = _scalar(loader, node)
    if not BOOL_12.match(text):  # !!bool maybe, !!bool yes
        raise _refused(node, text, "boolean (true or false)")
    return text.lower() == "true"


def _timestamp(loader, node):
    raise _refused(node, loader.construct_scalar(node), "value a problem file reads (no !!timestamp)")


for _tag, _make in ((_INT, _int), (_FLOAT, _float), (_BOOL, _bool), (_TIMESTAMP, _timestamp)):
    _Loader.add_constructor(_tag, _make)

NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")  # what --set reads: no '1_7', 'nan', 'inf'


def _allowed_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    """Field names valid at ``loc`` (the parent of an unknown key; an element of a list of models too)."""
    for part in loc:
        if isinstance(part, int):  # an element of a list: its model was taken at the list's field
            continue
        field = model.model_fields.get(part)
        ann = getattr(field, "annotation", None) if field else None
        if get_origin(ann) is list:
            ann = get_args(ann)[0]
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
    if not loc and err["type"] == "value_error":  # a rule across sections: its message names the fields
        return err["msg"].removeprefix("Value error, ")
    got = err.get("input")
    shown = f" (got {got!r})" if not isinstance(got, (dict, list)) else ""
    return f"{path}: {err['msg']}{shown}"


def parse_problem(data, source: str = "<problem>", overrides: dict | None = None) -> Problem:
    """Validate ``data``; an error in a design field that ``overrides`` set
    (the --set option) names --set and the field."""
    if not isinstance(data, dict):
        kind = type(data).__name__ if data is not None else "empty"
        raise UserError(f"{source}: top level must be a mapping of keys, got {kind}")
    overrides = overrides or {}

    def set_by_option(loc: tuple) -> bool:
        return len(loc) > 1 and loc[0] == "design" and loc[1] in overrides

    try:
        problem = Problem.model_validate(data)
    except ValidationError as exc:
        # A typo shows as an unknown key plus a missing one: name the typo.
        errors = sorted(exc.errors(), key=lambda e: e["type"] != "extra_forbidden")
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        first, loc = _describe(errors[0]), tuple(errors[0]["loc"])
        if set_by_option(loc):
            first = first.removeprefix(".".join(map(str, loc)) + ": ")
            raise UserError(f"--set {loc[1]}: {first}{more} (problem {source})") from None
        raise UserError(f"{source}: {first}{more}") from None
    for path, message in cross_field_problems(problem):
        if set_by_option(tuple(path.split("."))):
            raise UserError(f"--set {path.split('.')[1]}: {message} (problem {source})")
        raise UserError(f"{source}: {path}: {message}")
    problem = at_pitch(problem, source)
    try:
        design_of(problem)
    except GeometryError as exc:
        given = f" (with --set {', '.join(overrides)})" if overrides else ""
        raise UserError(f"{source}{given}: design: {exc}") from None
    return problem


def cross_field_problems(problem: Problem):
    """(field path, message) for rules that tie one section to another."""
    explicit = problem.bounds.model_fields_set if "bounds" in problem.model_fields_set else ()
    for name in explicit:
        b = getattr(problem.bounds, name)
        v = getattr(problem.design, name)
        chosen = any(getattr(b, k) is not None for k in CHOICES)  # the baseline need not be one of the choices
        if not chosen and not b.lower <= v <= b.upper:
            yield f"design.{name}", f"baseline {v:g} lies outside bounds.{name} [{b.lower:g}, {b.upper:g}]"
    for path, nodes in (("cam.harmonics", problem.cam.nodes), ("robust.nodes", problem.robust.nodes)):
        try:
            limits.check_cam_memory(nodes, problem.cam.harmonics, path)
        except UserError as exc:
            yield path, str(exc).removeprefix(f"{path}: ")
    for i, (x, y) in enumerate(problem.plots):
        if x == y:
            yield f"plots.{i}", f"pair ({x}, {y}) needs two different variables"


def load_problem(path, overrides: dict | None = None) -> Problem:
    """Load and validate ``path``; ``overrides`` replace design fields."""
    path = Path(path)
    limits.check_input_file(path, "problem file")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise UserError(f"{path}: cannot read problem file: {reason}") from None
    try:
        data = yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader)
    except UserError as exc:
        raise UserError(f"{path}: {exc}") from None
    except RecursionError:
        raise UserError(f"{path}: YAML nested too deeply") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = getattr(exc, "problem", None) or "invalid YAML"
        kind = "value" if isinstance(exc, yaml.constructor.ConstructorError) else "syntax"
        raise UserError(f"{path}: YAML {kind} error{where}: {what}") from None
    except (ValueError, TypeError, KeyError, AttributeError, OverflowError) as exc:  # a constructor's own failure
        raise UserError(f"{path}: YAML value error: {exc}") from None
    if overrides and isinstance(data, dict) and isinstance(data.get("design"), dict):
        data = {**data, "design": {**data["design"], **overrides}}
    try:
        return parse_problem(data, str(path), overrides)
    except RecursionError:
        raise UserError(f"{path}: YAML nested too deeply") from None


def design_of(problem: Problem) -> Design:
    """The problem's design, its lengths at precision.SOLVED decimals (1e-9 mm)."""
    return Design(**{k: precision.solved(v) for k, v in problem.design.model_dump().items()})


def parse_overrides(items: list[str] | None) -> dict:
    """``["r0=1.7", "d=10"]`` -> {"r0": 1.7, "d": 10.0}."""
    out = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or key not in PARAMS:
            raise UserError(f"--set {item!r}: expected NAME=VALUE with NAME in {', '.join(PARAMS)}")
        if not NUMBER.fullmatch(value.strip()):
            raise UserError(f"--set {item!r}: {value!r} is not a number")
        if key in out:  # as duplicate YAML keys are refused
            raise UserError(f"--set {key}: given twice ({out[key]:g} and {value.strip()}); give each field once")
        out[key] = float(value)
    return out
