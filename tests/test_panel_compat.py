"""The private Panel/Bokeh/Tornado hooks: all in dashboards.panel_compat, each with a version gate whose
fallback is Panel's or Bokeh's own behaviour (with one warning)."""
from __future__ import annotations

import ast
import warnings
from pathlib import Path

import panel as pn
import pytest

from dashboards import panel_compat as compat

ROOT = Path(__file__).resolve().parents[1]
#: Private attributes of Panel, Bokeh and Tornado objects the project uses, and the public method it
#: replaces on a document (all only in panel_compat).
PRIVATE = {"_process_events", "_models", "_changing", "_process_param_change", "_param__private",
           "_overridden_defaults", "_request", "_default", "_tornado", "apply_json_patch", "_init_params"}


def test_only_the_compat_module_touches_private_panel_and_bokeh_attributes():
    found = []
    for path in sorted((ROOT / "dashboards").glob("*.py")):
        if path.name == "panel_compat.py":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Attribute) and node.attr in PRIVATE:
                found.append(f"{path.name}:{node.lineno} .{node.attr}")
            if isinstance(node, ast.Constant) and node.value in PRIVATE:
                found.append(f"{path.name}:{node.lineno} {node.value!r}")
    assert found == []


def test_the_installed_versions_are_in_every_tested_range():
    assert all(compat.in_range(hook) for hook in compat.TESTED)


@pytest.mark.parametrize("version, ok", [("1.9.6", True), ("1.10.0", False), ("1.8.2", False), ("2.0", False),
                                         ("x.y", False)])
def test_the_panel_gate(version, ok):
    assert compat.in_range("input_guard", version) is ok


@pytest.fixture
def untested(monkeypatch):
    """Every hook's tested range moved away from the installed versions."""
    monkeypatch.setattr(compat, "TESTED", {k: (pkg, (0, 1), (0, 2)) for k, (pkg, _, _) in compat.TESTED.items()})
    monkeypatch.setattr(compat, "_warned", set())


def test_outside_the_tested_range_each_hook_warns_once_and_falls_back(untested):
    from bokeh.document import Document

    widget = pn.widgets.FloatSlider(start=0, end=1, value=0.5)
    entry = widget._process_events
    doc = Document()
    patch = doc.apply_json_patch
    with pytest.warns(RuntimeWarning, match="input_guard hook was tested with panel 0.1"):
        assert compat.wrap_process_events(widget, lambda original, events: None) is False
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # once per hook
        assert compat.guard_json_patches(doc, lambda p, e: None) is False
        assert compat.widget_models(widget) == []
    assert widget._process_events == entry and doc.apply_json_patch == patch
    with pytest.warns(RuntimeWarning, match="bokeh_defaults"):
        assert compat.bokeh_property_lookups() is None
    with pytest.warns(RuntimeWarning, match="notebook_cdn"):
        assert compat.wrap_notebook_diff(lambda original: original) is False
    with pytest.warns(RuntimeWarning, match="init_params"):
        assert compat.install_init_params() is False
    from panel.reactive import Syncable
    assert Syncable._init_params is not compat._init_params_one_pass
    with pytest.warns(RuntimeWarning, match="host_check"):
        assert compat.process_wide_config("sizing_mode") == pn.config.sizing_mode
        assert compat.arrived_request(type("R", (), {"_request": object()})()) is None


def test_the_bokeh_defaults_cache_is_not_installed_outside_its_range(untested):
    from dashboards import bokeh_defaults as BD

    with pytest.warns(RuntimeWarning, match="bokeh_defaults"):
        assert BD.install() is False
    assert not BD.installed()


def test_a_guarded_widget_outside_the_range_keeps_panels_own_handling(untested):
    from dashboards.controls import InputGuard

    shown = []
    guard = InputGuard(shown.append)
    widget = pn.widgets.FloatSlider(start=0, end=60, value=15)
    with pytest.warns(RuntimeWarning):
        guard.add(widget, {"value": lambda v: "too big" if v > 60 else None})
    widget._process_events({"value": 30.0})  # Panel's own entry point, unguarded
    assert widget.value == 30.0 and shown == []


def _panel_objects():
    """A Panel object of every kind the dashboard builds, set up as it sets them up."""
    from bokeh.models import Div

    slider = pn.widgets.FloatSlider(label="mass [kg]", start=1, end=20, step=0.5, value=3, format="0.0",
                                    css_classes=["rv-w-mass"], sizing_mode="stretch_width")
    return [slider, pn.widgets.FloatInput(value=3.0, step=0.5, width=92, margin=(16, 6, 6, 0), css_classes=["b"]),
            pn.widgets.FloatInput(value=0.1, start=0.0, end=1.0, step=0.01, width=130),
            pn.widgets.RadioButtonGroup(options={"a": 1, "b": 2}, value=2), pn.widgets.Select(options=["x", "y"]),
            pn.widgets.Checkbox(label="log"), pn.widgets.Button(label="Reset"), pn.widgets.FileInput(accept=".json"),
            pn.widgets.FileDownload(callback=lambda: None, filename="a.csv", embed=False),
            pn.widgets.MultiChoice(options=["a", "b"], value=["a"]), pn.widgets.Player(start=0, end=3, value=0),
            pn.pane.HTML("<b>x</b>", stylesheets=[":host{color:red}"], css_classes=["n"]), pn.pane.HTML(""),
            pn.pane.Alert("a", alert_type="warning", visible=False), pn.pane.LaTeX("$$x$$", renderer="katex"),
            pn.pane.Bokeh(Div(text="d")), pn.Row(slider, sizing_mode="stretch_width", margin=0),
            pn.Column(min_height=300), pn.Card(pn.pane.HTML("c"), title="Coach", header_background="#f3f5f8"),
            pn.Tabs(("a", pn.Column()), ("b", pn.Column()), dynamic=True)]


def test_init_params_in_one_pass_gives_panels_own_answer():
    from panel.reactive import Syncable

    compat.uninstall_init_params()
    panels = Syncable.__dict__["_init_params"]
    for obj in _panel_objects():
        assert compat._init_params_one_pass(obj) == panels(obj), type(obj).__name__
        assert list(compat._init_params_one_pass(obj)) == list(panels(obj))  # the same order too


def test_init_params_install_and_uninstall():
    from bokeh.document import Document
    from panel.reactive import Syncable

    panels = Syncable.__dict__["_init_params"]
    docs = []
    try:
        for install in (False, True):
            if install:
                assert compat.install_init_params() is True and compat.install_init_params() is True
                assert Syncable._init_params is compat._init_params_one_pass and compat.init_params_installed()
            doc = Document()
            pn.Column(*_panel_objects()).get_root(doc)
            docs.append(sorted(type(m).__name__ for m in doc.models))
    finally:
        compat.uninstall_init_params()
    assert Syncable.__dict__["_init_params"] is panels and not compat.init_params_installed()
    assert docs[0] == docs[1]
