"""Views of the ``rollover`` model: the Panel dashboard and the figure builders it shares with reports.

- :mod:`dashboards.figures`: ``figure_data(scenario)`` and ``static_figures(scenario)``, plain Bokeh,
  usable without a server (static HTML export, notebooks, tests).
- :mod:`dashboards.dashboard`: :class:`RolloverDashboard` (a ``pn.viewable.Viewer``) and
  :func:`create_dashboard`, served by ``panel serve app.py``.

Importing this package loads neither Panel nor Bokeh; the attributes below import on first use.
"""
from __future__ import annotations

__all__ = ["create_dashboard", "RolloverDashboard", "figure_data", "static_figures"]


def __getattr__(name):
    if name in ("create_dashboard", "RolloverDashboard"):
        from . import dashboard
        return getattr(dashboard, name)
    if name in ("figure_data", "static_figures"):
        from . import figures
        return getattr(figures, name)
    raise AttributeError(f"module 'dashboards' has no attribute {name!r}")
