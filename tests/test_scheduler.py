"""The dashboard's scheduler on its own (:mod:`dashboards.scheduler`), with stand-in views: what is
recomputed when, what is stale, what waits for the text delay, and the dashboard built on it."""
from __future__ import annotations

import pytest

import dashboards.scheduler as S


class View:
    """A stand-in view that records its calls."""

    def __init__(self, log, name, built=True, active=True, text=True):
        self.log, self.name, self.built, self.active = log, name, built, active
        if text:
            self.update_text = lambda: log.append(f"text {name}")

    def update(self):
        self.log.append(f"update {self.name}")


@pytest.fixture
def served(monkeypatch):
    """A server session: ``later`` only queues (callback, delay) for the test to run."""
    queued = []
    monkeypatch.setattr(S, "in_server", lambda: True)
    monkeypatch.setattr(S, "later", lambda cb, delay_ms=None: queued.append((cb, delay_ms)))
    return queued


def setup(tab=0):
    log, shown = [], {"tab": tab}
    sch = S.Scheduler(lambda: shown["tab"])
    views = {name: View(log, name) for name in ("a", "slow", "b")}
    sch.add(views["a"], 0)
    sch.add(views["slow"], 0, deferred=True)
    sch.add(views["b"], 1)
    table = View(log, "table")
    sch.always.append(table)
    sch.initial = False
    return sch, views, log, shown


def test_outside_a_server_every_view_is_updated_at_once():
    sch, views, log, _ = setup()
    sch.refresh()
    assert sorted(log) == sorted(f"{k} {n}" for n in ("a", "slow", "b", "table") for k in ("update", "text"))
    assert not any(sch.is_stale(v) for v in views.values())


def test_in_a_server_the_plots_go_first_then_the_deferred_views_then_the_text(served):
    sch, views, log, _ = setup()
    sch.refresh()
    assert log == ["update table", "update a"]  # the shown tab's plots; the text waits
    assert sch.is_stale(views["slow"]) and sch.is_stale(views["b"])
    (tick, none), (text, delay) = served
    assert none is None and delay == S.TEXT_DELAY_MS
    tick()  # a tick later: the deferred view of the shown tab
    assert log[2:] == ["update slow", "text slow"] and not sch.is_stale(views["slow"])
    text()  # the text delay later
    assert sorted(log[4:]) == ["text a", "text table"]
    assert sch.is_stale(views["b"])  # hidden tab: untouched until opened


def test_only_the_last_change_sets_the_text(served):
    sch, _, log, _ = setup()
    sch.refresh()
    sch.refresh()
    texts = [cb for cb, delay in served if delay == S.TEXT_DELAY_MS]
    assert len(texts) == 2
    texts[0]()
    assert not [e for e in log if e.startswith("text")]  # rescheduled by the second change
    texts[1]()
    assert sorted(e for e in log if e.startswith("text")) == ["text a", "text table"]


def test_text_of_a_tab_closed_meanwhile_is_not_set_and_the_view_is_stale(served):
    sch, views, log, shown = setup()
    sch.refresh()
    shown["tab"] = 1
    [cb for cb, delay in served if delay == S.TEXT_DELAY_MS][0]()
    assert "text a" not in log and "text table" in log
    assert sch.is_stale(views["a"])
    shown["tab"] = 0
    sch.tab_opened(0)  # opening the tab again catches up (the deferred view's tick has not run yet)
    assert log[-4:] == ["update a", "text a", "update slow", "text slow"]
    assert not sch.is_stale(views["a"])


def test_a_hidden_or_unbuilt_view_stays_stale():
    log = []
    sch = S.Scheduler(lambda: 0)
    hidden, unbuilt = View(log, "hidden", active=False), View(log, "unbuilt", built=False)
    sch.add(hidden, 0)
    sch.add(unbuilt, 0)
    sch.refresh()
    assert log == [] and sch.is_stale(hidden) and sch.is_stale(unbuilt)
    hidden.active = unbuilt.built = True
    sch.tab_opened(0)
    assert log == ["update hidden", "text hidden", "update unbuilt", "text unbuilt"]


def test_batch_refreshes_once_at_the_end():
    sch, _, log, _ = setup()
    calls = []
    original = sch.refresh
    sch.refresh = lambda *a, **k: (calls.append(sch.suspended), original(*a, **k))
    with sch.batch():
        with sch.batch():
            sch.refresh()
            sch.refresh()
        assert log == []
    assert calls == [True, True, False]
    assert "update a" in log


def test_a_tab_is_built_on_its_first_view():
    import panel as pn

    sch = S.Scheduler(lambda: 0)
    built = []
    sch.defer_tab(2, lambda: built.append(pn.pane.HTML("contents")))
    assert not sch.is_built(2) and built == []
    sch.tab_opened(2)
    sch.tab_opened(2)
    assert len(built) == 1 and sch.is_built(2) and built[0].object == "contents"


def test_the_dashboard_is_a_composition_of_views():
    """No mixins and no string-keyed pane dict: the dashboard's parts are Viewers of its scenario."""
    import panel as pn

    from dashboards import families as FAM
    from dashboards.dashboard import RolloverDashboard

    assert RolloverDashboard.__bases__ == (pn.viewable.Viewer,)
    d = RolloverDashboard()
    assert not hasattr(d, "panes")
    views = [*d.families.values(), d.speed_table, d.paper_view, d.compare_view, d.uncertainty_view, d.engine_view,
             d.cross_section_view, d.verdict_view]
    assert all(isinstance(v, pn.viewable.Viewer) and v.scenario is d.scenario for v in views)
    assert list(d.families) == [f.key for f in FAM.FAMILIES]
    assert dict(d.figures) == {k: v.figure for k, v in d.families.items()}
    with pytest.raises(TypeError):
        d.figures["obstacle_vy0"] = None  # read-only
