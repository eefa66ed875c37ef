"""Dependencies point one way: no import cycle between modules, and no import from a lower layer to a higher one.

Every ``import`` of every module of ``rollover`` and ``dashboards`` counts, also those inside functions
(an import moved into a function hides a cycle from Python, not from this test). ``from package import
name`` is an edge to ``package.name`` when that is a module, else to the package's ``__init__``.
Importing ``a.b`` also runs ``a/__init__``; that implicit edge is not counted (every package would be a
cycle with its own modules).
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("rollover", "dashboards")

#: The layers, lowest first: a module may import its own layer and the ones below, never one above.
#: A name covers the module and, for a package, every module inside it (the longest name applies).
LAYERS = (
    ("base: units, declarations, words, data files", ("rollover.units", "rollover.parameters", "rollover.resources",
                                                      "rollover._io", "rollover.paper", "rollover.inertia_bound",
                                                      "rollover.outcome", "rollover.glossary")),
    ("input checks", ("rollover._validation", "rollover._param_checks")),
    ("geometry and domain", ("rollover.geometry", "rollover.domain", "rollover.cross_section")),
    ("section models", ("rollover.critical_speed", "rollover.obstacle_impact", "rollover.two_vehicle_impact",
                        "rollover.standards", "rollover.rollover_180", "rollover.tilt_table")),
    ("coach", ("rollover.coach",)),
    ("coach data, notes, checks", ("rollover.notes", "rollover.trip_energy", "rollover.presets", "rollover.vehicle_file", "rollover.engine",
                                   "rollover.uncertainty")),
    ("scenario", ("rollover.scenario",)),
    ("analyses of scenarios", ("rollover.compare", "rollover.paper_check", "rollover.screen")),
    ("the rollover package", ("rollover",)),
    ("command line", ("rollover.cli", "rollover.__main__")),
    ("UI support (no views)", ("dashboards.bokeh_defaults", "dashboards.connections", "dashboards.testing",
                               "dashboards.background", "dashboards.upload_limit",
                               "dashboards.hosts", "dashboards.serve_options", "dashboards.notebook",
                               "dashboards.accessibility", "dashboards.scheduler",
                               "dashboards.panel_compat")),
    ("plot and page data", ("dashboards.data", "dashboards.compare_view",
                            "dashboards.vehicle_io", "dashboards.url_state", "dashboards.controls",
                            "dashboards.lazy_controls")),
    ("renderings and views", ("dashboards.tables", "dashboards.sections", "dashboards.figures", "dashboards.families",
                              "dashboards.engine_view", "dashboards.uncertainty_figures", "dashboards.uncertainty_worker",
                              "dashboards.uncertainty_charts", "dashboards.uncertainty_data", "dashboards.uncertainty_view",
                              "dashboards.cross_section_figure", "dashboards.tilt_figure", "dashboards.motion_figure", "dashboards.downloads",
                              "dashboards.report_embed", "dashboards.glossary_view", "dashboards.energy_bars",
                              "dashboards.control_card", "dashboards.tab_bar")),
    ("documents", ("dashboards.report", "dashboards.fleet_report")),
    ("the dashboard's views", ("dashboards.dashboard_common", "dashboards.first_screen", "dashboards.tab_views",
                               "dashboards.compare_tab", "dashboards.vehicle_card", "dashboards.page_layout")),
    ("the dashboard shell", ("dashboards.dashboard",)),
    ("the dashboards package", ("dashboards",)),
    ("entry points", ("dashboards.serving", "dashboards.app_guard", "dashboards.cli", "dashboards.__main__")),
)


def modules(root):
    """``{dotted name: (path, is_package)}`` of every module of :data:`PACKAGES` under ``root``."""
    found = {}
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            parts = list(path.relative_to(root).with_suffix("").parts)
            is_package = parts[-1] == "__init__"
            found[".".join(parts[:-1] if is_package else parts)] = (path, is_package)
    return found


def _known(name, mods):
    """The module ``name`` or its nearest enclosing package among ``mods`` (None outside them)."""
    while name and name not in mods:
        name = name.rpartition(".")[0]
    return name or None


def import_graph(root):
    """``{module: set of the modules it imports}``, every import statement counted (also inside functions)."""
    mods = modules(root)
    graph = {}
    for name, (path, is_package) in mods.items():
        edges = graph.setdefault(name, set())
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
            if isinstance(node, ast.Import):
                edges.update(t for t in (_known(a.name, mods) for a in node.names) if t)
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = name.split(".") if is_package else name.split(".")[:-1]
                    base = base[:len(base) - (node.level - 1)]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module
                for alias in node.names:
                    full = f"{target}.{alias.name}"
                    edge = full if full in mods else _known(target, mods)
                    if edge:
                        edges.add(edge)
        edges.discard(name)
    return graph


def import_cycles(graph):
    """The strongly connected components of more than one module (each a sorted list), sorted."""
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(cycles)


def layer_of(name):
    """Index in :data:`LAYERS` of the longest layer name that covers module ``name`` (None: not placed)."""
    best = None
    for i, (_, names) in enumerate(LAYERS):
        for n in names:
            if (name == n or name.startswith(n + ".")) and (best is None or len(n) > len(best[1])):
                best = (i, n)
    return None if best is None else best[0]


def upward_imports(graph):
    """``(importer, imported, importer's layer, imported's layer)`` for every import from a lower layer up."""
    return sorted((a, b, LAYERS[layer_of(a)][0], LAYERS[layer_of(b)][0])
                  for a, targets in graph.items() for b in targets if layer_of(b) > layer_of(a))


# ---- the project --------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def graph():
    return import_graph(ROOT)


def test_no_import_cycle(graph):
    assert import_cycles(graph) == []


def test_every_module_has_a_layer(graph):
    assert [name for name in graph if layer_of(name) is None] == []


def test_no_import_from_a_lower_layer_to_a_higher_one(graph):
    assert upward_imports(graph) == []


def test_the_model_never_imports_the_ui(graph):
    assert [(a, b) for a, targets in graph.items() for b in targets
            if a.split(".")[0] == "rollover" and b.split(".")[0] == "dashboards"] == []


# ---- the checks can fail -------------------------------------------------------------------------
def _write(root, files):
    for rel, text in files.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)


def test_a_cycle_hidden_in_a_function_is_found(tmp_path):
    _write(tmp_path, {"rollover/__init__.py": "", "dashboards/__init__.py": "",
                      "rollover/geometry.py": "from ._validation import check\n",
                      "rollover/_validation.py": "def check():\n    from .geometry import bound\n",
                      "rollover/units.py": "import rollover.geometry\n"})
    found = import_graph(tmp_path)
    assert found["rollover._validation"] == {"rollover.geometry"} and found["rollover.units"] == {"rollover.geometry"}
    assert import_cycles(found) == [["rollover._validation", "rollover.geometry"]]
    assert ("rollover.units", "rollover.geometry", LAYERS[0][0], LAYERS[2][0]) in upward_imports(found)


def test_from_package_import_name_is_an_edge_to_the_package_or_the_module(tmp_path):
    _write(tmp_path, {"rollover/__init__.py": "__version__ = '1'\n", "dashboards/__init__.py": "",
                      "rollover/cli/__init__.py": "", "rollover/cli/render.py": "from .. import __version__, units\n",
                      "rollover/units.py": ""})
    assert import_graph(tmp_path)["rollover.cli.render"] == {"rollover", "rollover.units"}


def _top_level_names(tree):
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            for target in (node.targets if isinstance(node, ast.Assign) else [node.target]):
                for t in ast.walk(target):
                    if isinstance(t, ast.Name):
                        names.add(t.id)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names.update((a.asname or a.name).split(".")[0] for a in node.names)
        elif isinstance(node, (ast.If, ast.Try)):  # (names defined under a top-level if/try)
            names.update(_top_level_names(ast.Module(body=[n for n in ast.walk(node) if isinstance(n, ast.stmt)
                                                           and n is not node], type_ignores=[])))
    return names


def test_every_name_a_module_exports_exists():
    """``from module import *`` and the documentation read ``__all__``: each name in it is defined there."""
    missing = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            exported = [n for node in tree.body if isinstance(node, ast.Assign)
                        and any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets)
                        for n in ast.literal_eval(node.value)]
            defined = _top_level_names(tree)
            if "__getattr__" in defined:  # a module that makes names on first use (rollover/__init__): ask it
                import importlib
                module = importlib.import_module(".".join(path.relative_to(ROOT).with_suffix("").parts[:-1]
                                                          if path.name == "__init__.py"
                                                          else path.relative_to(ROOT).with_suffix("").parts))
                defined = {n for n in exported if hasattr(module, n)}
            missing += [f"{path.relative_to(ROOT)}: {n}" for n in exported if n not in defined]
    assert missing == []
