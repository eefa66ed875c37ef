"""The project installs whole: a built wheel (what ``pip install .`` installs) and an editable install
carry every package and the ``assets/`` files, and the installed ``rollover`` command and served
dashboard work from a directory outside the checkout.

The wheel is built from a copy of the checkout (so the checkout gets no ``build/`` folder) with pip's
ordinary isolated build. It is installed with ``--no-deps`` into a fresh venv made with
``--without-pip``; a ``.pth`` file in that venv names the running interpreter's site-packages, so the
dependencies (numpy, panel, ...) import without a download (every site-packages directory on this
interpreter's ``sys.path``). Only the venv's own site-packages holds
the project, and it comes first on ``sys.path``; Python does not run ``.pth`` files found in a
directory that a ``.pth`` line added, so the outer environment's editable install cannot leak in (the
tests check ``rollover.__file__``). ``PYTHONPATH`` is removed from every child's environment.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

from dashboards.testing import free_port, stop_server, wait_until_serving

ROOT = Path(__file__).resolve().parent.parent
ASSETS = ROOT / "assets"
SHIPPED_ASSETS = sorted(p.name for p in ASSETS.iterdir() if p.suffix in (".json", ".css", ".js", ".html"))
PACKAGES = sorted(".".join(p.parent.relative_to(ROOT).parts)
                  for top in ("rollover", "dashboards") for p in (ROOT / top).rglob("__init__.py"))
IGNORE = shutil.ignore_patterns(".git", ".venv", "build", "dist", "test-artifacts", "__pycache__", "*.egg-info",
                                ".ipynb_checkpoints", ".pytest_cache")


def _env():
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    env["PYTHONNOUSERSITE"] = "1"
    return env


def _run(cmd, cwd, timeout=300, check=True):
    proc = subprocess.run([str(c) for c in cmd], cwd=cwd, env=_env(), capture_output=True, text=True,
                          timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"{cmd} exited {proc.returncode}:\n{proc.stdout[-2000:]}\n{proc.stderr[-4000:]}")
    return proc


def _fresh_venv(path):
    """A venv without pip whose site-packages also sees this interpreter's (for the dependencies)."""
    venv.EnvBuilder(with_pip=False, clear=True).create(path)
    python = path / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
    site = Path(_run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], cwd=path)
                .stdout.strip())
    outer = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"],
             *(p for p in sys.path if Path(p).name in ("site-packages", "dist-packages"))}
    (site / "_rollover_test_deps.pth").write_text("\n".join(sorted(outer)) + "\n", encoding="utf-8")
    return python


def _pip_install(python, *args, cwd):
    # pip of this interpreter installs into the fresh venv (pip >= 22.3: --python)
    _run([sys.executable, "-m", "pip", "--python", python, "install", "-q", "--no-deps", "--ignore-installed",
          *args], cwd=cwd)


def _probe(python, cwd):
    code = ("import json, rollover, rollover.resources as r, dashboards; "
            "print(json.dumps({'rollover': rollover.__file__, 'dashboards': dashboards.__file__, "
            "'assets': {n: str(r.asset_path(n)) for n in %r}, 'presets': rollover.presets.preset_names()}))"
            % (SHIPPED_ASSETS,))
    return json.loads(_run([python, "-c", code], cwd=cwd).stdout)


def _checkout_presets():
    doc = json.loads((ASSETS / "presets.json").read_text(encoding="utf-8"))
    return {entry["name"]: entry.get("overrides", {}) for entry in doc["presets"]}


@pytest.fixture(scope="module")
def source_copy(tmp_path_factory):
    src = tmp_path_factory.mktemp("src") / "rollover-src"
    shutil.copytree(ROOT, src, ignore=IGNORE)
    return src


@pytest.fixture(scope="module")
def wheel(source_copy, tmp_path_factory):
    out = tmp_path_factory.mktemp("wheel")
    _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", out, source_copy], cwd=out)
    (path,) = out.glob("rollover-*.whl")
    return path


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory):
    """(python, bin directory, working directory outside the checkout) of a venv with the wheel."""
    env_dir = tmp_path_factory.mktemp("venv") / "wheel-venv"
    python = _fresh_venv(env_dir)
    _pip_install(python, wheel, cwd=env_dir)
    work = tmp_path_factory.mktemp("elsewhere")
    return python, python.parent, work


def test_wheel_carries_every_package_and_asset(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    missing = [pkg for pkg in PACKAGES if pkg.replace(".", "/") + "/__init__.py" not in names]
    assert not missing, f"packages missing from the wheel (add them to [tool.setuptools] packages): {missing}"
    assert {"presets.json", "dashboard.css"} <= set(SHIPPED_ASSETS)
    for name in SHIPPED_ASSETS:
        assert f"rollover/assets/{name}" in names
        assert zipfile.ZipFile(wheel).read(f"rollover/assets/{name}") == (ASSETS / name).read_bytes()


def test_installed_wheel_imports_itself_and_finds_every_asset(installed):
    python, _, work = installed
    probe = _probe(python, cwd=work)
    venv_dir = python.parent.parent.resolve()
    for key in ("rollover", "dashboards"):
        assert Path(probe[key]).resolve().is_relative_to(venv_dir), probe[key]
    for name, path in probe["assets"].items():
        assert Path(path).resolve().is_relative_to(venv_dir) and Path(path).name == name
    assert probe["presets"] == list(_checkout_presets())


#: ``rollover table --preset NAME --json`` for each name, through the console script's entry point (what the
#: installed ``rollover`` executable calls) in one process of the installed venv: {name: (status, stdout)}
_TABLES_SCRIPT = """
import contextlib, io, json, sys
from importlib.metadata import entry_points

(script,) = entry_points(group="console_scripts", name="rollover")
main, out = script.load(), {}
for name in sys.argv[1:]:
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        status = main(["table", "--preset", name, "--json"])
    out[name] = (status, text.getvalue())
print(json.dumps(out))
"""


def test_installed_rollover_table_for_every_preset(installed):
    python, bindir, work = installed
    presets = _checkout_presets()
    assert len(presets) >= 2
    # the installed executable itself for one preset; every preset through its entry point in one process
    # (an interpreter start each would cost more than the tables)
    first = next(iter(presets))
    by_script = _run([bindir / "rollover", "table", "--preset", first, "--json"], cwd=work).stdout
    tables = json.loads(_run([python, "-c", _TABLES_SCRIPT, *presets], cwd=work).stdout)
    assert list(tables) == list(presets)
    assert json.loads(by_script) == json.loads(tables[first][1])
    for name, overrides in presets.items():
        status, text = tables[name]
        assert status == 0, (name, text[-2000:])
        doc = json.loads(text)
        assert doc["preset"] == name
        for key, value in overrides.items():
            assert doc["parameters"][key] == (pytest.approx(value) if isinstance(value, float) else value), (name, key)
        assert doc["rows"] and all(row["name"] for row in doc["rows"])


def _pull_document_json(pull_session, url):
    """The served document as JSON, pulled from a thread of its own: Bokeh's client runs an event loop,
    which fails in a process whose main thread already runs one (an earlier test may leave one)."""
    import threading

    result = {}

    def pull():
        try:
            with pull_session(url=url) as session:
                result["doc"] = json.dumps(session.document.to_json(), default=str)
        except BaseException as exc:  # re-raised in the test's thread
            result["error"] = exc

    thread = threading.Thread(target=pull, daemon=True)
    thread.start()
    thread.join(120)
    if "error" in result:
        raise result["error"]
    assert "doc" in result, "pulling the served document timed out"
    return result["doc"]


def test_installed_served_dashboard_carries_its_css(installed):
    # registers Panel's Bokeh models and the dashboard's own (ControlCard), so that the pulled document
    # deserializes also when this file runs alone
    import dashboards.dashboard  # noqa: F401
    from bokeh.client import pull_session

    python, bindir, work = installed
    port = free_port()
    log = work / "serve.log"
    with open(log, "w") as out:
        proc = subprocess.Popen([str(bindir / "rollover"), "serve", "--port", str(port)], cwd=work, env=_env(),
                                stdout=out, stderr=subprocess.STDOUT)
    try:
        wait_until_serving(f"http://localhost:{port}/app", proc, timeout=90,
                           describe=lambda: log.read_text()[-3000:])
        document = _pull_document_json(pull_session, f"http://localhost:{port}/app")
    finally:
        stop_server(proc)
    # every one-line rule of the stylesheet (no quotes, so no JSON escaping) reaches the page
    rules = [line.strip() for line in (ASSETS / "dashboard.css").read_text(encoding="utf-8").splitlines()
             if re.fullmatch(r"[^\"'{}]+\{[^\"'{}]+\}", line.strip())]
    assert len(rules) >= 5
    missing = [rule for rule in rules if rule not in document]
    assert not missing, f"the served dashboard lacks its CSS rules: {missing[:3]}"


def test_editable_install_finds_assets_from_the_checkout_root(source_copy, tmp_path_factory):
    """``pip install -e .``: the assets resolve to the checkout's assets/, also with the checkout as cwd."""
    python = _fresh_venv(tmp_path_factory.mktemp("venv") / "editable-venv")
    _pip_install(python, "-e", source_copy, cwd=source_copy)
    for cwd in (source_copy, tmp_path_factory.mktemp("elsewhere")):
        probe = _probe(python, cwd=cwd)
        assert Path(probe["rollover"]).resolve() == (source_copy / "rollover" / "__init__.py").resolve()
        for name, path in probe["assets"].items():
            assert Path(path).resolve() == (source_copy / "assets" / name).resolve()
        assert probe["presets"] == list(_checkout_presets())


def test_a_missing_asset_is_an_error_naming_it():
    from rollover.resources import asset_path

    with pytest.raises(FileNotFoundError, match="no-such-file.json"):
        asset_path("no-such-file.json")
