"""The Uncertainty tab as in a served session, without a browser: a session document whose event loop
is a list the test runs turn by turn, and a worker pool whose analyses finish when the test says so.
The CVS part is painted before the V2 part, a superseded V2 result is never painted, the tab says in
words that V2 is still being computed, and the first view shows the CVS histogram in its first turn
and the rest in two groups."""
from __future__ import annotations

from concurrent.futures import Future

import numpy as np
import pytest
from bokeh.document import Document

import dashboards.uncertainty_view as uv
from dashboards.uncertainty_view import BUILD_ORDER, FIGURES, UncertaintyView, plot_data
from rollover import Scenario, from_kmh
from rollover.uncertainty import uncertainty_analysis

COUNTS = dict(n_samples=256, n_v2=16, n_sobol_v2=0)


class SessionDocument(Document):
    """A document whose next-tick and timeout callbacks wait in :attr:`turns` until :meth:`run`."""

    def __init__(self):
        super().__init__()
        self.turns = []

    def add_next_tick_callback(self, callback):
        self.turns.append(callback)

    def add_timeout_callback(self, callback, timeout_milliseconds):
        self.turns.append(callback)

    def run(self, turns=None):
        """Run ``turns`` loop turns (all, including the ones they schedule, if None)."""
        done = 0
        while self.turns and (turns is None or done < turns):
            self.turns.pop(0)()
            done += 1


class Pool:
    """The worker pool: every analysis is taken up at once (it cannot be cancelled) and finishes on
    :meth:`finish`."""

    def __init__(self):
        self.jobs = []

    def submit(self, fn, *args, **kwargs):
        future = Future()
        future.set_running_or_notify_cancel()
        self.jobs.append((future, fn, args, kwargs))
        return future

    def finish(self, i):
        future, fn, args, kwargs = self.jobs[i]
        future.set_result(fn(*args, **kwargs))


@pytest.fixture
def open_tab(monkeypatch):
    """``open_tab(**counts) -> (view, doc, pool)``: a view shown as the dashboard shows it when its tab is
    first opened (made active, then laid out)."""
    doc, pool = SessionDocument(), Pool()
    monkeypatch.setattr(uv, "_session_document", lambda: doc)
    monkeypatch.setattr(uv, "_worker", lambda: pool)
    monkeypatch.setattr(uv, "_warm_later", lambda: None)

    def opened(**counts):
        view = UncertaintyView(scenario=Scenario(), **{**COUNTS, **counts})
        view.__panel__()
        return view, doc, pool

    return opened


@pytest.fixture
def served(open_tab):
    return open_tab()


def _hist(view, key):
    data = view._figures[key].chart.source.data
    return np.asarray(data["left"]), np.asarray(data["top"])


def _analysis(view):
    s = view.scenario
    lo, hi = sorted((s.duration_min, s.duration_max))
    return plot_data(uncertainty_analysis(s.coach, view.uncertainty(), lateral_speed=s.lateral_speed, n_sobol=256,
                                          durations=np.geomspace(lo, hi, 60), **COUNTS), s)


def _status(view):
    return view._panes["status"].object


def _parts(view):
    """What the first view shows so far: its controls (one card of all of them) and the figures in the page."""
    layout = view._layout
    shown = [key for key in BUILD_ORDER
             if key in view._slots and view._panes.get(key) is not None
             and view._slots[key][0][view._slots[key][1]] is view._panes[key]]
    return len(layout[1].objects), shown


def test_first_view_shows_the_cvs_histogram_in_its_own_turn_and_the_rest_in_two_groups(served):
    """The tab's first message to the page carries the CVS histogram with its data; the controls and the
    other figures are made one per later turn, off the page, and put into it in two groups (the browser
    lays the tab out three times, not once per part)."""
    view, doc, pool = served  # the tab opened: no turn has run yet
    assert _parts(view) == (0, ["cvs_hist"])
    assert _hist(view, "cvs_hist")[1].sum() == COUNTS["n_samples"]
    view.update()  # the dashboard's update of the opened tab: nothing new, nothing computed again
    assert view.n_updates == 1 and len(pool.jobs) == 1
    seen, made = [_parts(view)], [len(view._figures)]
    while doc.turns:
        doc.run(1)
        seen.append(_parts(view))
        made.append(len(view._figures))
    changes = [b for a, b in zip(seen, seen[1:]) if a != b]
    first = ["cvs_hist", *uv.LATER_GROUPS[0]]
    assert changes == [(1, first), (1, list(BUILD_ORDER))]  # the controls with the first group, then the rest
    rows = list(view._figure_area)
    places = [(rows.index(view._slots[k][0]), view._slots[k][1]) for k in BUILD_ORDER]
    assert places == sorted(places)  # built in reading order: row by row, left to right
    assert all(0 <= b - a <= 1 for a, b in zip(made, made[1:]))  # made at most one figure per turn
    assert sorted(BUILD_ORDER) == sorted(FIGURES)
    assert view._layout[1].min_height is None  # the card's reserved height released
    assert len(view._controls.keys) == 6 + 4  # the six spreads, the three counts and the band's component


def test_a_spread_change_paints_the_cvs_part_before_the_v2_part(served):
    view, doc, pool = served
    view.update()
    doc.run()
    # the CVS part is shown; V2 is being computed in the worker, and the tab says so in words
    assert _hist(view, "cvs_hist")[1].sum() == COUNTS["n_samples"]
    assert _hist(view, "v2_hist")[1].sum() == 0
    assert view.v2_pending and "V2 (§3.2, 180° roll) is still being computed" in _status(view)
    assert "P(180° roll, V_y0 ≥ V2) = <b data-p180-pending>still being computed</b>" in view._panes["summary"].object
    pool.finish(0)
    doc.run()
    assert not view.v2_pending and "still being computed" not in _status(view)
    ref = _analysis(view)  # the numbers shown are those of the whole analysis
    np.testing.assert_array_equal(view.data["cvs"]["samples_kmh"], ref["cvs"]["samples_kmh"])
    np.testing.assert_array_equal(view.data["v2"]["samples_kmh"], ref["v2"]["samples_kmh"])
    assert view.data["p180"] == ref["p180"]
    v2_before = _hist(view, "v2_hist")
    assert v2_before[1].sum() == ref["v2"]["samples_kmh"].size > 0
    cvs_before = _hist(view, "cvs_hist")
    band = view._figures["obstacle_band"].chart.band
    band_before = np.asarray(band.data["p95"])

    view.cg_height_sigma = 6.0  # a spread change: the CVS histogram follows before any V2 is back
    assert len(pool.jobs) == 2
    assert not np.array_equal(_hist(view, "cvs_hist")[0], cvs_before[0])
    np.testing.assert_array_equal(band.data["p95"], band_before)  # the other figures a moment later
    np.testing.assert_array_equal(_hist(view, "v2_hist")[0], v2_before[0])  # the last V2 until the new one
    doc.run()
    assert not np.array_equal(band.data["p95"], band_before)
    assert view.v2_pending and "still being computed" in _status(view)
    np.testing.assert_array_equal(_hist(view, "v2_hist")[0], v2_before[0])
    pool.finish(1)
    doc.run()
    np.testing.assert_array_equal(view.data["v2"]["samples_kmh"], _analysis(view)["v2"]["samples_kmh"])
    assert not np.array_equal(_hist(view, "v2_hist")[0], v2_before[0])


def test_a_superseded_v2_result_is_never_painted(served):
    view, doc, pool = served
    view.update()
    pool.finish(0)
    doc.run()
    shown = _hist(view, "v2_hist")
    view.cg_height_sigma = 4.0  # its V2 is taken up by the worker ...
    view.cg_height_sigma = 8.0  # ... and superseded before it is back
    assert len(pool.jobs) == 3
    pool.finish(1)
    doc.run()
    assert view.n_superseded == 1
    np.testing.assert_array_equal(_hist(view, "v2_hist")[0], shown[0])  # not the superseded one
    assert view.v2_pending
    pool.finish(2)
    doc.run()
    assert not view.v2_pending
    ref = _analysis(view)  # σ = 8 %
    np.testing.assert_array_equal(view.data["v2"]["samples_kmh"], ref["v2"]["samples_kmh"])
    assert not np.array_equal(_hist(view, "v2_hist")[0], shown[0])


def test_a_vy0_move_while_v2_is_computed_is_shown_at_once_and_v2_arrives_at_the_new_vy0(served):
    view, doc, pool = served
    view.update()
    doc.run()
    view.scenario.lateral_speed = float(from_kmh(40.0))
    view.update()  # the dashboard calls it on a V_y0 move: the bands now, not after the V2 part
    assert view.n_partial_updates == 1 and view.data["vy0_kmh"] == pytest.approx(40.0)
    assert view.v2_pending
    pool.finish(0)  # computed for the old V_y0
    doc.run()
    ref = _analysis(view)
    assert view.data["vy0_kmh"] == pytest.approx(40.0)
    assert view.data["p180"] == ref["p180"]
    np.testing.assert_array_equal(view.data["obstacle_band"]["median"], ref["obstacle_band"]["median"])


def test_a_large_cvs_part_is_computed_in_the_worker_too(open_tab):
    """Beyond CVS_IN_SESSION_MAX_SAMPLES the CVS part would hold the event loop: it goes to the worker first."""
    view, doc, pool = open_tab(n_samples=2 * uv.CVS_IN_SESSION_MAX_SAMPLES)
    view.update()  # the dashboard's update of the opened tab: the same analysis, not submitted again
    assert len(pool.jobs) == 1 and pool.jobs[0][3]["n_v2"] == 0  # the CVS part, not computed here
    assert view.n_updates == 0 and "Computing the analysis" in _status(view)
    pool.finish(0)
    doc.run()
    assert _hist(view, "cvs_hist")[1].sum() == view.n_samples and view.v2_pending
    assert len(pool.jobs) == 2 and pool.jobs[1][3]["n_v2"] == COUNTS["n_v2"]  # then the whole analysis
    pool.finish(1)
    doc.run()
    assert not view.v2_pending and _hist(view, "v2_hist")[1].sum() == COUNTS["n_v2"]
