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
           "_overridden_defaults", "_request", "_default", "_tornado", "apply_json_patch", "_init_params",
           "_process_callbacks", "_preprocessing_hooks", "_env", "_freeze_count", "_held_events", "_hold", "_loaded",
           "_sync_layoutable", "_skip_layoutable", "_applies_kw", "_type_error", "_internal_callbacks",
           "_object_changing"}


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
    with pytest.warns(RuntimeWarning, match="link_pass"):
        assert compat.install_link_pass() is False
    assert not compat.link_pass_installed()
    with pytest.warns(RuntimeWarning, match="pane_layout"):
        assert compat.install_pane_layout_on_use() is False
    assert not compat.pane_layout_on_use_installed()
    with pytest.warns(RuntimeWarning, match="page_render"):
        assert compat.install_page_stylesheets() is False
        assert compat.compiled_page_template("{% block contents %}x{% endblock %}") == "{% block contents %}x{% endblock %}"
    assert not compat.page_stylesheets_installed()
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


# ---- Panel's link pass only over a root that holds a link's source ----------------------------------
_FRAME_JS = "console.log(cb_obj.value)"


def _linked_and_plain_roots():
    """A document with a root whose player has a JS callback, and one without any link."""
    from bokeh.document import Document

    player = pn.widgets.Player(start=0, end=3, value=0)
    player.jscallback(value=_FRAME_JS)
    doc = Document()
    linked = pn.Column(player, pn.pane.HTML("x")).get_root(doc)
    plain = pn.Column(pn.widgets.FloatSlider(start=0, end=1), pn.pane.HTML("y")).get_root(doc)
    return doc, linked, plain


def _js_callbacks(root):
    return sorted((type(m).__name__, attr, cb.code) for m in root.references()
                  for attr, cbs in (m.js_property_callbacks or {}).items() for cb in cbs)


def test_the_link_pass_makes_the_same_links_and_skips_a_root_without_one():
    from panel.links import Callback
    from panel.viewable import Viewable

    compat.uninstall_link_pass()
    panels = Callback.__dict__["_process_callbacks"].__func__
    try:
        _, linked0, plain0 = _linked_and_plain_roots()  # Panel's own pass
        before = _js_callbacks(linked0), _js_callbacks(plain0)
        assert before[0] and any(_FRAME_JS in code for *_, code in before[0])
        assert compat.install_link_pass() is True and compat.install_link_pass() is True
        hooks = Viewable._preprocessing_hooks
        assert Callback._process_callbacks in hooks and compat.link_pass_installed()
        assert not any(getattr(h, "__func__", None) is compat._panel_link_pass[0] for h in hooks)
        walked = []
        compat._panel_link_pass[0] = lambda cls, view, *a: walked.append(view) or panels(cls, view, *a)
        _, linked1, plain1 = _linked_and_plain_roots()
        assert (_js_callbacks(linked1), _js_callbacks(plain1)) == before
        assert len(walked) == 1  # the root with the player's link, not the plain one
    finally:
        compat._panel_link_pass[:] = [panels]
        compat.uninstall_link_pass()
    assert not compat.link_pass_installed()
    assert not any(getattr(h, "__func__", None) is compat._link_pass_where_linked for h in Viewable._preprocessing_hooks)


def test_the_link_pass_runs_panels_own_where_a_link_starts_at_a_bokeh_model():
    from bokeh.document import Document
    from bokeh.models import Div
    from panel.links import Callback

    div = Div(text="a")
    link = Callback(div, code={"text": "x"})
    assert compat.install_link_pass() is True
    try:
        walked = []
        panels = compat._panel_link_pass[0]
        compat._panel_link_pass[0] = lambda cls, view, *a: walked.append(view) or panels(cls, view, *a)
        pn.Column(pn.pane.HTML("no link here")).get_root(Document())
        assert len(walked) == 1  # a Bokeh model's link may reach any root: Panel looks
    finally:
        compat._panel_link_pass[:] = [panels]
        compat.uninstall_link_pass()
        Callback.registry.pop(div, None)
    del link


def _document_with_stylesheets():
    """A document of three roots, as a served session's (the app, then two small ones), whose Panel
    components bring their stylesheets from Panel's CDN address."""
    from bokeh.document import Document

    doc = Document()
    for part in (pn.Column(pn.widgets.Button(name="a"), pn.pane.HTML("x"), pn.Row(pn.widgets.FileDownload())),
                 pn.widgets.Checkbox(name="b"), pn.pane.HTML("y")):
        doc.add_root(part.get_root(doc))
    return doc


def _stylesheet_urls(doc):
    from bokeh.models import ImportedStyleSheet
    return sorted((i, m.url) for i, root in enumerate(doc.roots) for m in root.references()
                  if isinstance(m, ImportedStyleSheet))


def test_a_pages_stylesheets_from_the_document_index_are_the_ones_panel_patches():
    from panel.io import server
    from panel.io.resources import CDN_DIST, LOCAL_DIST

    was = compat.page_stylesheets_installed()
    compat.uninstall_page_stylesheets()
    panels = server.patch_model_css
    own, indexed = _document_with_stylesheets(), _document_with_stylesheets()
    before = _stylesheet_urls(own)
    assert len({i for i, _ in before}) == 3 and all(url.startswith(CDN_DIST) for _, url in before)
    for root in own.roots:
        panels(root, dist_url=LOCAL_DIST)
    assert compat.install_page_stylesheets() is True and compat.install_page_stylesheets() is True
    try:
        assert server.patch_model_css is compat._patch_css_from_index and compat.page_stylesheets_installed()
        walked = []
        compat._PAGE_CSS.original = lambda root, dist_url: walked.append(root) or panels(root, dist_url)
        for root in indexed.roots:
            server.patch_model_css(root, dist_url=LOCAL_DIST)
        assert walked == []  # no root walked: the document's index
        assert _stylesheet_urls(indexed) == _stylesheet_urls(own) != before
        assert all(url.startswith(LOCAL_DIST) for _, url in _stylesheet_urls(indexed))
        frozen = _document_with_stylesheets()
        with frozen.models.freeze():  # an index that may be behind the roots: Panel's own walk
            server.patch_model_css(frozen.roots[0], dist_url=LOCAL_DIST)
        assert walked == [frozen.roots[0]]
    finally:
        compat._PAGE_CSS.original = panels
        compat.uninstall_page_stylesheets()
    assert server.patch_model_css is panels and not compat.page_stylesheets_installed()
    if was:
        compat.install_page_stylesheets()


def test_the_compiled_page_template_renders_the_page_panel_renders_from_its_text():
    import re

    from bokeh.embed.util import RenderItem
    from panel.io.server import html_page_for_render_items

    from dashboards.accessibility import PAGE_TEMPLATE, _page_template

    def page(template):
        html = html_page_for_render_items(("<script src='b.js'></script>", ""), {},
                                          [RenderItem(token="t", roots=[], use_for_title=False)],
                                          "Coach", template=template)
        return re.sub(r'[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}|p\d{4,}', "ID", html)

    compiled = compat.compiled_page_template(PAGE_TEMPLATE)
    assert not isinstance(compiled, str) and _page_template() is _page_template()
    text = page(PAGE_TEMPLATE)
    assert page(compiled) == text
    assert '<meta name="viewport"' in text and '<main aria-label="Coach tripped rollover">' in text


def _panes():
    """Panes as the dashboard makes them (each kind, with the layout parameters it gives them)."""
    from bokeh.models import Div

    return [pn.pane.HTML("<b>x</b>", stylesheets=[":host{color:red}"], css_classes=["n"], sizing_mode="stretch_width"),
            pn.pane.HTML("", margin=(5, 10), width=200), pn.pane.Alert("a", alert_type="warning", visible=False),
            pn.pane.LaTeX("$$x$$", renderer="katex"), pn.pane.Bokeh(Div(text="d"), sizing_mode="stretch_width", margin=0),
            pn.pane.Markdown("m", height=50, margin=(1, 2, 3, 4))]


def _layout_state(pane):
    layout = pane.layout
    return type(layout).__name__, [id(o) == id(pane) for o in layout], \
        {k: v for k, v in layout.param.values().items() if k not in ("name", "objects")}


def test_a_panes_layout_made_on_first_use_is_the_one_panel_makes():
    from bokeh.document import Document

    was = compat.pane_layout_on_use_installed()
    compat.uninstall_pane_layout_on_use()
    try:
        own = _panes()
        for pane in own[:2]:
            pane.param.update(width=320, visible=False)  # changed before the layout is read
        expected = [_layout_state(p) for p in own]
        alone = [type(p.get_root(Document())).__name__ for p in _panes()]  # a pane shown on its own
        assert "Row" in alone  # (one whose root is its layout)
        assert compat.install_pane_layout_on_use() is True and compat.install_pane_layout_on_use() is True
        made = _panes()
        assert not any("_rv_layout" in p.__dict__ for p in made)  # no layout until read
        pn.Column(*made).get_root(Document())  # shown inside a layout: still none
        assert not any("_rv_layout" in p.__dict__ for p in made)
        for pane in made[:2]:
            pane.param.update(width=320, visible=False)
        assert [_layout_state(p) for p in made] == expected
        made[0].width = 400  # a layout once made follows the pane, as Panel's does
        own[0].width = 400
        assert _layout_state(made[0]) == _layout_state(own[0])
        assert [type(p.get_root(Document())).__name__ for p in _panes()] == alone
        assert isinstance(pn.panel("text"), pn.pane.Markdown)
        later = _panes()[1]  # made now, its layout first read after uninstalling
    finally:
        compat.uninstall_pane_layout_on_use()
    twin = _panes()[1]  # Panel's own
    for pane in (later, twin):
        pane.param.update(width=320, visible=False)
        pane.width = 250
    assert _layout_state(later) == _layout_state(twin) and not compat.pane_layout_on_use_installed()
    if was:
        compat.install_pane_layout_on_use()
