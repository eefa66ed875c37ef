"""The engine-check button without a browser: the background run completes and fills the table, the
result goes stale when the vehicle changes, a missing MuJoCo says so; one real run."""
from __future__ import annotations

import asyncio
import math
import threading

import pytest
from browser_pages import off_the_browser_loop

import dashboards.engine_view as EV
from dashboards.engine_view import EngineCheckView, engine_check_html
from dashboards.report import report_html
from rollover import Scenario


def _fake(calls, gate=None):
    def fake(coach, epsilon, kinds):
        calls.append((kinds, threading.current_thread().name, getattr(coach, "mass", None)))
        if gate is not None:
            assert gate.wait(10)
        kind = kinds[0]
        ours = 4.6 if kind == "cvs" else 11.4
        return {kind: dict(ours=ours, below=False, above=True, bracket=True, engine=ours * 1.001, ratio=1.001,
                           notes=["bounce: B left the surface"] if kind == "v2" else [], runs=12, run_time_s=0.5),
                "epsilon": epsilon, "rtol": 1e-3, "settings": {}, "run_time_s": 0.5}
    return fake


def test_background_run_fills_the_table(monkeypatch):
    calls, gate = [], threading.Event()
    monkeypatch.setattr(EV, "_engine_check", _fake(calls, gate))
    monkeypatch.setattr(EV, "mujoco_available", lambda: True)
    view = EngineCheckView(scenario=Scenario())
    view.run()
    assert view.status == "running" and view.spinner.visible and view.button.disabled  # returned at once
    view.run()  # a second click while it runs is ignored
    gate.set()
    assert view.wait(10)
    assert view.status == "done" and not view.spinner.visible and not view.button.disabled
    assert [c[0] for c in calls] == [("cvs",), ("v2",)]  # staged: CVS, then V2
    assert all(c[1].startswith("engine-check") for c in calls)  # in the worker thread
    table = view.table.object
    assert table.count("<tr data-kind") == 2 and table.count("<td data-bracket>yes</td>") == 2
    assert "16.56" in table  # 4.6 m/s in km/h
    assert "bounce: B left the surface" in table and "1.0010" in table
    assert view.result["run_time_s"] == pytest.approx(1.0)


def test_result_goes_stale_when_the_vehicle_changes(monkeypatch):
    monkeypatch.setattr(EV, "_engine_check", _fake([]))
    monkeypatch.setattr(EV, "mujoco_available", lambda: True)
    view = EngineCheckView(scenario=Scenario())
    view.run()
    view.wait(10)
    assert not view.stale and "Stale" not in view.table.object
    view.scenario.lateral_speed = 5.0  # not the vehicle: still current
    assert not view.stale
    view.scenario.coach.mass = 12000.0
    assert view.stale and "Stale" in view.table.object


def test_vehicle_changed_during_the_run_is_stale_on_arrival(monkeypatch):
    gate = threading.Event()
    calls = []
    monkeypatch.setattr(EV, "_engine_check", _fake(calls, gate))
    monkeypatch.setattr(EV, "mujoco_available", lambda: True)
    view = EngineCheckView(scenario=Scenario())
    view.run()
    view.scenario.coach.cg_height = 1.2
    gate.set()
    view.wait(10)
    assert view.stale and calls[0][2] == 10138.0  # the vehicle of the click was checked


def test_missing_mujoco_says_which_extra(monkeypatch):
    monkeypatch.setattr(EV, "mujoco_available", lambda: False)
    view = EngineCheckView(scenario=Scenario())
    assert view.run() is None
    assert view.status == "missing" and "[engine]" in view.stage_pane.object


def test_an_engine_error_is_shown(monkeypatch):
    def boom(coach, epsilon, kinds):
        raise RuntimeError("no contact")
    monkeypatch.setattr(EV, "_engine_check", boom)
    monkeypatch.setattr(EV, "mujoco_available", lambda: True)
    view = EngineCheckView(scenario=Scenario())
    view.run()
    view.wait(10)
    assert view.status == "error" and "no contact" in view.stage_pane.object and not view.button.disabled


def test_report_includes_the_engine_result(default_report):
    result = {"cvs": _fake([])(None, 0.02, ("cvs",))["cvs"], "v2": _fake([])(None, 0.02, ("v2",))["v2"],
              "epsilon": 0.02, "run_time_s": 1.0}
    text = report_html(Scenario(), engine=result)
    assert 'id="engine-check"' in text and engine_check_html(result) in text
    assert 'id="engine-check"' not in default_report


@pytest.mark.skipif(not EV.mujoco_available(), reason="needs the [engine] extra (mujoco)")
@pytest.mark.xdist_group("paper_coach_engine")
def test_real_engine_run_on_the_paper_coach(shared_engine_runs):
    view = EngineCheckView(scenario=Scenario())
    view.run()
    assert view.wait(180)
    assert view.status == "done", view.stage
    for kind, tol in (("cvs", 0.01), ("v2", 0.02)):  # the engine agrees within 1 % and 2 %
        r = view.result[kind]
        assert r["bracket"] is True
        assert math.isfinite(r["ratio"]) and abs(r["ratio"] - 1) < tol
    assert view.table.object.count("<td data-bracket>yes</td>") == 2


def test_dashboard_report_button_carries_a_current_result(monkeypatch):
    from dashboards.dashboard import RolloverDashboard

    monkeypatch.setattr(EV, "_engine_check", _fake([]))
    monkeypatch.setattr(EV, "mujoco_available", lambda: True)
    board = RolloverDashboard()
    board.engine_view.run()
    board.engine_view.wait(10)
    def report():  # the button builds the report in a worker thread: await it off any running loop
        return off_the_browser_loop(asyncio.run, board.report_button.callback()).read().decode()

    assert 'id="engine-check"' in report()
    board.coach.mass = 12000.0  # stale: left out
    assert 'id="engine-check"' not in report()
