"""The package's layers hold: no import cycle, and no import from a lower
layer to a higher one, by the layer table in README.md's "## Layout".

Every ``import`` and ``from ... import`` of every module counts, at the top
level and inside functions (an import moved into a function still runs, and
still makes the cycle it was moved there to hide). A module's layer is the
table's row that names its first component below ``optdesign`` (``design/``
holds optdesign.design.*, ``errors`` optdesign.errors, ``__init__`` the
package itself); a trailing ``/`` marks a package. Names listed but absent are
fine; a module the table does not place fails.
"""

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "optdesign"

# Edges (importer, imported) still to be removed by the branch that owns the
# importer; each is exempt from both checks until then. Empty: none left.
KNOWN: set[tuple[str, str]] = set()


def layer_table(readme: str) -> dict[str, int]:
    """{first component: layer} from the "## Layout" section's table."""
    section = re.search(r"^## Layout\n(.*?)(?=^## |\Z)", readme, re.S | re.M)
    assert section, "README.md has no '## Layout' section"
    layers = {}
    for line in section.group(1).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.lstrip().startswith("|") and len(cells) >= 2 and cells[0].isdigit():
            for name in re.findall(r"`([^`]+)`", cells[1]):
                layers[name.rstrip("/")] = int(cells[0])
    assert layers, "README.md's Layout section has no layer table"
    return layers


def modules() -> dict[str, Path]:
    """{dotted name: file} of every module of the package."""
    out = {}
    for f in sorted(PACKAGE.rglob("*.py")):
        parts = list(f.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


def imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The package's modules that ``name`` imports anywhere in its file."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]

    def nearest(target: str) -> str | None:  # the module a dotted name resolves to
        while target and target not in known:
            target = target.rpartition(".")[0]
        return target or None

    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        else:
            continue
        for t in targets:
            if t == "optdesign" or t.startswith("optdesign."):
                m = nearest(t)
                if m is not None and m != name:
                    out.add(m)
    return out


def graph() -> dict[str, set[str]]:
    mods = modules()
    return {m: {t for t in imports(m, f, set(mods)) if (m, t) not in KNOWN} for m, f in mods.items()}


def layer_of(module: str, layers: dict[str, int]) -> int | None:
    parts = module.split(".")
    return layers.get(parts[1] if len(parts) > 1 else "__init__")


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(g.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


def layers() -> dict[str, int]:
    return layer_table((ROOT / "README.md").read_text())


def test_every_module_has_a_layer():
    table = layers()
    missing = sorted(m for m in modules() if layer_of(m, table) is None)
    assert not missing, f"modules README's Layout table does not place: {', '.join(missing)}"


def test_no_import_cycle():
    found = cycles(graph())
    assert not found, "import cycles: " + "; ".join(" <-> ".join(c) for c in found)


def test_no_import_from_a_lower_layer_to_a_higher_one():
    table = layers()
    up = [
        f"{m} (layer {layer_of(m, table)}) imports {t} (layer {layer_of(t, table)})"
        for m, targets in sorted(graph().items())
        for t in sorted(targets)
        if None not in (layer_of(m, table), layer_of(t, table)) and layer_of(t, table) > layer_of(m, table)
    ]
    assert not up, "imports against the layer order:\n" + "\n".join(up)


def test_known_edges_are_still_there():
    """An edge removed from the code leaves KNOWN too, so the list only shrinks."""
    mods = modules()
    gone = sorted(e for e in KNOWN if e[0] not in mods or e[1] not in imports(e[0], mods[e[0]], set(mods)))
    assert not gone, f"KNOWN lists edges the code no longer has: {gone}"


def test_the_checks_see_function_level_and_relative_imports(tmp_path):
    """The parser resolves relative imports and reads imports inside functions."""
    f = tmp_path / "search.py"
    f.write_text("from ..model import simulate\nfrom . import nlp\n\ndef g():\n    from ..report.style import save\n")
    known = {"optdesign.model", "optdesign.design.nlp", "optdesign.design.search", "optdesign.report.style"}
    assert imports("optdesign.design.search", f, known) == {"optdesign.model", "optdesign.design.nlp",
                                                            "optdesign.report.style"}
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
