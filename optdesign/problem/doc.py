"""The field table of docs/problem-file.md, generated from the schema so the
two agree (a test keeps it current). ``python -m optdesign.problem.doc``
rewrites the table in that file, between its BEGIN and END lines."""

import typing
from pathlib import Path

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from .schema import Problem

BEGIN = "<!-- fields:begin (generated: python -m optdesign.problem.doc) -->"
END = "<!-- fields:end -->"
DOC = Path(__file__).resolve().parents[2] / "docs" / "problem-file.md"


def _model_of(annotation):
    for t in (annotation, *typing.get_args(annotation)):
        if isinstance(t, type) and issubclass(t, BaseModel):
            return t
    return None


def _default(field) -> str:
    if field.is_required():
        return "required"
    if field.default_factory is not None:
        return f"`{field.default_factory()!r}`".replace("'", "")
    if field.default is PydanticUndefined or isinstance(field.default, BaseModel):
        return ""
    return f"`{field.default}`" if field.default is not None else "none"


def rows(model=Problem, prefix=""):
    for name, field in model.model_fields.items():
        path = prefix + (field.alias or name)  # the key a problem file uses
        sub = _model_of(field.annotation)
        doc = (sub.__doc__ or "").strip().splitlines() if sub else []
        desc = field.description or (doc[0] if doc else "")
        yield f"| `{path}` | {_default(field)} | {desc} |"
        if sub:
            yield from rows(sub, path + ".")


def table() -> str:
    return "\n".join([BEGIN, "| field | default | meaning [unit] |", "|---|---|---|", *rows(), END])


def write(path: Path = DOC) -> None:
    """Replace the table in ``path`` (from BEGIN to END) by the generated one."""
    text = path.read_text(encoding="utf-8")
    head, rest = text.split(BEGIN, 1)
    path.write_text(head + table() + rest.split(END, 1)[1], encoding="utf-8")


if __name__ == "__main__":
    write()
