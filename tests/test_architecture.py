"""The package's shape: no import cycles (function-level imports included), no module
importing another's private names, and module sizes a reader can take in."""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "hydrolab"


def modules() -> dict[str, Path]:
    out = {}
    for path in ROOT.rglob("*.py"):
        parts = path.relative_to(ROOT.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


MODULES = modules()


def _resolve(module: str, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    package = module if MODULES[module].name == "__init__.py" else module.rsplit(".", 1)[0]
    base = package.split(".")
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports(module: str) -> list[tuple[str, str]]:
    """(imported hydrolab module, imported name or "") for every import in the module,
    wherever it stands (module level or inside a function)."""
    tree = ast.parse(MODULES[module].read_text())
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, "") for a in node.names if a.name.startswith("hydrolab")]
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(module, node)
            if not target.startswith("hydrolab"):
                continue
            for a in node.names:
                sub = f"{target}.{a.name}"
                out.append((sub, "") if sub in MODULES else (target, a.name))
    return out


def graph() -> dict[str, set[str]]:
    g = {m: set() for m in MODULES}
    for m in MODULES:
        for target, _ in imports(m):
            while target not in MODULES and "." in target:
                target = target.rsplit(".", 1)[0]
            if target in MODULES and target != m:
                g[m].add(target)
    return g


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan's algorithm)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v), on.add(v)
        for w in g[v]:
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
    for v in g:
        if v not in index:
            visit(v)
    return out


def test_no_import_cycles():
    g = graph()
    # a package's __init__ imports its submodules by design; a submodule importing its own
    # package's __init__ would close a loop, and is refused like any other cycle
    assert cycles(g) == []


def test_the_cycle_check_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == [["a", "b", "c"]]


def test_no_module_imports_another_modules_private_names():
    bad = [(m, target, name) for m in MODULES for target, name in imports(m)
           if name.startswith("_") and not name.startswith("__")]
    assert bad == []


#: the layers, in the order the data flow (the tree of docs/architecture.md): a module may import its own
#: layer and the layers before it, never one after
LAYERS = ["errors", "sizes", "allocator", "model", "fem", "mesh", "problem", "solve", "post", "io", "verify", "course", "sweep", "derive",
          "cli"]


def layer(module: str) -> int:
    parts = module.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 1 else -1      # hydrolab/__init__: the top


def test_layers_import_only_their_own_or_earlier_layers():
    g = graph()
    bad = [(m, t) for m in g for t in g[m] if layer(m) >= 0 and layer(t) > layer(m)]
    assert bad == []


@pytest.mark.parametrize("name", sorted(m for m in MODULES if not m.split(".")[-1].startswith("generated")))
def test_modules_stay_small(name):
    """Under ~300 lines (the generated kernels excepted)."""
    assert len(MODULES[name].read_text().splitlines()) <= 320


#: the layers that must not name an element: an element's facts live in its own file
#: (``fem/elements/<name>.py``) and its registry; ``verify`` and ``course`` choose elements
#: for their cases (uses, not facts), and a function's default argument is a choice too
ELEMENT_FREE = ("errors", "sizes", "model", "fem", "mesh", "problem", "solve", "post", "io",
                "sweep", "derive", "cli")


def _element_names() -> set:
    from hydrolab.fem.elements import ELEMENTS
    names = set()
    for el in ELEMENTS.values():
        if el.dim > 0:
            names |= {el.name, el.meshio, el.xdmf}
    # meshio's "line", "quad", "triangle" are also the reference shapes (and a scene's line
    # geometry): a shape is not an element
    return names - {""} - {el.reference for el in ELEMENTS.values()}


def _named_elements(path: Path, names: set) -> list:
    """(line, string) of every string constant in ``path`` equal to an element's name, meshio
    name or XDMF name, outside docstrings and function defaults."""
    tree = ast.parse(path.read_text())
    allowed = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Module)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                allowed.add(id(body[0].value))
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            allowed |= {id(d) for d in node.args.defaults + node.args.kw_defaults if d is not None}
    return [(n.lineno, n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and n.value in names
            and id(n) not in allowed]


def test_nothing_outside_an_elements_file_names_an_element():
    names = _element_names()
    found = {}
    for layer in ELEMENT_FREE:
        paths = [ROOT / f"{layer}.py"] if (ROOT / f"{layer}.py").exists() else \
            sorted((ROOT / layer).rglob("*.py"))
        for path in paths:
            if "elements" in path.relative_to(ROOT).parts:
                continue
            hits = _named_elements(path, names)
            if hits:
                found[str(path.relative_to(ROOT))] = hits
    assert not found, found


def test_the_element_rule_sees_a_name(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text('"""doc "q4"."""\n\ndef f(e="q4"):\n    """"q9"."""\n    return e == "t6"\n')
    assert _named_elements(bad, _element_names()) == [(5, "t6")]
