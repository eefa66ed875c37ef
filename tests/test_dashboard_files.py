"""Vehicle files in the dashboard (download, upload good and bad), preset provenance, URL state parsing."""
from __future__ import annotations

import json

import pytest

from dashboards import compare_view as CV
from dashboards import create_dashboard
from dashboards.url_state import apply_query, dashboard_query, encode_query, parse_query
from rollover import Coach, presets
from rollover.scenario import COACH_PARAMETERS
from rollover.vehicle_file import dump_vehicle, parse_vehicle_document

BUS = "School bus (McHenry, Ref. 24)"


pytestmark = pytest.mark.dashboard(n_durations=40)  # options of the dash fixture (tests/conftest.py)


def coach_values(c):
    return {k: getattr(c, k) for k in COACH_PARAMETERS + ("source", "assumptions")}


# ---- presets: provenance -------------------------------------------------------------------------
def test_a_real_bus_preset_brings_its_source_assumptions_and_notes(dash):
    dash.preset = BUS
    expected = presets.coach_from_preset(BUS)
    assert coach_values(dash.coach) == coach_values(expected)
    assert dash.coach.assumptions != Coach.paper().assumptions  # not the paper coach's text
    shown = dash.control_notes.texts["vehicle_notes"]
    first = presets.get_preset(BUS).notes[0]
    assert first[:40].replace("'", "&#x27;") in shown
    dash.scheduler.flush_text()
    assert expected.source in dash.control_notes.texts["preset"]
    dash.preset = presets.PAPER_PRESET
    assert coach_values(dash.coach) == coach_values(Coach.paper())


# ---- download ------------------------------------------------------------------------------------
def test_download_is_the_current_vehicle_and_loads_back(dash):
    dash.preset = BUS
    dash.coach.mass = 11111.0
    text = dash.vehicle.vehicle_file().getvalue().decode()
    coach, meta = parse_vehicle_document(text)
    assert coach_values(coach) == coach_values(dash.coach)
    assert meta["notes"] == presets.notes(BUS)
    assert json.loads(text)["source"] == dash.coach.source


# ---- upload --------------------------------------------------------------------------------------
def test_a_good_file_is_applied_in_one_batch_with_its_notes(dash):
    other = Coach.paper(name="My bus", mass=12000.0, cg_height=1.25, track=2.1, source="my measurements",
                        assumptions={"body_height": "guessed"})
    refreshes = []
    original = dash.scheduler.refresh
    dash.scheduler.refresh = lambda *a, **k: (refreshes.append(1) if not dash.scheduler.suspended else None,
                                              original(*a, **k))
    label = dash.load_vehicle_file(dump_vehicle(other, notes=["weighed 2025"]).encode(), "mybus.json")
    assert len(refreshes) == 1  # one batch, one refresh
    assert coach_values(dash.coach) == coach_values(other)
    assert "weighed 2025" in dash.control_notes.texts["vehicle_notes"]
    assert dash.vehicle.message.visible is False
    assert label == "File: mybus.json" and label in dash.widgets["compare"].options
    dash.widgets["compare"].value = [CV.CURRENT, label]
    coaches, labels = dash.compared_vehicles()
    assert coach_values(coaches[1]) == coach_values(other)
    # the report names the file's source, not a preset's
    from dashboards.report import report_html
    page = report_html(dash.scenario, preset=dash.vehicle.origin, vehicle_notes=dash.vehicle.notes)
    assert "my measurements" in page and "weighed 2025" in page


BAD = {
    "not json": (b"{not json", "not a JSON vehicle file"),
    "unknown key": (None, "'colour'"),
    "missing key": (None, "'parameters.mass'"),
    "wrong type": (None, "'parameters.cg_height'"),
    "out of bounds": (None, "'parameters.track'"),
    "empty": (b"", "empty file"),
}


def _bad_doc(kind):
    doc = Coach.paper().to_dict()
    if kind == "unknown key":
        doc["colour"] = "red"
    elif kind == "missing key":
        del doc["parameters"]["mass"]
    elif kind == "wrong type":
        doc["parameters"]["cg_height"] = "tall"
    elif kind == "out of bounds":
        doc["parameters"]["track"] = 99.0
    return json.dumps(doc).encode()


@pytest.mark.parametrize("kind", list(BAD))
def test_a_bad_file_shows_one_line_and_changes_nothing(dash, kind):
    data, fragment = BAD[kind]
    data = _bad_doc(kind) if data is None else data
    dash.preset = BUS
    before = coach_values(dash.coach)
    options = list(dash.widgets["compare"].options)
    assert dash.load_vehicle_file(data, "bad.json") is None
    assert coach_values(dash.coach) == before
    message = dash.vehicle.message
    assert message.visible and "\n" not in message.object
    assert fragment.replace("'", "&#x27;") in message.object and message.object.startswith("bad.json")
    assert list(dash.widgets["compare"].options) == options


def test_the_upload_widget_is_wired(dash):
    w = dash.widgets["vehicle_upload"]
    assert w.accept == ".json"
    w.filename = "w.json"
    w.value = dump_vehicle(Coach.paper(cg_height=1.3)).encode()
    assert dash.coach.cg_height == 1.3


# ---- the URL state (parsing and applying; the browser test checks the page address) ----------------
def test_query_parsing_refuses_bad_values_one_by_one():
    values, messages = parse_query({"cg_height": ["1.2"], "track": ["abc"], "mass": ["1e9"], "preset": ["nope"],
                                    "variant": ["energy-consistent"], "n_durations": ["12.5"],
                                    "lateral_speed": ["nan"], "backend": ["webgl"]},
                                   tab_keys=["obstacle_vy0", "compare"], compare_choices=["current"])
    assert values == {"cg_height": 1.2, "variant": "energy-consistent"}
    text = "\n".join(messages)
    assert "track [m] must be a number (got 'abc')" in text
    assert "mass [kg] must be between 500 and 60000 (got 1e9)" in text
    assert "preset must be one of" in text and "n_durations [-] must be a whole number" in text
    assert "lateral_speed [m/s] must be a finite number" in text
    assert all("using the default for" in m for m in messages) and len(messages) == 5


def test_a_query_takes_a_preset_by_short_name_or_title():
    short, _ = parse_query({"preset": ["school-bus"], "mass": ["45000"]})
    title, _ = parse_query({"preset": ["School bus (McHenry, Ref. 24)"]})
    assert short["preset"] == title["preset"] == "School bus (McHenry, Ref. 24)"
    assert short["mass"] == 45000.0  # beyond the slider's 30000 kg, inside the physical range


def test_a_query_round_trips_through_the_dashboard(dash):
    dash.preset = BUS
    dash.coach.cg_height = 1.3
    dash.scenario.lateral_speed = 5.5
    dash.widgets["compare"].value = [CV.CURRENT, presets.PAPER_PRESET]
    dash.tabs.active = dash.tab_keys.index("compare")
    q = dashboard_query(dash)
    assert q["cg_height"] == "1.3" and q["lateral_speed"] == "5.5" and q["tab"] == "compare"
    assert q["compare"] == ["current", presets.PAPER_PRESET]
    assert encode_query(q).startswith("?preset=School+bus")
    fresh = create_dashboard()
    assert apply_query(fresh, {k: v if isinstance(v, list) else [v] for k, v in q.items()}) == []
    assert dashboard_query(fresh) == q


def test_a_bad_url_value_falls_back_to_the_default(dash):
    messages = apply_query(dash, {"preset": [BUS], "cg_height": ["-3"], "lateral_speed": ["4.17"]})
    assert dash.coach.cg_height == presets.coach_from_preset(BUS).cg_height
    assert dash.scenario.lateral_speed == 4.17
    assert len(messages) == 1 and messages[0].startswith("cg_height [m] must be between 0.3 and 3")
    dash.show_url_messages(messages)
    assert dash.url_check.visible and "cg_height [m]" in dash.url_check.object
