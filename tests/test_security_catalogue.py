"""The security catalogue (benchmarks/security_catalogue.py) cannot rot: its in-process part, the probes every
serving path gets judged by both Host checks and the payloads fed through the report and the fleet report,
finds no served foreign request, no refused local one, no live element and no formula cell.

The served paths (servers, Chromium) are the script's other rows; their probes are the same objects
(``dashboards.testing.HOST_PROBES``), which ``tests/test_serving.py`` and ``tests/test_app_guard.py`` send
to ``rollover serve`` and ``panel serve app.py``.
"""
from dashboards.testing import HOST_PROBES, HostProbe, probe_outcome
from project_scripts import load_script


def _catalogue():
    return load_script("benchmarks/security_catalogue.py")


def test_the_in_process_tally_serves_nothing_foreign_and_runs_no_script():
    rows = {row["path"]: row for row in _catalogue().in_process_rows()}
    checks = [row for path, row in rows.items() if "Host" in path or "request_refusal" in path]
    assert len(checks) == 2
    foreign = sum(not p.allowed for p in HOST_PROBES)
    for row in checks:
        assert row["probes"] == len(HOST_PROBES) and foreign >= 10
        assert row["refused"] == foreign and row["served as intended"] == len(HOST_PROBES) - foreign, row
        assert row["served foreign"] == 0 and row["HTTP 500"] == 0
    for path in ("in-process: report_html", "in-process: fleet_report_html + screen_csv"):
        assert rows[path]["probes"] >= 7 and rows[path]["live elements"] == 0, rows[path]
    assert rows["in-process: fleet_report_html + screen_csv"]["formula cells"] == 0


def test_a_served_foreign_request_or_a_500_is_counted():
    """The classification the table rests on: it would count a hole if there were one."""
    foreign, local = HostProbe("f", "page", "EVIL:PORT"), HostProbe("l", "page", "localhost:PORT", allowed=True)
    assert [probe_outcome(foreign, s) for s in (200, 101, 403, 500)] == ["served foreign", "served foreign",
                                                                         "refused", "HTTP 500"]
    assert [probe_outcome(local, s) for s in (200, 403, 500)] == ["served as intended", "refused local", "HTTP 500"]
