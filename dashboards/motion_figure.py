"""The §3.2 motion figure: the coach's cross-section rolling over the pivot A, a frame at a time, drawn in the
browser from all the frames it holds (plain Bokeh, usable without a server; the builders it shares are in
:mod:`dashboards.figures`)."""
from __future__ import annotations

import numpy as np

from .figures import ROLLOVER_FILL, _bokeh, _legend_item, _new_figure

__all__ = ["MotionFigure"]


class MotionFigure:
    """The coach's cross-section (polygon), the pivot A, the CG and its path, and the ground.

    All frames live in the ``motion:frames`` source; a frame index (a Bokeh Slider or a Panel
    Player linked with :meth:`js_frame_callback`) picks the drawn frame in the browser, with no
    server round trip. :meth:`set_frame` does the same from Python.
    """

    FRAME_JS = """
const i = Math.max(0, Math.min(frames.data.t.length - 1, Math.round(cb_obj.value)));
if (frames.data.t.length == 0) { return; }
body.data = {y: frames.data.poly_y[i], z: frames.data.poly_z[i]};
cg.data = {y: [frames.data.cg_y[i]], z: [frames.data.cg_z[i]]};
label.text = `t = ${frames.data.t[i].toFixed(3)} s · roll ${frames.data.roll_deg[i].toFixed(1)}° · ${frames.data.phase[i]}`;
"""

    def __init__(self, data, *, output_backend="canvas", height=380):
        models, _ = _bokeh()
        self.fig = fig = _new_figure(data["title"], "lateral position y [m]", "height z [m]", log_x=False,
                                     log_y=False, output_backend=output_backend, height=height, name="motion")
        fig.match_aspect = True
        fig.x_range = models.Range1d(-3.0, 9.0)
        fig.y_range = models.Range1d(-0.5, 5.5)
        self.frames = models.ColumnDataSource(self._frames(data), name="motion:frames")
        self.ground = models.ColumnDataSource(dict(y=[-50.0, 50.0], z=[0.0, 0.0]), name="motion:ground")
        self.body = models.ColumnDataSource(dict(y=[], z=[]), name="motion:body")
        self.cg = models.ColumnDataSource(dict(y=[], z=[]), name="motion:cg")
        self.pivot = models.ColumnDataSource(dict(y=[], z=[]), name="motion:pivot")
        items = []
        for label, method, fields, src, look in (
                ("ground", "line", ("y", "z"), self.ground, dict(line_color="#444444", line_width=2)),
                ("CG path", "line", ("cg_y", "cg_z"), self.frames, dict(line_color="#9467bd", line_dash="dashed")),
                ("body cross-section", "patch", ("y", "z"), self.body,
                 dict(fill_color="#aec7e8", fill_alpha=0.8, line_color="#1f77b4", line_width=2)),
                ("trip point A", "scatter", ("y", "z"), self.pivot, dict(marker="triangle", size=12, color="#ff7f0e")),
                ("CG", "scatter", ("y", "z"), self.cg, dict(size=9, color=ROLLOVER_FILL))):
            r = getattr(fig, method)(*fields, source=src, **look)
            items.append(_legend_item(fig, label, method, ("x", "y"), r, **look))
        fig.add_layout(models.Legend(items=items, label_text_font_size="11px", click_policy="hide"), "right")
        self.label = models.Label(x=10, y=10, x_units="screen", y_units="screen", text="", text_font_size="12px")
        fig.add_layout(self.label)
        self.update(data)

    @property
    def figure(self):
        return self.fig

    @staticmethod
    def _frames(data):
        # the roll angle as the label shows it (0.1°), and never "-0.0°" (adding 0.0 turns -0.0 into 0.0)
        return dict(t=np.asarray(data["t"], dtype=float), roll_deg=np.round(np.asarray(data["roll_deg"], dtype=float), 1) + 0.0,
                    cg_y=np.asarray(data["cg_y"], dtype=float), cg_z=np.asarray(data["cg_z"], dtype=float),
                    phase=list(data["phase"]), poly_y=list(data["poly_y"]), poly_z=list(data["poly_z"]))

    @property
    def n_frames(self):
        return len(self.frames.data["t"])

    def update(self, data):
        if self.fig.title.text != data["title"]:
            self.fig.title.text = data["title"]
        self.frames.data = self._frames(data)
        self.pivot.data = dict(y=[data["trip_point"][0]], z=[data["trip_point"][1]]) if data["available"] else dict(y=[], z=[])
        if not data["available"]:
            self.body.data = dict(y=[], z=[])
            self.cg.data = dict(y=[], z=[])
            self.label.text = data.get("reason") or ""
            return
        ys = np.concatenate([np.asarray(p) for p in data["poly_y"]] + [np.asarray(data["cg_y"])])
        zs = np.concatenate([np.asarray(p) for p in data["poly_z"]] + [np.asarray(data["cg_z"])])
        if ys.size:
            pad = 0.5
            self.fig.x_range.start, self.fig.x_range.end = float(np.nanmin(ys)) - pad, float(np.nanmax(ys)) + 3 * pad
            self.fig.y_range.start, self.fig.y_range.end = min(-0.3, float(np.nanmin(zs)) - pad), float(np.nanmax(zs)) + pad
        self.set_frame(0)

    def set_frame(self, i):
        """Draw frame ``i`` (also what the JS callback does in the browser)."""
        d = self.frames.data
        n = len(d["t"])
        if n == 0:
            return
        i = int(max(0, min(n - 1, round(i))))
        self.body.data = dict(y=np.asarray(d["poly_y"][i]), z=np.asarray(d["poly_z"][i]))
        self.cg.data = dict(y=[float(d["cg_y"][i])], z=[float(d["cg_z"][i])])
        self.label.text = f"t = {d['t'][i]:.3f} s · roll {d['roll_deg'][i]:.1f}° · {d['phase'][i]}"

    def js_frame_callback(self):
        """A Bokeh CustomJS that draws frame ``cb_obj.value`` (attach to a slider's ``value``)."""
        models, _ = _bokeh()
        return models.CustomJS(args=dict(frames=self.frames, body=self.body, cg=self.cg, label=self.label),
                               code=self.FRAME_JS)
