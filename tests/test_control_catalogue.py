"""The census of every control's answer to bad client values (benchmarks/control_catalogue.py) cannot rot:
every widget the dashboard's layout holds, found by walking it, answers every bad value with a message naming
the control and its unit and snaps back; none is silent, none accepts it, none logs a traceback."""
from project_scripts import load_script


def _catalogue():
    return load_script("benchmarks/control_catalogue.py")


def test_every_control_refuses_every_bad_value_clearly():
    rows, cases = _catalogue().census()
    bad = [c for c in cases if c["outcome"] != "clear"]
    assert not bad, "\n".join(f"{c['outcome']}: {c['control']} ({c['widget']}.{c['property']}) = {c['value']}: "
                              f"{c['message'][:120]}" for c in bad[:25])
    kinds = {r["widget"] for r in rows if r["tried"]}
    # the walk reached the sidebar (the preset a drop-down list of its card), the tabs, Compare, Uncertainty,
    # the motion player and the upload
    assert {"MultiChoice", "Player", "FileInput", "TabBar", "CardControl (button)", "CardControl (slider)", "CardControl (choice)",
            "CardControl (number)", "CardControl (check)", "CardControl (range)", "CardControl (select)"} <= kinds, kinds
    # every control of the sidebar's cards and of the Uncertainty tab's, reached through its card's page element
    on_cards = {r["control"] for r in rows if r["widget"].startswith("CardControl") and r["tried"]}
    # sidebar: preset, reset, sliders, choices, Δt, log axis; spreads, counts
    assert len(on_cards) == 2 + 15 + 2 + 2 + 1 + 6 + 4, on_cards
    assert len(cases) > 350  # (a slider and its typed value, a range and its two boxes: one control of a card, one path)
