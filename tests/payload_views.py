"""The HTML documents rendered with user strings in every place they reach (the injection test and
``benchmarks/security_catalogue.py`` render the same ones): the static report and the fleet report."""
from __future__ import annotations

from dashboards.testing import fleet_rows, payload_coach


def report_with(strings):
    """The static report's HTML with ``strings`` (7) as vehicle name, source, note, title, preset, notes and
    a compared vehicle's name."""
    from dashboards.report import report_html
    from rollover import Scenario

    coach = payload_coach(strings)
    return report_html(Scenario(coach=coach, n_durations=20), title=strings[3], preset=strings[4],
                       vehicle_notes=[strings[5], strings[6]],
                       compare=[coach, payload_coach(strings[1:] + strings[:1])])


def fleet_report_with(strings):
    """The fleet report's HTML of :func:`fleet_rows` ``(strings)``, titled ``strings[2]``."""
    import pandas as pd

    from dashboards.fleet_report import fleet_report_html
    from rollover.screen import screen

    return fleet_report_html(screen(pd.DataFrame(fleet_rows(strings))), title=strings[2])
