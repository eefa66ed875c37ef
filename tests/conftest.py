"""Shared fixtures. Browser tests drive Debian's Chromium (/usr/bin/chromium) with Playwright.

Playwright's own browser download does not work on these machines, so we launch the system
Chromium with the flags the workplace requires and a fresh user-data dir per test session. In CI
(``CI=true``) a missing Chromium is an error, not a skip: the browser tests must run.
"""
from __future__ import annotations

import inspect
import os
from contextlib import contextmanager
from pathlib import Path

import pytest

CHROMIUM = os.environ.get("ROLLOVER_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]
ROOT = Path(__file__).resolve().parent.parent
ARTIFACTS = ROOT / "test-artifacts"


def _browser_unavailable_reason():
    if not Path(CHROMIUM).exists():
        return f"Chromium not found at {CHROMIUM} (apt-get install chromium)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the playwright Python package is not installed"
    return None


@pytest.fixture(scope="session")
def artifacts_dir():
    """Folder for screenshots and other test artifacts (git-ignored)."""
    ARTIFACTS.mkdir(exist_ok=True)
    return ARTIFACTS


@pytest.fixture(scope="session")
def browser():
    """A headless Playwright Chromium (Debian's binary), shared by the session's browser tests."""
    reason = _browser_unavailable_reason()
    if reason:
        if os.environ.get("CI"):
            pytest.fail(f"browser tests must run in CI: {reason}")
        pytest.skip(reason)
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        # launch() starts Chromium with a fresh temporary profile (user-data dir) of its own,
        # deleted on close; Playwright refuses an explicit --user-data-dir here.
        chromium = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        try:
            yield chromium
        finally:
            chromium.close()


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """``panel serve app.py`` on a free localhost port, one per test module; yields (base URL, log path)."""
    import subprocess

    from dashboards.testing import free_port, panel_serve_command, stop_server, wait_until_serving

    port = free_port()
    log = tmp_path_factory.mktemp("panel") / "serve.log"
    with open(log, "w") as out:
        proc = subprocess.Popen(panel_serve_command("app.py", port=port), cwd=ROOT, stdout=out,
                                stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    try:
        # 180 s: the first page builds a whole dashboard, slow on a shared, loaded machine (it was > 60 s
        # at a load average of 11 on 2 cores); a server that exits still fails at once
        wait_until_serving(f"{base}/app", proc, timeout=180.0, describe=lambda: log.read_text()[-2000:])
        yield base, log
    finally:
        stop_server(proc)


@pytest.hookimpl(optionalhook=True)
def pytest_xdist_make_scheduler(config, log):
    """``--dist loadgroup`` (scripts/test.sh): the tests of one ``xdist_group`` on one worker, and every other
    test with the rest of its file, as ``--dist loadfile`` keeps them (a file's module fixtures built once).

    xdist's own loadgroup spreads the ungrouped tests one by one, which would build each module fixture
    (servers, reports, installs) once per worker.
    """
    if config.getvalue("dist") != "loadgroup":
        return None
    from xdist.scheduler import LoadGroupScheduling

    class FilesAndGroups(LoadGroupScheduling):
        def _split_scope(self, nodeid):
            scope = super()._split_scope(nodeid)  # the group's name, or the node id itself
            return nodeid.split("::", 1)[0] if scope == nodeid else scope

    return FilesAndGroups(config, log)


def pytest_collection_finish(session):
    """Tune the garbage collector of a test process once its tests are collected, as a serving process does.

    What is alive now (the imported modules, classes and caches) moves to the collector's permanent
    generation, and a young collection comes after 10,000 net allocations instead of 700
    (:func:`dashboards.serving.prepare_for_sessions`): a full collection then walks only what the tests
    made, not every module of Panel, Bokeh, SymPy and MuJoCo again. No test depends on when the collector
    runs; ``ROLLOVER_GC_TUNING=0`` keeps Python's defaults.
    """
    import gc

    from dashboards.serving import GC_THRESHOLDS, GC_TUNING_ENV

    if os.environ.get(GC_TUNING_ENV, "1") == "0":
        return
    gc.collect()
    gc.freeze()
    gc.set_threshold(*GC_THRESHOLDS)


@contextmanager
def _cheaper_model_defaults():
    """Bokeh's per-class property defaults memoised, Panel's first model properties in one pass, its link
    pass where a root holds a link and a pane's layout made on first use, for a ``with`` block only: what a
    served session builds with (:func:`dashboards.serving.cheaper_sessions`, minus skipping Bokeh's developer
    checks, which the tests keep on, and the page's stylesheets, which no test's dashboard renders as a page).
    Each gives Bokeh's and Panel's own answers (tests/test_bokeh_defaults.py, tests/test_panel_compat.py);
    outside the block every test sees Bokeh and Panel as shipped."""
    from dashboards import bokeh_defaults, panel_compat as compat

    hooks = [(compat.init_params_installed, compat.install_init_params, compat.uninstall_init_params),
             (compat.link_pass_installed, compat.install_link_pass, compat.uninstall_link_pass),
             (compat.pane_layout_on_use_installed, compat.install_pane_layout_on_use,
              compat.uninstall_pane_layout_on_use)]
    was = [installed() for installed, _, _ in hooks]
    with bokeh_defaults.cached_defaults():
        for _, install, _ in hooks:
            install()
        try:
            yield
        finally:
            for (_, _, uninstall), on_before in zip(hooks, was):
                if not on_before:
                    uninstall()


@pytest.fixture
def dash(request):
    """A new dashboard as a notebook builds it (every tab at once), one per test.

    A test module or test may ask for ``@pytest.mark.dashboard(n_durations=N)`` (fewer impact durations:
    cheaper curves) and/or ``document=True``: the dashboard placed in a Bokeh document (``dash.doc``)
    with its input guard installed on it, as a served page has it.

    The build (not the test) memoises Bokeh's property defaults as a served session does
    (:func:`_cheaper_model_defaults`): a third less CPU per dashboard, the same models.
    """
    from dashboards import create_dashboard
    from rollover import Scenario

    options = {}
    for mark in reversed(list(request.node.iter_markers("dashboard"))):  # the closest mark wins
        options.update(mark.kwargs)
    unknown = set(options) - {"n_durations", "document"}
    if unknown:
        raise TypeError(f"pytest.mark.dashboard: unknown option(s) {sorted(unknown)}")
    scenario = Scenario(n_durations=options["n_durations"]) if "n_durations" in options else None
    with _cheaper_model_defaults():
        d = create_dashboard(scenario=scenario)
        if options.get("document"):
            from bokeh.document import Document

            doc = Document()
            doc.add_root(d.__panel__().get_root(doc))
            d.input_guard.install_document(doc)
            d.doc = doc
    return d


@pytest.fixture
def served_first_document(monkeypatch):
    """``(dashboard, document)`` as a new server session builds them: the first tab only, the rest made on
    first view (``dashboards.scheduler.in_server`` true for the test)."""
    from bokeh.document import Document
    from panel.io.state import set_curdoc

    import dashboards.dashboard as D
    import dashboards.scheduler as S

    monkeypatch.setattr(S, "in_server", lambda: True)
    doc = Document()
    with set_curdoc(doc):
        d = D.RolloverDashboard()
        doc.add_root(d.__panel__().get_root(doc))
    return d, doc


# ---- reports built once for the tests that only read them (each build takes seconds) ---------------
@contextmanager
def _once_per_run(tmp_path_factory, name):
    """``with _once_per_run(tmp_path_factory, name) as folder:`` a folder of this test run for ``name``, entered
    by one process at a time: a session fixture builds its result there unless an earlier process of the run
    (another pytest-xdist worker) already did, and reads it back.

    Without xdist, or where POSIX file locks are missing, each process gets a folder of its own (and builds).
    """
    try:
        import fcntl
    except ImportError:  # not POSIX: every process builds its own
        fcntl = None
    if fcntl is None or "PYTEST_XDIST_WORKER" not in os.environ:
        yield tmp_path_factory.mktemp(name)
        return
    shared = tmp_path_factory.getbasetemp().parent  # the run's folder, above every worker's own
    folder = shared / name
    with open(shared / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        folder.mkdir(exist_ok=True)
        yield folder


def _text_once_per_run(tmp_path_factory, name, build):
    """The str ``build()`` returns, built by one process of the run and read by the others."""
    with _once_per_run(tmp_path_factory, name) as folder:
        path = folder / "text.html"
        if not path.is_file():
            path.write_bytes(build().encode("utf-8"))  # bytes: no newline translation either way
        return path.read_bytes().decode("utf-8")


@pytest.fixture(scope="session")
def report_file(tmp_path_factory):
    """The default report, written by the command line (``rollover report -o PATH``); alone in its folder."""
    with _once_per_run(tmp_path_factory, "report") as folder:
        path = folder / "report.html"
        if not path.is_file():
            from dashboards.cli import main

            assert main(["report", "-o", str(path)]) == 0
    return path


@pytest.fixture(scope="session")
def default_report(tmp_path_factory):
    """``report_html(Scenario())``: the default report's HTML (str)."""
    from dashboards.report import report_html
    from rollover import Scenario

    return _text_once_per_run(tmp_path_factory, "default_report", lambda: report_html(Scenario()))


@pytest.fixture(scope="session")
def small_report(tmp_path_factory):
    """``report_html(Scenario(n_durations=20))``: a report with short curves (str)."""
    from dashboards.report import report_html
    from rollover import Scenario

    return _text_once_per_run(tmp_path_factory, "small_report", lambda: report_html(Scenario(n_durations=20)))


@pytest.fixture(scope="session")
def axe_path():
    """The local axe-core (browser_pages.AXE); missing: a failure on CI, a skip elsewhere."""
    from browser_pages import AXE

    if not AXE.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"axe-core is missing at {AXE}: scripts/test.sh installs it with npm")
        pytest.skip(f"axe-core not installed at {AXE} (bash scripts/test.sh installs it: npm install --prefix "
                    ".cache/axe axe-core@4)")
    return str(AXE)


# ---- MuJoCo runs shared by the tests that check the same vehicle at the same speeds -----------------
@pytest.fixture(scope="session")
def _engine_runs():
    return {}


@pytest.fixture
def shared_engine_runs(_engine_runs, monkeypatch):
    """The engine checks of this test (:func:`rollover.engine.engine_check`, its bisection) reuse every MuJoCo
    run an earlier such test of this process made with the same arguments, and keep theirs for later ones.

    A run is a deterministic function of its arguments (vehicle, speed, settings, stop rule), so a test gets
    the very run it would have made. The tests that check the paper coach through the command line, the
    dashboard's button and the library share their runs this way when they run in one process: mark them
    ``@pytest.mark.xdist_group("paper_coach_engine")``, which ``scripts/test.sh`` (``--dist loadgroup``)
    keeps on one worker.
    """
    pytest.importorskip("mujoco")
    from rollover.engine import critical
    from rollover.engine.settings import EngineSettings

    simulate = critical.simulate_engine
    signature = inspect.signature(simulate)

    def simulate_once(*args, **kwargs):
        bound = signature.bind(*args, **kwargs)  # the same run, whether given by position or by name
        bound.apply_defaults()
        arguments = dict(bound.arguments, settings=bound.arguments["settings"] or EngineSettings())
        key = tuple(sorted(arguments.items()))
        if key not in _engine_runs:
            _engine_runs[key] = simulate(*args, **kwargs)
        return _engine_runs[key]

    monkeypatch.setattr(critical, "simulate_engine", simulate_once)
    return _engine_runs
