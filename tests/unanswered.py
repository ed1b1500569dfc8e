"""What the unanswered student version of a notebook can and cannot run, read from its source.

A code cell is read one top-level statement at a time (Python's ``symtable`` tells which
names a statement reads, module-level and inside its functions, and which it binds); a
statement's reads of names bound earlier in the same cell are its own.  Walking the cells in
order, :func:`unanswered` keeps the names the student version lacks: those an answer cell
binds in the instructor's notebook but not in the student's (nbgrader's stub stops at its
``raise NotImplementedError()``, and a function whose body is the stub raises when called),
and those an answer cell changes in place (``x[k] = ...``, ``x.attr = ...``, ``x.append(...)``).

Two faults follow, as :func:`unanswered` reports them:

* a cell outside the exercises that reads such a name fails (or runs on a changed value) in
  the student version: the course breaks before the student's first answer;
* an exercise's test cell (its visible part, the one the student has) that reads none of the
  names its own answer cell leaves so finds what it needs without that answer: nothing says
  it can fail.

This is the cheap half of what executing the student version shows (``make course``); it
misses what no source shows (a changed state through a call the cell's result is used from).
"""
from __future__ import annotations

import ast
import re
import symtable
from dataclasses import dataclass, field

STUB = "NotImplementedError"


def _source(text: str) -> str:
    """The cell as Python: IPython's line magics and shell escapes read as ``pass``."""
    return re.sub(r"(?m)^(\s*)[%!].*$", r"\1pass", text)


def _global_reads(table) -> set[str]:
    """Names ``table``'s nested scopes read from the module (at call time)."""
    out = set()
    for child in table.get_children():
        out |= {s.get_name() for s in child.get_symbols() if s.is_global() and s.is_referenced()}
        out |= _global_reads(child)
    return out


def _touched(node) -> set[str]:
    """Module names a statement changes in place: item and attribute stores, deletions of
    items, and method calls whose result is dropped (``x.append(...)``)."""
    out, todo = set(), [node]
    while todo:
        sub = todo.pop()
        if not isinstance(sub, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            todo.extend(ast.iter_child_nodes(sub))       # a function's body runs when called
        targets = []
        if isinstance(sub, (ast.Assign, ast.Delete)):
            targets = sub.targets
        elif isinstance(sub, (ast.AugAssign, ast.AnnAssign)):
            targets = [sub.target]
        elif isinstance(sub, ast.Expr) and isinstance(sub.value, ast.Call):
            targets = [sub.value.func]
        for t in targets:
            while isinstance(t, (ast.Attribute, ast.Subscript)):
                t = t.value
                if isinstance(t, ast.Name):
                    out.add(t.id)
    return out


@dataclass
class Statement:
    reads: set[str] = field(default_factory=set)
    binds: set[str] = field(default_factory=set)
    touches: set[str] = field(default_factory=set)
    stub: bool = False            # a top-level raise of the stub: the cell stops here
    stubs: set[str] = field(default_factory=set)   # functions whose body raises the stub


def statements(text: str) -> list[Statement]:
    """The top-level statements of a cell's source, each read as a :class:`Statement`."""
    out = []
    for node in ast.parse(_source(text)).body:
        table = symtable.symtable(ast.unparse(node), "cell", "exec")
        syms = table.get_symbols()
        s = Statement(reads={x.get_name() for x in syms if x.is_referenced()} | _global_reads(table),
                      binds={x.get_name() for x in syms if x.is_assigned() or x.is_imported()},
                      touches=_touched(node))
        if isinstance(node, (ast.For, ast.While, ast.With, ast.If, ast.Try)):
            s.reads -= s.binds                  # a loop's or a with's names, bound then read
        raises = {n for n in ast.walk(node) if isinstance(n, ast.Raise) and STUB in ast.unparse(n)}
        s.stub = isinstance(node, ast.Raise) and node in raises
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and raises:
            s.stubs = {node.name}
        out.append(s)
    return out


def reads_before_binding(cell: list[Statement]) -> set[str]:
    """The names a cell (its :func:`statements`) reads that it has not bound itself before."""
    seen, out = set(), set()
    for s in cell:
        out |= s.reads - seen
        seen |= s.binds
    return out


def executed(text: str, missing=frozenset()) -> tuple[set[str], set[str], set[str]]:
    """(names bound, names changed in place, functions that raise the stub) by a cell run
    until it raises: at a top-level raise of the stub, or at a statement that reads a name in
    ``missing`` before binding it or calls a stub (reads it)."""
    bound, touched, stubs = set(), set(), set()
    for s in statements(text):
        if s.stub or (s.reads - bound) & set(missing) or s.reads & stubs:
            break
        bound |= s.binds
        touched |= s.touches
        stubs |= s.stubs
    return bound - stubs, touched, stubs


def _meta(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def unanswered(instructor, student) -> dict[str, list[str]]:
    """Faults of the student version ``student`` (nbgrader's release of the notebook
    ``instructor``, both NotebookNodes): {"stray": ["code cell 12 reads ex4_3_assemble (left
    unbound or changed by ex-04-3-solution)", ...], "can pass": [grade_id, ...]}."""
    code = [(a, b) for a, b in zip(instructor.cells, student.cells, strict=True)
            if a.cell_type == "code"]
    missing: dict[str, str] = {}                # name -> the answer cell that leaves it so
    faults, answer = {"stray": [], "can pass": []}, None
    for k, (mine, theirs) in enumerate(code):
        meta = _meta(mine)
        if meta.get("solution"):
            bound_i, touched_i, _ = executed(mine.source)
            bound, touched, stubs = executed(theirs.source, missing.keys())
            lacking = (bound_i - bound) | (touched_i - touched) | stubs
            for n in bound - lacking:
                missing.pop(n, None)
            answer = meta["grade_id"]
            missing.update({n: answer for n in lacking})
        elif meta.get("grade"):
            own = {n for n, origin in missing.items() if origin == answer}
            if not reads_before_binding(statements(theirs.source)) & own:
                faults["can pass"].append(meta["grade_id"])
        else:
            cell = statements(theirs.source)
            for n in sorted(reads_before_binding(cell) & missing.keys()):
                faults["stray"].append(f"code cell {k} reads {n} (left unbound or changed by "
                                       f"{missing[n]})")
            for n in set().union(*(s.binds for s in cell)):
                missing.pop(n, None)
    return faults
