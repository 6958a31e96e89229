"""The package's layering (issue 22): the engine knows structures and excitations only through
their terms, and the module-level imports of rocking/ form no circle.

The imports are read from the sources (ast), not by importing: an import inside a function or
under ``if TYPE_CHECKING:`` is a *deferred* edge; the module-level ones decide the import order.
"""

import ast
import tomllib
from pathlib import Path

import rocking

PACKAGE = Path(rocking.__file__).parent
REPOSITORY = PACKAGE.parent
#: What rocking/_engine may import of the rest of the package (bottom modules without science).
ENGINE_MAY_IMPORT = {"rocking.impact", "rocking.options", "rocking.caches"}


def _module_name(path):
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_package(name):
    return (PACKAGE.parent / Path(*name.split(".")) / "__init__.py").is_file()


def _is_module(name):
    return _is_package(name) or (PACKAGE.parent / Path(*name.split("."))).with_suffix(".py").is_file()


def _imports(path):
    """(imported rocking module, module-level?) for every import of the file at ``path``."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    deferred_nodes = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) or (
            isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)
        ):
            deferred_nodes |= {id(n) for n in ast.walk(node) if n is not node or isinstance(node, ast.If)}
    found = []
    for node in ast.walk(tree):
        module_level = id(node) not in deferred_nodes
        if isinstance(node, ast.Import):
            found += [(a.name, module_level) for a in node.names if a.name.startswith("rocking")]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                target = f"{base}.{node.module}" if node.module else base
            elif node.module and node.module.startswith("rocking"):
                target = node.module
            else:
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                found.append((sub if _is_module(sub) else target, module_level))
    return found


def _graph(module_level_only):
    graph = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        if "generated" in path.relative_to(PACKAGE).parts or "derive" in path.relative_to(PACKAGE).parts:
            continue
        edges = {target for target, level in _imports(path) if level or not module_level_only}
        graph[_module_name(path)] = {t for t in edges if t != _module_name(path)}
    return graph


def _cycles(graph):
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on_stack, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in graph:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_version_is_pyprojects():
    project = tomllib.loads((REPOSITORY / "pyproject.toml").read_text())["project"]
    assert rocking.__version__ == project["version"]


def test_the_engine_imports_no_science_module():
    for path in sorted((PACKAGE / "_engine").glob("*.py")):
        for target, _ in _imports(path):
            allowed = target.startswith(("rocking._engine", "rocking.generated")) or target in ENGINE_MAY_IMPORT
            assert allowed, f"{path.name} imports {target} (the engine takes terms, not science objects)"


def test_the_encoder_does_not_ask_what_a_structure_or_an_excitation_is():
    tree = ast.parse((PACKAGE / "_engine" / "encoder.py").read_text())
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", None) == "isinstance"]
    classes = {ast.unparse(c.args[1]) for c in calls}
    science = {"FlexibleStructure", "RigidBlock", "LinearOscillator", "MultiMassStructure", "UserStructure"}
    science |= {"MPWavelet", "SinePulse", "CosinePulse", "RectangularPulse", "GroundAcceleration"}
    assert not {c for c in classes if any(s in c for s in science)}, classes
    names = {"flexible", "point_mass", "rectangular_block", "linear", "rigid", "rigid-block", "multi-mass"}
    compared = [
        ast.unparse(n)
        for n in ast.walk(tree)
        if isinstance(n, ast.Compare)
        and any(isinstance(c, ast.Constant) and c.value in names for c in [n.left, *n.comparators])
    ]
    assert not compared, compared


def test_the_module_level_imports_form_no_circle():
    assert _cycles(_graph(module_level_only=True)) == []


def test_no_circle_through_deferred_imports_either():
    """Counting every import (module level, inside functions, for type checking only), the
    modules form no circle: what the exports, resultants and figures read of a Response or a
    spectrum is typed by the Protocols of rocking._types."""
    assert _cycles(_graph(module_level_only=False)) == []


def test_the_layering_test_sees_imports():
    # the graph is read right: known edges are there, and a circle would be found
    graph = _graph(module_level_only=True)
    assert "rocking._engine.terms" in graph["rocking.structures"]
    assert "rocking._engine.encoder" in graph["rocking.simulate"]
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
