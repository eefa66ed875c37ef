"""Time the default HTML report export and report its size (targets: ≤ 3 s, ≤ 5 MB). Asserts nothing.

    python benchmarks/bench_report.py
"""
import statistics
import time

from dashboards.report import report_html
from rollover import Scenario


def main(repeat=5):
    t0 = time.perf_counter()
    report_html(Scenario())  # first call includes the Bokeh/HoloViews imports
    first = time.perf_counter() - t0
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        text = report_html(Scenario())
        times.append(time.perf_counter() - t0)
    median = statistics.median(times)
    print(f"first export (with imports) {first:.2f} s; warm median of {repeat} {median:.2f} s; "
          f"ratio {first / median:.2f}; size {len(text.encode('utf-8')) / 1e6:.2f} MB")


if __name__ == "__main__":
    main()
