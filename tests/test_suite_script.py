"""scripts/test.sh runs the whole suite in two passes: the non-browser tests over two processes
(pytest-xdist), then the browser tests in one; its arguments reach both passes, a -m expression narrows both.

The script runs in a copy of the checkout's layout whose ``.venv/bin/python`` only records its arguments
(pip and pytest are not run) and answers pytest with the exit status a test asks for.
"""
import os
import shutil
import stat
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "test.sh"

pytestmark = pytest.mark.skipif(not os.access("/usr/bin/chromium", os.X_OK),
                                reason="without /usr/bin/chromium the script would install it")

FAKE_PYTHON = """#!/usr/bin/env bash
printf '%s\\n' "$*" >> "$FAKE_LOG"
printf 'bytecode writing off: %s\\n' "${PYTHONDONTWRITEBYTECODE:-no}" >> "$FAKE_LOG"
case "$*" in
  "-m pytest -m"*browser*) ;;
  *) exit 0 ;;  # pip
esac
case "$4" in
  *"not browser") exit "${FAKE_NOT_BROWSER_STATUS:-0}" ;;
  *) exit "${FAKE_BROWSER_STATUS:-0}" ;;
esac
"""


@pytest.fixture
def checkout(tmp_path):
    (tmp_path / "scripts").mkdir()
    shutil.copy(SCRIPT, tmp_path / "scripts" / "test.sh")
    python = tmp_path / ".venv" / "bin" / "python"
    python.parent.mkdir(parents=True)
    python.write_text(FAKE_PYTHON, encoding="utf-8")
    python.chmod(python.stat().st_mode | stat.S_IEXEC)
    axe = tmp_path / ".cache" / "axe" / "node_modules" / "axe-core" / "axe.min.js"
    axe.parent.mkdir(parents=True)
    axe.write_text("", encoding="utf-8")
    return tmp_path


def _run(checkout, *args, environ=None, **status):
    log = checkout / "calls.log"
    env = {**os.environ, **(environ or {}), "FAKE_LOG": str(log),
           **{f"FAKE_{k.upper()}_STATUS": str(v) for k, v in status.items()}}
    env.pop("ROLLOVER_TEST_WORKERS", None)
    proc = subprocess.run(["bash", str(checkout / "scripts" / "test.sh"), *args], capture_output=True, text=True,
                          timeout=60, env=env)
    calls = [line for line in log.read_text().splitlines() if line.startswith("-m pytest")]
    return proc, calls


def test_the_whole_suite_is_two_passes_with_the_arguments_in_both(checkout):
    proc, calls = _run(checkout, "-q", "-p", "no:cacheprovider")  # what .ci/run passes
    assert proc.returncode == 0, proc.stderr
    assert calls == ["-m pytest -m not browser -n 2 --dist loadgroup --no-loadscope-reorder -q -p no:cacheprovider",
                     "-m pytest -m browser -q -p no:cacheprovider"]


def test_a_marker_expression_narrows_both_passes_and_an_empty_pass_is_skipped(checkout):
    proc, calls = _run(checkout, "-m", "not browser", "-x", browser=5)  # 5: pytest selected no test
    assert proc.returncode == 0, proc.stderr
    assert calls == ["-m pytest -m (not browser) and not browser -n 2 --dist loadgroup --no-loadscope-reorder -x",
                     "-m pytest -m (not browser) and browser -x"]
    assert "(none selected)" in proc.stdout
    _, calls = _run(checkout, "-mslow")
    assert calls[-2:] == ["-m pytest -m (slow) and not browser -n 2 --dist loadgroup --no-loadscope-reorder",
                          "-m pytest -m (slow) and browser"]


def test_a_failing_pass_fails_the_run_and_the_other_pass_still_runs(checkout):
    proc, calls = _run(checkout, not_browser=1)
    assert proc.returncode == 1 and len(calls) == 2
    proc, calls = _run(checkout, browser=1)
    assert proc.returncode == 1 and len(calls) == 4
    proc, _ = _run(checkout, "-k", "nothing", not_browser=5, browser=5)
    assert proc.returncode == 5  # neither pass selected a test: pytest's own status for that


def test_one_process_when_asked(checkout):
    log = checkout / "calls.log"
    env = {**os.environ, "FAKE_LOG": str(log), "ROLLOVER_TEST_WORKERS": "0"}
    subprocess.run(["bash", str(checkout / "scripts" / "test.sh")], check=True, capture_output=True, env=env,
                   timeout=60)
    assert [c for c in log.read_text().splitlines() if c.startswith("-m pytest")] == \
        ["-m pytest -m not browser", "-m pytest -m browser"]


def test_the_tests_write_bytecode_even_where_the_environment_turns_it_off(checkout):
    """PYTHONDONTWRITEBYTECODE (set in many container images) would have every process of the run (the two
    workers, each server, command line and kernel a test starts) compile the project's modules again and
    pytest rewrite every test module again; the script's passes run with bytecode writing on."""
    proc, calls = _run(checkout, environ={"PYTHONDONTWRITEBYTECODE": "1"})
    assert proc.returncode == 0 and len(calls) == 2, proc.stderr
    lines = (checkout / "calls.log").read_text().splitlines()
    seen = [lines[i + 1] for i, line in enumerate(lines) if line.startswith("-m pytest")]
    assert seen == ["bytecode writing off: no"] * 2
