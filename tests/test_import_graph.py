"""No import cycle among the project's modules (tracked_env, agents, train, eval).

Every module is parsed with :mod:`ast` (nothing is imported), and every ``import`` and
``from ... import`` in it becomes an edge: at module level and inside functions alike (a
cycle hidden in a function still ties the two modules together).

The rule, node by node:

- A node is a module file; a package is its ``__init__.py``.
- ``import a.b.c`` is an edge to ``a.b.c``; ``from a.b import c`` is an edge to the
  submodule ``a.b.c`` when that is a module, else to ``a.b`` (the name is one of its
  attributes). Relative imports are resolved against the importing module's package.
- Importing ``a.b.c`` is not an edge to ``a`` or ``a.b``. Python runs their ``__init__``
  first, but every import of anything inside a package does; the package's entry is
  not a dependency of the importer on the package's names.
- So a package ``__init__`` that re-exports its own submodules (``from .table import
  SETTINGS``) is an ordinary edge down, and is no cycle. It becomes one when such a
  submodule, directly or through others, imports the package itself: ``from . import
  name`` or ``from pkg import name`` where ``name`` is not a submodule, or ``import
  pkg`` and reading ``pkg.name``. Then the submodule depends on a partly run
  ``__init__``, whatever the names are, so that counts as a cycle too.
- An import under ``if TYPE_CHECKING:`` is left out: it never runs and gives the
  annotations a name, not the module a dependency. Nothing else is left out.

Imports of modules outside the four packages (numpy, the standard library) are no
nodes. Strings naming modules (``gymnasium.register``'s entry points) are no imports.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("tracked_env", "agents", "train", "eval")


def module_files() -> dict[str, Path]:
    """Dotted module name -> file, for every ``.py`` of the project's packages."""
    out = {}
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = path
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST) -> list[ast.Import | ast.ImportFrom]:
    """Every import statement in ``tree`` (any depth), but those under TYPE_CHECKING."""
    found = []

    def walk(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            for child in node.orelse:
                walk(child)
            return
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            found.append(node)
        for child in ast.iter_child_nodes(node):
            walk(child)

    walk(tree)
    return found


def import_edges(name: str, path: Path, modules: dict[str, Path]) -> dict[str, int]:
    """The project modules ``name`` (whose file is ``path``) imports -> first line."""
    is_package = path.name == "__init__.py"
    package = name if is_package else name.rpartition(".")[0]
    edges: dict[str, int] = {}

    def add(target: str, line: int) -> None:
        if target in modules and target != name:
            edges.setdefault(target, line)

    for node in _imports(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name, node.lineno)
            continue
        if node.level:
            base = package.split(".")
            if node.level > 1:
                base = base[: len(base) - (node.level - 1)]
            assert base and base[0], f"{path}:{node.lineno}: relative import beyond the top"
            source = ".".join(base + ([node.module] if node.module else []))
        else:
            source = node.module
        for alias in node.names:
            sub = f"{source}.{alias.name}"
            add(sub if sub in modules else source, node.lineno)
    return edges


def import_graph() -> tuple[dict[str, dict[str, int]], dict[str, Path]]:
    modules = module_files()
    return {m: import_edges(m, p, modules) for m, p in modules.items()}, modules


def find_cycles(graph: dict[str, dict[str, int]]) -> list[list[str]]:
    """One cycle (``[a, b, ..., a]``) per strongly connected component of more than one
    module (Tarjan's algorithm, iterative), and each self-loop."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    components: list[list[str]] = []
    counter = 0
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            for child in children:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph[child]))))
                    break
                if child in on_stack:
                    low[node] = min(low[node], index[child])
            else:
                work.pop()
                if work:
                    parent = work[-1][0]
                    low[parent] = min(low[parent], low[node])
                if low[node] == index[node]:
                    component = []
                    while True:
                        top = stack.pop()
                        on_stack.discard(top)
                        component.append(top)
                        if top == node:
                            break
                    components.append(sorted(component))
    cycles = []
    for component in components:
        if len(component) > 1 or component[0] in graph[component[0]]:
            cycles.append(_cycle_in(component, graph))
    return cycles


def _cycle_in(component: list[str], graph: dict[str, dict[str, int]]) -> list[str]:
    """A shortest cycle through the component's first module (breadth first)."""
    members = set(component)
    start = component[0]
    came_from: dict[str, str] = {}
    frontier = [start]
    while frontier:
        nxt = []
        for node in frontier:
            for child in sorted(graph[node]):
                if child not in members:
                    continue
                if child == start:
                    path = [node]
                    while path[-1] != start:
                        path.append(came_from[path[-1]])
                    return [start, *reversed(path[:-1]), start]
                if child not in came_from:
                    came_from[child] = node
                    nxt.append(child)
        frontier = nxt
    raise AssertionError(f"no cycle through {start} in {component}")  # Tarjan says there is


def describe(cycle: list[str], graph: dict[str, dict[str, int]], modules: dict) -> str:
    hops = [
        f"{a} ({modules[a].relative_to(ROOT)}:{graph[a][b]}) imports {b}"
        for a, b in zip(cycle, cycle[1:], strict=False)
    ]
    return " -> ".join(cycle) + "\n    " + "\n    ".join(hops)


def test_no_import_cycle() -> None:
    graph, modules = import_graph()
    assert len(modules) > 50, "the walk found too few modules to mean anything"
    assert sum(map(len, graph.values())) > 100, "the walk found too few imports"
    cycles = find_cycles(graph)
    assert not cycles, "import cycles:\n" + "\n".join(describe(c, graph, modules) for c in cycles)


# ---------------------------------------------------------------- the rule, pinned


def _graph_of(tmp_path: Path, files: dict[str, str]) -> dict[str, dict[str, int]]:
    paths = {}
    for rel, text in files.items():
        p = tmp_path / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
        parts = list(Path(rel).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        paths[".".join(parts)] = p
    return {m: import_edges(m, p, paths) for m, p in paths.items()}


def test_rule_reexport_is_no_cycle_but_importing_the_parent_is(tmp_path: Path) -> None:
    reexport = {
        "pkg/__init__.py": "from .a import f\nfrom .b import g\n",
        "pkg/a.py": "from .b import g\n",
        "pkg/b.py": "import numpy\n",
    }
    graph = _graph_of(tmp_path, reexport)
    assert graph["pkg"] == {"pkg.a": 1, "pkg.b": 2}
    assert graph["pkg.a"] == {"pkg.b": 1}
    assert find_cycles(graph) == []
    # b reads a name from its parent package, whose __init__ imports b
    graph = _graph_of(tmp_path / "2", {**reexport, "pkg/b.py": "from . import f\n"})
    assert find_cycles(graph) == [["pkg", "pkg.b", "pkg"]]


def test_rule_function_level_and_relative_imports_count(tmp_path: Path) -> None:
    graph = _graph_of(
        tmp_path,
        {
            "top/__init__.py": "",
            "top/x/__init__.py": "",
            "top/x/m.py": "def f():\n    from ..y import n\n",
            "top/y/__init__.py": "",
            "top/y/n.py": "import top.x.m\n",
        },
    )
    assert graph["top.x.m"] == {"top.y.n": 2}  # `from ..y import n`: the submodule
    assert find_cycles(graph) == [["top.x.m", "top.y.n", "top.x.m"]]


def test_rule_type_checking_imports_are_left_out(tmp_path: Path) -> None:
    graph = _graph_of(
        tmp_path,
        {
            "p/__init__.py": "",
            "p/a.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
            "    from .b import B\nelse:\n    from . import c\n",
            "p/b.py": "from .a import A\n",
            "p/c.py": "",
        },
    )
    assert graph["p.a"] == {"p.c": 5}
    assert find_cycles(graph) == []
