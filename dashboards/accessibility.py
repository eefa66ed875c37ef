"""What makes the served page usable from the keyboard, with a screen reader and on a phone.

- :data:`A11Y_JS` (``assets/a11y.js``), run by a Bokeh ``CustomJS`` when the document is ready:
  accessible names on slider handles, icon-only buttons and file inputs, which BokehJS and Panel do
  not set (the tab bar, :mod:`dashboards.tab_bar`, has the WAI-ARIA Tabs pattern of its own).
  No network: the script is in the page.
  In a notebook cell, where no ``document_ready`` callback runs, :func:`notebook_script` runs it.
- :data:`PAGE_TEMPLATE`: Panel's page with a ``<meta name="viewport">`` tag and the app inside a
  ``<main>`` landmark.
- :data:`LAYOUT_CSS`: the sidebar beside the views, stacked above them below 900 px.
"""
from __future__ import annotations

import functools

import param
from bokeh.models import CustomJS
from panel.custom import JSComponent

from rollover.parameters import PARAMETERS
from rollover.resources import read_asset_text

__all__ = ["A11Y_JS", "PAGE_TEMPLATE", "LAYOUT_CSS", "WRAP_CSS", "NARROW_CSS", "ALERT_CSS", "FILE_INPUT_CSS", "a11y_callback", "install_page",
           "notebook_script", "AccessibilityScript",
           "slider_keys"]

A11Y_JS = read_asset_text("a11y.js")

#: Panel's page (``{% extends base %}`` is added by Panel) with a viewport tag and a main landmark.
PAGE_TEMPLATE = ('{% block postamble %}<meta name="viewport" content="width=device-width, initial-scale=1">'
                 '{% endblock %}{% block contents %}<main aria-label="Coach tripped rollover">{{ super() }}</main>'
                 '{% endblock %}')

#: The top Row (its children in the DOM: the views, then the sidebar, so the tabs come early in the
#: focus order): drawn as sidebar | views, and below 900 px the sidebar above the views.
LAYOUT_CSS = """
:host { flex-direction: row-reverse !important; }
@media (max-width: 900px) {
  :host { flex-direction: column-reverse !important; min-width: 0 !important; height: auto !important; }
  .rv-sidebar, .rv-main { width: auto !important; min-width: 0 !important; max-width: 100% !important;
                          height: auto !important; flex: none !important; }
}
"""
#: A Row whose children wrap below one another when the page is narrow.
WRAP_CSS = "@media (max-width: 900px) { :host { flex-wrap: wrap !important; min-width: 0 !important; } }"
#: Panel's warning Alert with a darker text (its own #997404 on #fff3cd is 3.9:1; this is 7:1).
ALERT_CSS = ":host(.alert-warning) { color: #5c4503 !important; } :host(.alert-warning) * { color: inherit !important; }"
#: A file input that stays inside its own box (the browser's native control is wider than the 160 px it gets).
FILE_INPUT_CSS = "input[type=file] { width: 100%; max-width: 100%; overflow: hidden; text-overflow: ellipsis; }"
#: A layout that may be narrower than the sum of its children's minimum widths on a narrow page.
NARROW_CSS = "@media (max-width: 900px) { :host { min-width: 0 !important; max-width: 100% !important; } }"


def slider_keys(table=PARAMETERS):
    """One arrow key's step of each declared slider in its display unit
    (:attr:`~rollover.parameters.Parameter.keyboard_step`), by the CSS class of its Panel slider
    (``rv-w-<name>``): what :data:`A11Y_JS` gives such a slider wherever it is shown (a notebook cell shows
    the dashboard's sliders; the sidebar's own cards step their native inputs themselves,
    :mod:`dashboards.control_card`)."""
    return {f"rv-w-{p.name}": p.keyboard_step for p in table if p.control == "slider"}


def a11y_callback():
    """The ``CustomJS`` that runs :data:`A11Y_JS` (for ``document.js_on_event("document_ready", ...)``)."""
    return CustomJS(args=dict(keyboard_steps=slider_keys()), code=A11Y_JS)


class AccessibilityScript(JSComponent):
    """A zero-size component whose ``render`` runs :data:`A11Y_JS` (see :func:`notebook_script`)."""

    keyboard_steps = param.Dict(default={}, doc="Slider CSS class -> one arrow key's step (display unit).")
    _esm = ("export function render({ model }) {\n"
            "  const keyboard_steps = model.keyboard_steps\n"
            "  // after the cell's other views are built (this one may come first)\n"
            "  setTimeout(() => {\n" + A11Y_JS + "\n  }, 0)\n}\n")


def notebook_script():
    """The accessibility script for a dashboard displayed outside a server session (a notebook cell), where
    the ``document_ready`` callback of :func:`install_page` never runs: an :class:`AccessibilityScript`,
    whose ``render`` runs wherever its view is built (JupyterLab, VS Code). The script is module text in
    the model: no network."""
    return AccessibilityScript(keyboard_steps=slider_keys(), width=0, height=0, margin=0,
                               css_classes=["rv-a11y-script"], sizing_mode="fixed")


@functools.lru_cache(maxsize=None)
def _page_template():
    """:data:`PAGE_TEMPLATE`, compiled once for every page a server renders."""
    from .panel_compat import compiled_page_template
    return compiled_page_template(PAGE_TEMPLATE)


def install_page(doc):
    """Give a served session's document the page template, the accessibility script and the upload's
    size check in the browser (:mod:`dashboards.upload_limit`)."""
    from .upload_limit import install_upload_limit

    doc.template = _page_template()
    doc.js_on_event("document_ready", a11y_callback())
    install_upload_limit(doc)
