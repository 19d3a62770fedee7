"""Source layout rules of docs/STYLE.md: no file over 600 lines, no function over 80 lines, no import cycle.

Imports inside functions count too (a lazy import that closes a cycle is still a cycle: the two
modules cannot be understood or changed apart); only ``if TYPE_CHECKING:`` blocks are left out.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
PKG = SRC / "pcaoa"
MAX_LINES = 600
MAX_FUNCTION_LINES = 80
#: functions still over the limit, by ``module:qualified name`` (each entry is a split still to do)
LONG_FUNCTIONS_ALLOWED: set[str] = set()


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in PKG.rglob("*.py")}


def _import_nodes(tree: ast.AST, *, module_level: bool) -> list[ast.Import | ast.ImportFrom]:
    """The import statements of a module (all of them, or the module-level ones), not under TYPE_CHECKING."""
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip |= {id(n) for n in ast.walk(node)}
    nodes = tree.body if module_level else list(ast.walk(tree))  # type: ignore[attr-defined]
    return [n for n in nodes if isinstance(n, (ast.Import, ast.ImportFrom)) and id(n) not in skip]


def _imports(name: str, path: Path, known: set[str], *, module_level: bool = False) -> set[str]:
    """Modules of the package that ``name`` imports (inside functions too unless ``module_level``)."""
    tree = ast.parse(path.read_text())
    is_pkg = path.name == "__init__.py"
    out: set[str] = set()
    for node in [tree]:
        for st in _import_nodes(node, module_level=module_level):
            if isinstance(st, ast.Import):
                out |= {a.name for a in st.names if a.name in known}
                continue
            if st.level:
                base = name.split(".") if is_pkg else name.split(".")[:-1]
                base = base[: len(base) - (st.level - 1)]
                mod = ".".join(base + ([st.module] if st.module else []))
            else:
                mod = st.module or ""
            for a in st.names:
                sub = f"{mod}.{a.name}"
                if sub in known:
                    out.add(sub)
                elif mod in known:
                    out.add(mod)
    out.discard(name)
    return out


def test_no_source_file_exceeds_600_lines():
    long = {str(p.relative_to(SRC)): n for p in PKG.rglob("*.py")
            if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert not long, f"files over {MAX_LINES} lines: {long}"


def _function_lengths(tree: ast.AST, prefix: str = "") -> dict[str, int]:
    """Lines of every function and method (nested ones too), from ``def`` to its last line, docstring excluded."""
    out: dict[str, int] = {}
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            n = node.end_lineno - node.lineno + 1  # type: ignore[operator]
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) \
                    and isinstance(first.value.value, str):
                n -= first.end_lineno - first.lineno + 1  # type: ignore[operator]
            out[prefix + node.name] = n
            out |= _function_lengths(node, f"{prefix}{node.name}.")
        elif isinstance(node, ast.ClassDef):
            out |= _function_lengths(node, f"{prefix}{node.name}.")
        else:
            out |= _function_lengths(node, prefix)
    return out


def test_function_lengths_are_counted_without_the_docstring():
    tree = ast.parse('def f():\n    """Doc.\n\n    More.\n    """\n    a = 1\n    return a\n\n\n'
                     'class C:\n    def m(self):\n        def inner():\n            pass\n        return 1\n')
    assert _function_lengths(tree) == {"f": 3, "C.m": 4, "C.m.inner": 2}


def test_no_function_exceeds_80_lines():
    long = {}
    for name, path in _modules().items():
        for fn, n in _function_lengths(ast.parse(path.read_text())).items():
            if n > MAX_FUNCTION_LINES and f"{name}:{fn}" not in LONG_FUNCTIONS_ALLOWED:
                long[f"{name}:{fn}"] = n
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines (docstring excluded): {long}"


def test_long_function_allow_list_names_only_long_functions():
    lengths = {f"{name}:{fn}": n for name, path in _modules().items()
               for fn, n in _function_lengths(ast.parse(path.read_text())).items()}
    stale = {k for k in LONG_FUNCTIONS_ALLOWED if lengths.get(k, 0) <= MAX_FUNCTION_LINES}
    assert not stale, f"allowed long functions that are gone or short now (remove them from the list): {stale}"


def _cycles(module_level: bool) -> list[list[str]]:
    mods = _modules()
    known = set(mods)
    graph = {m: _imports(m, p, known, module_level=module_level) for m, p in mods.items()}
    state: dict[str, int] = {}
    cycles: list[list[str]] = []

    def visit(m: str, stack: list[str]) -> None:
        state[m] = 1
        stack.append(m)
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                cycles.append(stack[stack.index(n):] + [n])
            elif n not in state:
                visit(n, stack)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [])
    return cycles


def test_module_level_import_graph_has_no_cycle():
    cycles = _cycles(module_level=True)
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_import_graph_has_no_cycle_counting_imports_inside_functions():
    cycles = _cycles(module_level=False)
    assert not cycles, "import cycles (function-level imports included): " + "; ".join(" -> ".join(c) for c in cycles)


# --- rooms (docs/ARCHITECTURE.md): imports run one way, world <- safety <- planners <- plan() <- edges ---
UAV = "pcaoa.uav"
#: room -> module prefixes it must not import (function-level imports count)
ROOM_RULES: dict[str, tuple[str, ...]] = {
    f"{UAV}.world": (f"{UAV}.safety", f"{UAV}.planners", f"{UAV}.scenario", f"{UAV}.planner", f"{UAV}.fleet",
                     f"{UAV}.export", f"{UAV}.problem", f"{UAV}.cost", "pcaoa.cli", "pcaoa.viz", "pcaoa.experiments"),
    f"{UAV}.safety": (f"{UAV}.planners", f"{UAV}.planner", f"{UAV}.fleet", f"{UAV}.export", f"{UAV}.problem",
                      f"{UAV}.cost", "pcaoa.cli", "pcaoa.viz", "pcaoa.experiments"),
    f"{UAV}.planners": (f"{UAV}.planner", f"{UAV}.fleet", f"{UAV}.export", "pcaoa.cli", "pcaoa.viz",
                        "pcaoa.experiments"),
}


def _in(mod: str, prefix: str) -> bool:
    return mod == prefix or mod.startswith(prefix + ".")


def _room_breaches(module_level: bool, rules: dict[str, tuple[str, ...]]) -> list[str]:
    mods = _modules()
    known = set(mods)
    bad = []
    for m, p in sorted(mods.items()):
        for room, banned in rules.items():
            if _in(m, room):
                bad += [f"{m} -> {t}" for t in sorted(_imports(m, p, known, module_level=module_level))
                        if any(_in(t, b) for b in banned)]
    return bad


def test_rooms_import_one_way():
    bad = _room_breaches(False, ROOM_RULES)
    assert not bad, "imports against the rooms' flow (docs/ARCHITECTURE.md): " + "; ".join(bad)


def test_world_model_imports_only_itself_and_the_cache():
    mods = _modules()
    known = set(mods)
    bad = [f"{m} -> {t}" for m, p in sorted(mods.items()) if _in(m, f"{UAV}.world")
           for t in sorted(_imports(m, p, known))
           if _in(t, UAV) and not (_in(t, f"{UAV}.world") or t == f"{UAV}._cache")]
    assert not bad, "the world model imports the UAV package outside it: " + "; ".join(bad)


def test_uav_does_not_import_the_edges_at_module_level():
    bad = _room_breaches(True, {UAV: ("pcaoa.cli", "pcaoa.viz", "pcaoa.experiments")})
    assert not bad, "pcaoa.uav imports an edge at module level (import it inside the function): " + "; ".join(bad)


#: modules that moved into the rooms (issue 23); written as parts so that no tool rewrites them
_FORMER_MODULES = ["terrain", "dem", "geo", "slopes", "raster", "sample_dem", "voids", "validity", "constraints",
                   "threats", "limits", "lift", "band_path", "reproduce"]
_FORMER_PACKAGES = ["corridor", "reference"]


def test_former_module_places_are_gone():
    uav = PKG / "uav"
    back = [f for f in [*(uav / f"{m}.py" for m in _FORMER_MODULES), uav / "planners" / "reference.py",
                        *(uav / pkg for pkg in _FORMER_PACKAGES)] if f.exists()]
    assert not back, f"a module is back at its former place (import the new one): {back}"
    old = [f"{UAV}.{m}" for m in [*_FORMER_MODULES, *_FORMER_PACKAGES]]
    found = [(m, name) for m, p in sorted(_modules().items()) for name in old
             if re.search(re.escape(name) + r"(?![\w])", p.read_text())]
    assert not found, f"former module paths still named in src/: {found}"


def test_room_check_sees_an_import_against_the_flow():
    """The room check is not vacuous: planners do import the safety room, which a rule can forbid."""
    assert _room_breaches(False, {f"{UAV}.planners": (f"{UAV}.safety",)})
