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
    # the walk reached the sidebar, the tabs, Compare, Uncertainty, the motion player and the upload
    assert {"FloatSlider", "FloatInput", "RadioButtonGroup", "Checkbox", "Select", "MultiChoice", "IntInput",
            "RangeSlider", "Player", "FileInput", "Tabs", "GroupedSlider"} <= kinds, kinds
    grouped = {r["control"] for r in rows if r["widget"] == "GroupedSlider" and r["tried"]}
    assert len(grouped) == 15, grouped  # every sidebar slider, reached through its slider group
    assert len(cases) > 390  # (a sidebar slider and its typed value are one page element, one path)
