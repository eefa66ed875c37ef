"""The sentences the views show come from rollover.notes: written once, rendered everywhere."""
from __future__ import annotations

import io
import re

import pytest

from rollover import Coach, Scenario, notes, presets
from rollover.cli import main
from rollover.coach import MODEL_PARAMETERS

#: Python identifiers of the vehicle parameters that hold an underscore (what a page must not show).
IDENTIFIERS = [name for name in MODEL_PARAMETERS if "_" in name]


def _table_text(*args):
    out = io.StringIO()
    assert main(["table", *args], out=out) == 0
    return out.getvalue()


@pytest.mark.parametrize("args,source", [((), "measured"), (("--inertia-source", "k1", "--k1", "1/3"), "k1")])
def test_the_inertia_sentence_is_written_once(args, source):
    """The CLI table, the table's CVS row and the inertia control say the same sentence."""
    coach = Coach.paper(inertia_source=source, k1=1 / 3 if source == "k1" else 0.404)
    sentence = notes.inertia_text(coach.inertia_source, coach.effective_roll_inertia, coach.k1, coach.effective_k1)
    # by hand: measured 11529 kg m², k1 = 11529/(10138 (0.99755² + 1.083²)) = 0.525; 1/3: 10138·2.16800/3 = 7326
    assert sentence == {"measured": "I_xx = 11,529 kg m² (measured; effective k₁ = 0.525)",
                        "k1": "I_xx = 7,326 kg m² (from k₁ = 0.333333: k₁ m (T²/4 + H_g²))"}[source]
    assert sentence in _table_text(*args)
    row = Scenario(coach=coach).critical_speed_table()[0]
    assert row["key"] == "CVS" and sentence in row["explanation"]
    assert sentence in notes.inertia_note(coach)


def test_the_outcome_sentence_is_written_once():
    s = Scenario()
    outcome = s.outcome()
    sentence = notes.outcome_sentence(15, outcome.sentence)
    assert sentence == "At V_y0 = 15 km/h the coach stays upright (CVS = 16.68 km/h, V2 = 41.22 km/h; §3.2 simulation)."
    assert sentence in _table_text()
    from dashboards.tables import outcome_html

    assert re.sub(r"<[^>]+>", "", outcome_html(15, outcome)) == sentence


def test_no_python_identifier_reaches_the_vehicle_notes():
    """The assumed values are named by their labels ("Body height H"), not "body_height"."""
    from dashboards.tables import vehicle_notes_html

    coach = Coach.paper()
    texts = [notes.provenance_note(coach.source, coach.assumptions, coach.g),
             vehicle_notes_html(coach.source, coach.assumptions, presets.notes("GMC PD-4107 intercity coach, empty"))]
    texts += presets.notes("School bus (McHenry, Ref. 24)")
    for text in texts:
        assert not [name for name in IDENTIFIERS if name in text], text
    assert "Body height H: not given in the paper" in texts[0] and "Impact height H_p:" in texts[0]
    assert "Body height H (assumed): not in the bus-properties source" in texts[1]


def test_no_python_identifier_reaches_the_dashboards_text():
    from dashboards import create_dashboard

    dash = create_dashboard()
    panes = dash.__panel__().select(lambda o: isinstance(getattr(o, "object", None), str))  # every text in the page
    # the text a reader sees (markup stripped: an attribute such as data-basis="cg_height" is not shown)
    shown = {f"{type(p).__name__} {' '.join(p.css_classes)} {i}": re.sub(r"<[^>]*>", " ", p.object)
             for i, p in enumerate(panes)}
    # the sidebar's notes, control labels and card titles (drawn by its control card, not panes)
    shown |= {f"note {k}": re.sub(r"<[^>]*>", " ", text) for k, text in dash.control_notes.texts.items()}
    cards = {id(card): card for card in dash.control_cards.values()}.values()
    shown |= {f"control {item['key']}": item["label"] for card in cards for item in card.items}
    shown |= {f"card {title}": title for card in cards for title in card.titles}
    assert "Body height H" in shown["note preset"] and "Mass m [kg]" in shown["control mass"]
    leaks = {key: [n for n in IDENTIFIERS if n in text] for key, text in shown.items()}
    assert {k: v for k, v in leaks.items() if v} == {}
