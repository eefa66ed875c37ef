"""The coach's cross-section as an SVG drawing (the paper's Figs 1 and 9), redrawn on every change.

The points come from :func:`rollover.cross_section.cross_section_points`; this module only draws
them. A drawing, not a chart (no axes, tools or hover), so it is plain SVG markup in an HTML pane:
one page element where a Bokeh plot was about 30 models per session, painted by the browser
without a canvas, scaled to any width by its ``viewBox``, and read by a screen reader as one image
whose name says the dimensions. The dashboard, the notebook and the static report show the same markup.
"""
from __future__ import annotations

import html
import math

from rollover.cross_section import cross_section_points
from rollover.notes import speed_kmh_text

__all__ = ["CrossSectionFigure", "TITLE"]

TITLE = "The coach seen from behind (Figs 1 and 9)"
BODY_FILL, BODY_LINE = "#d6e6f5", "#1f4e79"
CURB_FILL, CURB_LINE = "#9e9e9e", "#616161"
CG_COLOR, PIVOT_COLOR, PUSH_COLOR, SPEED_COLOR = "#111111", "#b35900", "#8b1a1a", "#1a5e20"
DIM_COLOR = "#555555"
#: The marked points: label, marker, colour, text offset [px] (right, up), text alignment.
POINTS = (("A", "triangle", PIVOT_COLOR, 6, -16, "left"), ("B", "square", BODY_LINE, 6, 4, "left"),
          ("C", "square", BODY_LINE, -6, -16, "right"), ("D", "square", BODY_LINE, -6, 4, "right"),
          ("CG", "circle_cross", CG_COLOR, -8, -16, "right"), ("P", "diamond", PUSH_COLOR, 7, -6, "left"))
_POINT_TEXT = {"A": "A (pivot)"}
#: The dimension lines, in drawing order.
DIMENSIONS = ("T", "H_g", "H", "H_p", "h")
#: The V_y0 arrow's length per km/h, as a share of the track T.
ARROW_PER_KMH = 0.9 / 60.0
#: Width of the drawing in its own units (px at full size); its height follows the coach's proportions.
VIEW_WIDTH = 440.0
_MARKER_SIZE, _HEAD = 11.0, 12.0
_ANCHOR = {"left": "start", "center": "middle", "right": "end"}


def _f(value):
    return f"{value:.1f}"


def _marker(kind, x, y, color):
    r = _MARKER_SIZE / 2
    if kind == "triangle":
        shape = f'<polygon points="{_f(x)},{_f(y - r)} {_f(x + r)},{_f(y + r * 0.8)} {_f(x - r)},{_f(y + r * 0.8)}"/>'
    elif kind == "diamond":
        shape = f'<polygon points="{_f(x)},{_f(y - r)} {_f(x + r)},{_f(y)} {_f(x)},{_f(y + r)} {_f(x - r)},{_f(y)}"/>'
    elif kind == "circle_cross":
        return (f'<circle cx="{_f(x)}" cy="{_f(y)}" r="{_f(r)}" fill="#ffffff" stroke="{color}" stroke-width="1.5"/>'
                f'<path d="M{_f(x - r)} {_f(y)}H{_f(x + r)}M{_f(x)} {_f(y - r)}V{_f(y + r)}" stroke="{color}" '
                'stroke-width="1.5"/>')
    else:
        shape = f'<rect x="{_f(x - r * 0.8)}" y="{_f(y - r * 0.8)}" width="{_f(r * 1.6)}" height="{_f(r * 1.6)}"/>'
    return shape.replace("/>", f' fill="{color}"/>', 1)


def _arrow(x0, y0, x1, y1, color):
    """A line from (x0, y0) to (x1, y1) [px] with an open V head at its end."""
    angle = math.atan2(y1 - y0, x1 - x0)
    wings = [(x1 - _HEAD * math.cos(angle + s * 0.45), y1 - _HEAD * math.sin(angle + s * 0.45)) for s in (1, -1)]
    head = " ".join(f"{_f(a)},{_f(b)}" for a, b in (wings[0], (x1, y1), wings[1]))
    return (f'<line x1="{_f(x0)}" y1="{_f(y0)}" x2="{_f(x1)}" y2="{_f(y1)}" stroke="{color}" stroke-width="3"/>'
            f'<polyline points="{head}" fill="none" stroke="{color}" stroke-width="2.5"/>')


def _text(x, y, text, color, align="left", dx=0.0, dy=0.0):
    """A label at (x, y) [px], moved ``dx`` right and ``dy`` up, its baseline at the point (as a Bokeh label)."""
    return (f'<text x="{_f(x + dx)}" y="{_f(y - dy)}" fill="{color}" text-anchor="{_ANCHOR[align]}">'
            f"{html.escape(text)}</text>")


class CrossSectionFigure:
    """The upright coach drawn from T, H_g, H, H_p and h, with V_y0 and the push as arrows.

    ``update(coach, lateral_speed_kmh)`` redraws it (attributes ``track``, ``cg_height``,
    ``body_height``, ``impact_height``, ``trip_height`` of a :class:`rollover.Coach`).

    Attributes
    ----------
    svg : str
        The drawing: an ``<svg role="img">`` whose accessible name is :attr:`description`.
    html : str
        The drawing under its title (a ``<figure>`` with a caption), as the page shows it.
    labels : list of str
        The drawing's texts, in drawing order (points, dimensions, arrows).
    outline : list of (float, float)
        The body's corners in the road frame [m]: tripped-side wheel, B, D, C.
    description : str
        The drawing in one sentence: its dimensions and V_y0.
    """

    def __init__(self, coach, lateral_speed_kmh, *, max_width=480, min_width=280):
        self.max_width, self.min_width = max_width, min_width
        self.update(coach, lateral_speed_kmh)

    def update(self, coach, lateral_speed_kmh):
        c = coach
        p = cross_section_points(c.track, c.cg_height, c.body_height, c.impact_height, c.trip_height)
        T, H, h = c.track, c.body_height, c.trip_height
        (curb_y, _), (cg_y, cg_z), (_, hp) = p["curb_top"], p["CG"], p["P"]
        v = max(float(lateral_speed_kmh), 0.0)
        length, push = ARROW_PER_KMH * v * T, 0.45 * T
        left, right = -T - 0.12 * T, curb_y + 0.12 * T
        # the frame: what must be in view, the labels and the push arrow included; one scale for both axes
        y_min, y_max, z_min, z_max = -T - push - 0.35 * T, right + 0.75 * T, -0.6, H + 0.35
        scale = VIEW_WIDTH / (y_max - y_min)
        height = (z_max - z_min) * scale

        def at(y, z):
            return (y - y_min) * scale, (z_max - z) * scale

        def polygon(points, fill, line):
            coords = " ".join(f"{_f(a)},{_f(b)}" for a, b in (at(*q) for q in points))
            return f'<polygon points="{coords}" fill="{fill}" stroke="{line}" stroke-width="2"/>'

        self.outline = [p[k] for k in ("wheel", "B", "D", "C")]
        parts = [f'<line x1="0" y1="{_f(at(0, 0)[1])}" x2="{_f(VIEW_WIDTH)}" y2="{_f(at(0, 0)[1])}" '
                 'stroke="#333333" stroke-width="2"/>',
                 polygon(self.outline, BODY_FILL, BODY_LINE),
                 polygon([(0.0, 0.0), (curb_y, 0.0), (curb_y, h), (0.0, h)], CURB_FILL, CURB_LINE)]
        labels = []
        dims = {  # (y0, z0, y1, z1, label position, text, alignment, offsets [px])
            "T": (-T, -0.25, 0.0, -0.25, (-T / 2, -0.25), f"T = {T:.3f} m", "center", (0, -16)),
            "H_g": (cg_y, 0.0, cg_y, cg_z, (cg_y, cg_z / 2), f"H_g = {c.cg_height:.3f} m", "left", (5, 0)),
            "H": (right, 0.0, right, H, (right, H / 2), f"H = {H:.2f} m", "left", (5, 0)),
            "H_p": (left, 0.0, left, hp, (left, hp / 2), f"H_p = {hp:.2f} m", "right", (-5, 0)),
            "h": (curb_y, 0.0, curb_y, h, (curb_y, 0.0), f"curb h = {h:.3f} m", "left", (5, 2)),
        }
        for key in DIMENSIONS:
            y0, z0, y1, z1, (ty, tz), text, align, (dx, dy) = dims[key]
            (a, b), (a1, b1) = at(y0, z0), at(y1, z1)
            parts.append(f'<line x1="{_f(a)}" y1="{_f(b)}" x2="{_f(a1)}" y2="{_f(b1)}" stroke="{DIM_COLOR}" '
                         'stroke-width="1" stroke-dasharray="6 4"/>')
            parts.append(_text(*at(ty, tz), text, DIM_COLOR, align, dx, dy))
            labels.append(text)
        # the arrows: V_y0 at the CG toward the edge A; the push at P (§2.2), toward A
        if length > 1e-9:
            parts.append(_arrow(*at(cg_y, cg_z), *at(cg_y + length, cg_z), SPEED_COLOR))
        parts.append(_arrow(*at(-T - push, hp), *at(-T - 0.02 * T, hp), PUSH_COLOR))
        speed = f"V_y0 = {speed_kmh_text(v)} km/h"
        parts.append(_text(*at(cg_y + max(length, 0.05 * T) / 2, cg_z), speed, SPEED_COLOR, "center", 0, 8))
        parts.append(_text(*at(-T - push, hp), "push F_T (§2.2)", PUSH_COLOR, "left", 0, 8))
        for name, marker, color, dx, dy, align in POINTS:
            x, y = at(*p[name])
            text = _POINT_TEXT.get(name, name)
            parts.append(_marker(marker, x, y, color))
            parts.append(_text(x, y, text, color, align, dx, dy))
            labels.append(text)
        labels += [speed, "push F_T (§2.2)"]
        self.labels = labels
        self.description = (f"{TITLE}: track T = {T:.3f} m, CG height H_g = {c.cg_height:.3f} m, body height "
                            f"H = {H:.2f} m, impact point P at H_p = {hp:.2f} m, curb h = {h:.3f} m; sliding "
                            f"toward the curb at V_y0 = {speed_kmh_text(v)} km/h, tipping about its edge A.")
        self.svg = (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_f(VIEW_WIDTH)} {_f(height)}" '
                    f'role="img" aria-label="{html.escape(self.description)}" '
                    'style="width:100%;height:auto;display:block" font-family="sans-serif" font-size="13">'
                    f"<title>{html.escape(self.description)}</title>{''.join(parts)}</svg>")
        self.html = (f'<figure class="rv-cross-section-figure" style="margin:0;max-width:{self.max_width}px;'
                     f'min-width:{self.min_width}px"><figcaption style="font:bold 13px sans-serif;margin:4px 0">'
                     f"{html.escape(TITLE)}</figcaption>{self.svg}</figure>")
