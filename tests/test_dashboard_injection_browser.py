"""A vehicle file whose name is markup, uploaded and compared in a real browser, runs no script.

Bokeh's MultiChoice leaves Choices.js at ``allowHTML: true``, and the Compare tab lists an uploaded
file as "File: NAME": a file named ``<img src=x onerror="window.__xss=1">.json`` (a valid vehicle
file; a teacher sharing one with a class is how it travels) must show as text when the tab opens and
when the entry is chosen. The steps are ``browser_pages.compare_upload_of_a_markup_name`` (also run by
``benchmarks/security_catalogue.py``).
"""
from __future__ import annotations

import pytest
from browser_pages import MARKUP_FILE_NAME, compare_upload_of_a_markup_name

pytestmark = pytest.mark.browser


def test_a_file_name_with_markup_runs_no_script_in_compare(browser, server):
    base, _ = server
    seen = compare_upload_of_a_markup_name(browser, base)
    assert seen["xss_on_showing"] is None  # on showing the tab
    assert seen["item_text"] == f"File: {MARKUP_FILE_NAME}"  # the name is shown as the characters it is made of
    assert seen["xss_on_choosing"] is None  # on choosing the entry
    assert seen["images"] == 0
    assert seen["table_headers"] >= 1  # the table names it as text
    assert not seen["errors"], seen["errors"]
