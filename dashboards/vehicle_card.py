"""The sidebar's Vehicle card as a view of the scenario's coach: the preset, reset, the vehicle file
download and upload, the file's message and the vehicle's notes (:class:`VehicleCard`); the sidebar's
control card draws them (:func:`dashboards.page_layout.control_cards`).

It keeps where the current vehicle came from (a preset's name or an uploaded file's label) and
that origin's notes and sources, for the vehicle file and the report. Applying a preset or a file
is the dashboard's (one batch of changes); reading and checking a file is :mod:`dashboards.vehicle_io`'s.
"""
from __future__ import annotations

import io

import panel as pn
import param

from rollover import Scenario, presets
from rollover.notes import assumption_note

from . import controls as C
from . import lazy_controls as LC
from . import vehicle_io as VIO
from .accessibility import FILE_INPUT_CSS
from .dashboard_common import LazyMessage
from .tables import html_text, vehicle_notes_html

__all__ = ["VehicleCard", "RESET_LABEL"]

#: The reset button's label.
RESET_LABEL = "Reset to paper coach (Table 1)"


class VehicleCard(pn.viewable.Viewer):
    """The Vehicle card's widgets and panes, and the current vehicle's origin.

    Parameters
    ----------
    preset_control : dashboards.lazy_controls.LazyControl or panel widget
        The preset choice (the dashboard's ``preset`` parameter), drawn by the control card.
    on_reset : callable
        Called by the reset button.
    on_file : callable
        ``on_file(data, filename)`` applies an uploaded vehicle file.
    guard : callable, optional
        ``guard(widget, checks)`` guards the reset button when it is made (its first press):
        :meth:`dashboards.controls.InputGuard.add`.
    """

    scenario = param.ClassSelector(class_=Scenario, doc="The scenario whose coach is the vehicle.")

    def __init__(self, preset_control, on_reset, on_file, origin=presets.PAPER_PRESET, guard=None, **params):
        super().__init__(**params)
        self.uploaded = {}  # compare label -> (coach, metadata) of each uploaded vehicle file
        self.origin = origin  # preset name, or the uploaded file's label
        self.notes = presets.notes(origin)
        self.sources = presets.get_preset(origin).sources
        self.preset_control = preset_control

        def make_reset():
            button = pn.widgets.Button(label=RESET_LABEL, color="default", css_classes=["rv-w-reset"],
                                       sizing_mode="stretch_width")
            button.on_click(on_reset)
            return button if guard is None else guard(button, {"clicks": C.press_check(RESET_LABEL)})
        #: The reset button, drawn by the control card; its Panel Button made on first press (or look-up).
        self.reset_control = LC.ButtonControl(RESET_LABEL, make_reset)
        self.download = pn.widgets.FileDownload(
            callback=self.vehicle_file, filename="vehicle.json", label="Download vehicle", embed=False,
            color="default", css_classes=["rv-w-vehicle_download"], width=140)
        self.upload = pn.widgets.FileInput(accept=VIO.UPLOAD_ACCEPT, multiple=False,
                                           css_classes=["rv-w-vehicle_upload"], width=130,
                                           stylesheets=[FILE_INPUT_CSS])
        self._on_file = on_file
        self.upload.param.watch(self._on_upload, "value")
        self.message_slot = LazyMessage(lambda: pn.pane.Alert("", alert_type="danger", visible=False,
                                                          sizing_mode="stretch_width", css_classes=["rv-vehicle-message"]))

    @property
    def preset(self):
        """The preset's Select widget (made on first use)."""
        control = self.preset_control
        return control.widget if isinstance(control, LC.LazyControl) else control

    @property
    def reset(self):
        """The reset Button (made on first use)."""
        return self.reset_control.widget

    def set_origin(self, origin, notes, sources=None):
        """Where the current vehicle came from: a preset name or a file label, its notes and sources."""
        self.origin = origin
        self.notes = list(notes or [])
        self.sources = dict(sources or (presets.get_preset(origin).sources if origin in presets.preset_names()
                                        else {}))

    def notes_text(self):
        assumed = {assumption_note(k, str(v)) for k, v in (self.scenario.coach.assumptions or {}).items()}
        notes = [n for n in self.notes if n not in assumed]
        return vehicle_notes_html(notes=notes) if notes else ""

    @property
    def message(self):
        """The vehicle file widgets' message (a pane made on first use)."""
        return self.message_slot.pane

    def show_message(self, text):
        """Show (or, with "", hide) the one-line message of the vehicle file widgets."""
        self.message_slot.show(html_text(text))

    def vehicle_file(self):
        """The "Download vehicle" callback: the current vehicle as a vehicle file (JSON)."""
        try:
            text = VIO.vehicle_json(self.scenario.coach, notes=self.notes, sources=self.sources)
        except (TypeError, ValueError) as exc:
            self.show_message(f"Cannot save this vehicle: {exc}")
            text = ""
        return io.BytesIO(text.encode("utf-8"))

    def read_file(self, data, filename):
        """(coach, metadata, compare label) of an uploaded vehicle file, kept in :attr:`uploaded`; on a
        bad file its message is shown and None returned."""
        try:
            coach, meta = VIO.read_upload(data, filename)
        except ValueError as exc:
            self.show_message(str(exc))
            return None
        self.show_message("")
        label = f"File: {filename}"
        i = 2
        while label in self.uploaded:
            label, i = f"File: {filename} ({i})", i + 1
        self.uploaded[label] = (coach, meta)
        return coach, meta, label

    def _on_upload(self, event):
        if event.new is not None:
            self._on_file(event.new, self.upload.filename or "vehicle.json")

    def files_row(self):
        return pn.Row(self.download, self.upload)
