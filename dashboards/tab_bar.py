"""The dashboard's tab bar as one page element: :class:`TabBar`.

A row of ``role="tab"`` buttons in a ``role="tablist"`` (``assets/tab_bar.js``), following the
WAI-ARIA Tabs pattern: the selected tab is the bar's one Tab stop, the arrow keys and Home/End move
the focus along the bar, Enter or Space (or a click) opens the focused tab. Only ``active`` goes to
the server; what each tab shows is the dashboard's business (it keeps a Column per tab and shows the
active one). One Panel object and one Bokeh model, where Panel's Tabs made a panel model per tab
and a placeholder per hidden tab (about twenty models per session), and the page's accessibility
script had to add the roles and keys to Bokeh's tab bar after each rebuild.
"""
from __future__ import annotations

import param
from panel.custom import JSComponent

from rollover.resources import read_asset_text

__all__ = ["TabBar", "TAB_BAR_CSS"]

#: The bar: tabs that wrap onto a second row at narrow widths (none hidden beyond the edge), the open
#: one underlined; contrast ≥ 4.5:1 for every text.
TAB_BAR_CSS = """
:host { display: block; width: 100%; }
.rv-tablist { display: flex; flex-wrap: wrap; gap: 2px 0; border-bottom: 1px solid #c9ced6; margin: 4px 0 6px 0; }
.rv-tab { font: inherit; font-size: 14px; color: #1a1a1a; background: none; border: none;
          border-bottom: 3px solid transparent; padding: 6px 10px 5px 10px; cursor: pointer; white-space: nowrap; }
.rv-tab:hover { background: #f3f5f8; }
.rv-tab[aria-selected="true"] { border-bottom-color: #0b5cad; color: #0b3f7a; font-weight: bold; }
.rv-tab:focus-visible { outline: 2px solid #0b5cad; outline-offset: -2px; }
"""


class TabBar(JSComponent):
    """A tab bar: ``labels`` in page order, ``active`` the index of the open tab.

    ``len(bar)`` is the number of tabs.
    """

    labels = param.List(default=[], item_type=str, doc="The tabs' names, in page order.")
    active = param.Integer(default=0, doc="Index of the open tab.")
    label = param.String(default="Views", doc="The tab list's accessible name.")

    _esm = read_asset_text("tab_bar.js")
    _stylesheets = [TAB_BAR_CSS]

    def __init__(self, labels, **params):
        params.setdefault("sizing_mode", "stretch_width")
        params.setdefault("margin", 0)
        super().__init__(labels=list(labels), **params)

    def __len__(self):
        return len(self.labels)
