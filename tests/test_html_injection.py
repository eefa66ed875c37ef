"""Markup in user-supplied strings (file names, vehicle names, notes, sources, URL values, CSV cells) stays text
in every HTML the project makes: the report, the fleet report, the tables and the dashboard's panes.

Each view is rendered twice, once with plain strings and once with the payloads; both are parsed with
:mod:`html.parser`. The payload rendering must have exactly the tags and attribute names of the plain one
(the project's own markup), no ``on*`` attribute and no ``javascript:`` URL.
"""
from __future__ import annotations

from dashboards import compare_view as CV
from dashboards.testing import INJECTION_PAYLOADS, live_elements
from dashboards.tables import compare_table_html, html_text, notes_html, vehicle_notes_html
from rollover import Coach
from rollover.vehicle_file import dump_vehicle

from payload_views import fleet_report_with, report_with

PAYLOADS = list(INJECTION_PAYLOADS)


def assert_no_live_element(render):
    """``render(strings)`` with the payloads has the markup of ``render`` with plain strings, and nothing live."""
    live = live_elements(render)
    assert not live, live


def _coach(name, source="", note=""):
    return Coach.paper(name=name, source=source, assumptions={"body_height": note} if note else {})


def test_html_text_escapes_for_content_and_quoted_attributes():
    assert html_text('<a href="x">&\'') == "&lt;a href=&quot;x&quot;&gt;&amp;&#x27;"
    assert html_text(3.5) == "3.5"


def test_the_report_shows_names_notes_and_sources_as_text():
    assert_no_live_element(report_with)


def test_the_fleet_report_shows_csv_cells_as_text():
    assert_no_live_element(fleet_report_with)


def test_the_tables_show_labels_notes_and_sources_as_text():
    def render(s):
        coaches = [_coach(s[0]), _coach(s[1]), _coach(s[2])]
        rows = CV.compare_rows(coaches, s[:3], 4.0)
        return (compare_table_html(rows) + vehicle_notes_html(source=s[3], assumptions={s[4]: s[5]}, notes=[s[6]])
                + notes_html([s[0]], error=s[1]))
    assert_no_live_element(render)


def test_the_dashboard_panes_show_file_names_and_url_values_as_text():
    from dashboards import create_dashboard
    from dashboards.url_state import parse_query

    def render(s):
        dash = create_dashboard()
        dash.scenario.n_durations = 20
        parts = []
        labels = [dash.load_vehicle_file(dump_vehicle(_coach(s[i + 1], source=s[i]), notes=[s[i + 2]]).encode(),
                                         f"{s[i]}.json") for i in range(3)]
        parts.append(dash.control_notes.texts["vehicle_notes"])
        dash.widgets["compare"].value = [CV.CURRENT] + labels
        dash.scheduler.update(dash.compare_view)
        parts.append(dash.compare_view.table.object)
        dash.load_vehicle_file(b"{not json", f"{s[3]}.json")  # a bad file: the message names it
        parts.append(dash.vehicle.message.object)
        _, messages = parse_query({"cg_height": [s[4]], "preset": [s[5]], "compare": [s[6]]}, (), ())
        dash.show_url_messages(messages)
        parts.append(dash.url_check.object)
        # the Compare choices: Choices.js renders an option's text as HTML
        parts.append("".join(f"<span>{text}</span>" for text in dash.widgets["compare"].labels if "File:" in text))
        return "".join(parts)
    assert_no_live_element(render)
