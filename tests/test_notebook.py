"""The teaching notes: generated from notebooks/build_notebook.py, committed clean, and they execute.

The notebook runs headless with nbclient and ipykernel (any cell error fails the test), and its
executed outputs must carry the Panel/Bokeh bundle — the inline JS loaded by ``pn.extension(...,
inline=True)`` and Panel's exec mimetype for the embedded views — not only plain-text reprs.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from project_scripts import load_script

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
NOTEBOOK = NOTEBOOKS / "teaching-notes.ipynb"
LOAD_MIME = "application/vnd.holoviews_load.v0+json"
EXEC_MIME = "application/vnd.holoviews_exec.v0+json"


def _builder():
    return load_script("notebooks/build_notebook.py")


def test_notebook_is_generated_by_the_builder():
    assert NOTEBOOK.read_text(encoding="utf-8") == _builder().render(), \
        "notebooks/teaching-notes.ipynb is out of date: run python notebooks/build_notebook.py"


def test_notebook_is_committed_with_outputs_cleared():
    nb = json.loads(NOTEBOOK.read_text(encoding="utf-8"))
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    assert code and all(c["outputs"] == [] and c["execution_count"] is None for c in code)
    source = "".join("".join(c["source"]) for c in code)
    assert "inline=True" in source and "pn.extension(" in source
    for name in ("Coach.paper()", "Scenario(coach=coach)", "RolloverDashboard(scenario=scenario)", "paper_check"):
        assert name in source


@pytest.fixture(scope="module")
def executed():
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", allow_errors=False,
                            resources={"metadata": {"path": str(NOTEBOOKS)}})
    client.execute()  # raises CellExecutionError on the first failing cell
    return nb


def _outputs(nb):
    for cell in nb.cells:
        if cell.cell_type == "code":
            yield from cell.outputs


def test_notebook_executes_without_errors(executed):
    errors = [o for o in _outputs(executed) if o.output_type == "error"]
    assert errors == []
    text = "".join(o.get("text", "") for o in _outputs(executed) if o.output_type == "stream")
    assert "CVS1 by hand 15.60 km/h, rollover.critical_sliding_velocity 15.60 km/h" in text
    assert "slip reproduction 70.0311" in text and "slip reproduction 73.8491" in text


def test_executed_outputs_carry_the_panel_bokeh_bundle(executed):
    datas = [o.get("data", {}) for o in _outputs(executed) if o.output_type in ("display_data", "execute_result")]
    loads = [d for d in datas if LOAD_MIME in d]
    assert loads, "pn.extension did not emit the HoloViz load bundle"
    inline_js = max(len(str(d.get("application/javascript", ""))) for d in loads)
    assert inline_js > 500_000, "the JS bundle is not inline (inline=True): saved outputs would need a CDN"
    views = [d for d in datas if EXEC_MIME in d]
    # the coach's controls, the energy view, §2.1, §2.2, §3.2, the paper check and the whole dashboard
    assert len(views) >= 7, f"only {len(views)} live Panel views in the outputs"
    assert all("text/html" in d for d in views)


def test_inline_cdn_stylesheets_swaps_panel_cdn_files_for_their_dist_copies():
    """Models a kernel callback creates carry CDN stylesheets; the notebook setup swaps them, one
    shared InlineStyleSheet per file, holding the bytes of Panel's own dist copy."""
    import panel as pn
    from bokeh.document import Document
    from bokeh.models import ImportedStyleSheet, InlineStyleSheet
    from panel.io.model import add_to_doc
    from panel.io.resources import CDN_DIST, DIST_DIR

    from dashboards.notebook import inline_cdn_stylesheets

    doc = Document()
    root = pn.Column(pn.widgets.FloatSlider(label="V_y0"), pn.pane.Markdown("x")).get_root(doc)
    add_to_doc(root, doc, True)

    def cdn():
        return {str(s.url).split("?")[0] for m in doc.models for s in (getattr(m, "stylesheets", None) or [])
                if isinstance(s, ImportedStyleSheet) and str(s.url).startswith(CDN_DIST)}

    before = cdn()
    assert CDN_DIST + "css/loading.css" in before  # what the browser would fetch offline
    swapped = inline_cdn_stylesheets(doc)
    assert swapped > 0 and cdn() == set()
    inline = {id(s): s for m in doc.models for s in (getattr(m, "stylesheets", None) or [])
              if isinstance(s, InlineStyleSheet)}
    expected = {(DIST_DIR / url[len(CDN_DIST):]).read_text(encoding="utf-8") for url in before}
    assert {s.css for s in inline.values()} >= expected
    assert len([s for s in inline.values() if s.css in expected]) == len(expected)  # one per file
    assert inline_cdn_stylesheets(doc) == 0


def test_setup_notebook_is_a_no_op_outside_ipython():
    from panel.io import notebook

    from dashboards.notebook import setup_notebook

    original = notebook.diff
    setup_notebook()
    assert notebook.diff is original


def test_the_dashboard_cell_carries_the_served_pages_accessibility_script():
    """Outside a server session (a notebook cell) no document_ready callback runs: the dashboard's panel holds
    the component that runs the same script (assets/a11y.js) with the same slider steps."""
    from dashboards.accessibility import A11Y_JS, AccessibilityScript, slider_keys
    from dashboards.dashboard import RolloverDashboard

    scripts = RolloverDashboard().__panel__().select(AccessibilityScript)
    assert len(scripts) == 1
    assert A11Y_JS in scripts[0]._esm
    assert scripts[0].keyboard_steps == slider_keys()
