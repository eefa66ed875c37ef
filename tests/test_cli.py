"""The ``rollover`` command line: --help, table/curves numbers (checked by hand algebra), bad values, report.

``main`` is the ``rollover`` console script (:func:`dashboards.cli.main`, every command); the model
commands alone are :func:`rollover.cli.main` (``python -m rollover``), which never imports ``dashboards``.

Numbers are checked against formulas written out here, not against the package: eq (29) for CVS1/CVS2,
eq (28) for CVS, the quadratic of eq (14) for the obstacle curve, the closed form of the rigid pivot.
"""
from __future__ import annotations

import io
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from dashboards.cli import main
from oracles import HG, IXX, G, M, T, cvs_k1, cvs_measured, obstacle_root, ssf
from rollover import cli as model_cli

ROOT = Path(__file__).resolve().parent.parent


def run(*argv):
    """main(argv) in-process: (status, stdout)."""
    out = io.StringIO()
    status = main(list(argv), out=out)
    return status, out.getvalue()


def run_module(*argv, timeout=60, module="rollover"):
    """``python -m rollover`` (the model commands) or ``python -m dashboards`` (the console script) in a subprocess."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", module, *argv], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT, env=env)


def test_hand_values():
    assert round(cvs_k1(1 / 3) * 3.6, 2) == 15.60
    assert round(cvs_k1(0.404) * 3.6, 2) == 16.01


# ---- --help ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("command", [[], ["table"], ["curves"], ["report"], ["serve"], ["screen"], ["uncertainty"],
                                     ["compare"], ["engine-check"]])
def test_help_on_every_command(command, capsys):
    status = main([*command, "--help"])
    text = capsys.readouterr().out
    assert status == 0
    assert text.startswith("usage: rollover")
    if command in (["table"], ["curves"], ["report"], ["uncertainty"], ["engine-check"]):
        for flag in ("--mass KG", "--track M", "--cg-height M", "--roll-inertia KGM2", "--k1", "--inertia-source",
                     "--impact-height M", "--body-height M", "--trip-height M", "--g M/S2", "--vy0 KMH",
                     "--friction", "--variant", "--preset NAME", "--vehicle FILE", "--help-parameters"):
            assert flag in " ".join(text.split()), flag  # listed in one paragraph (it may wrap)
        # the parameter block (doc, range, default) is printed once, by --help-parameters, not here
        assert "rollover --help-parameters" in " ".join(text.split())
        assert "[500, 60000] kg" not in text and "Vehicle mass m [kg]" not in text
        assert len(text.splitlines()) < 60


@pytest.mark.parametrize("argv", [["--help-parameters"], ["table", "--help-parameters"]])
def test_help_parameters_prints_the_parameter_block_once(argv, capsys):
    assert main(argv) == 0
    text = " ".join(capsys.readouterr().out.split())
    for flag in ("--mass KG", "--track M", "--cg-height M", "--roll-inertia KGM2", "--k1 K1", "--inertia-source",
                 "--impact-height M", "--body-height M", "--trip-height M", "--g M/S2", "--vy0 KMH",
                 "--friction", "--variant", "--dt-min S", "--dt-max S", "--n-dt N"):
        assert text.count(flag + " ") == 1, flag
    # the physical range (what is accepted) beside the teaching range (the slider's), by hand from the
    # declarations: mass 500-60000 kg, slider 1000-30000 kg; I_xx 10-1e6, slider 1000-1e5 kg m²
    assert "Range [500, 60000] kg (slider 1000–30000 kg;" in text
    assert "Range [10, 1e+06] kg m² (slider 1000–100000 kg m²;" in text
    assert "Range [0.05, 2]; default" in text and "Range [0.05, 5] m; default" in text  # k1, H_p: no slider range
    assert "Range [0, 60] km/h; default 15." in text     # Scenario.lateral_speed bounds, converted at the edge
    # each Δt option says what it is
    assert "--dt-min S Shortest collision duration Δt of the curves [s]" in text
    assert "--dt-max S Longest collision duration Δt of the curves [s]" in text
    assert "--n-dt N Number of collision durations Δt sampled, log-spaced" in text


def test_help_through_python_m():
    proc = run_module("--help", module="dashboards")
    assert proc.returncode == 0 and "table" in proc.stdout and "serve" in proc.stdout
    proc = run_module("--help")  # the model commands only
    assert proc.returncode == 0 and "table" in proc.stdout and "curves" in proc.stdout
    assert "serve" not in proc.stdout and "report" not in proc.stdout


def test_the_console_script_is_the_model_command_table_plus_report_and_serve():
    from dashboards import cli as ui_cli
    model = ["table", "curves", "tilt", "screen", "uncertainty", "compare", "presets", "engine-check"]
    assert list(model_cli.COMMANDS) == model
    assert list(ui_cli.COMMANDS) == model + ["report", "serve"]
    # the same entries, except screen whose run passes the fleet report writer for --html
    assert all(ui_cli.COMMANDS[k] is model_cli.COMMANDS[k] for k in model_cli.COMMANDS if k != "screen")
    assert ui_cli.COMMANDS["screen"].run is not model_cli.COMMANDS["screen"].run
    assert ui_cli.COMMANDS["screen"].add_arguments is model_cli.COMMANDS["screen"].add_arguments


def test_a_new_command_is_one_entry_in_the_command_table(capsys):
    """Adding a command: one Command in a table; it gets the shared parameter options."""
    seen = {}

    def run_echo(args, out):
        seen["mass"] = model_cli.scenario_from_args(args).coach.mass
        return 0

    commands = dict(model_cli.COMMANDS, echo=model_cli.Command(help="echo", description="echo", run=run_echo))
    assert model_cli.main(["echo", "--mass", "12000"], commands=commands) == 0 and seen["mass"] == 12000.0
    assert model_cli.main(["echo", "--mass", "1"], commands=commands) == 2
    assert "--mass must lie in [500, 60000] kg" in capsys.readouterr().err


def test_model_cli_imports_nothing_from_dashboards():
    """rollover -> dashboards never: neither at import nor when the model commands run."""
    code = ("import sys, rollover, rollover.cli, rollover.__main__\n"
            "assert rollover.cli.main(['table', '--json'], out=open('/dev/null', 'w')) == 0\n"
            "assert rollover.cli.main(['curves', '--json'], out=open('/dev/null', 'w')) == 0\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'dashboards'))\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT, env=env)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


def test_no_module_of_rollover_mentions_dashboards_in_an_import():
    """The one-way dependency, checked in the source (also inside functions): no import of dashboards."""
    import ast
    for path in sorted((ROOT / "rollover").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            else:
                continue
            assert not any(n.split(".")[0] == "dashboards" for n in names), f"{path}: imports {names}"


# ---- table ------------------------------------------------------------------------------------------
def test_table_json_numbers():
    status, out = run("table", "--json")
    assert status == 0
    doc = json.loads(out)
    rows = {r["key"]: r for r in doc["rows"]}
    assert rows["CVS1"]["speed_km_h"] == pytest.approx(cvs_k1(1 / 3) * 3.6, rel=1e-12)
    assert rows["CVS_k1"]["speed_km_h"] == pytest.approx(cvs_k1(0.404) * 3.6, rel=1e-12)
    assert rows["CVS"]["speed_m_s"] == pytest.approx(cvs_measured(), rel=1e-12)
    assert round(rows["CVS1"]["speed_km_h"], 2) == 15.60
    assert rows["CVS1"]["paper_km_h"] == 70.0311 and rows["CVS_k1"]["paper_km_h"] == 73.8491
    assert rows["CVS1"]["paper_reproduction"] == pytest.approx(70.0311, abs=5e-5)
    assert rows["CVS"]["paper_km_h"] is None
    assert doc["parameters"]["vy0_km_h"] == pytest.approx(15.0) and doc["preset"] == "Paper coach (Table 1)"
    assert doc["outcome"].startswith("stays upright")  # 15 km/h < CVS = 16.68 km/h
    assert rows["V2"]["paper_km_h"] == 100.368  # the §3.2 row, through Scenario.critical_speed_table()
    assert rows["V2"]["speed_km_h"] > rows["CVS"]["speed_km_h"]


def test_table_text():
    status, out = run("table")
    assert status == 0
    assert "15.60" in out and "16.01" in out and "16.68" in out and "70.0311" in out and "73.8491" in out
    assert "stays upright" in out


def test_table_options_change_the_numbers():
    status, out = run("table", "--json", "--track", "2.2", "--cg-height", "1.3", "--g", "9.81",
                      "--mass", "12000", "--roll-inertia", "15000", "--vy0", "20")
    assert status == 0
    doc = json.loads(out)
    rows = {r["key"]: r for r in doc["rows"]}
    assert rows["CVS1"]["speed_m_s"] == pytest.approx(cvs_k1(1 / 3, 2.2, 1.3, 9.81), rel=1e-12)
    assert rows["CVS"]["speed_m_s"] == pytest.approx(cvs_measured(12000, 2.2, 1.3, 15000, 9.81), rel=1e-12)
    assert doc["parameters"]["lateral_speed_m_s"] == pytest.approx(20 / 3.6)  # km/h only at the edge


def test_table_k1_row_follows_k1_with_the_measured_inertia():
    status, out = run("table", "--json", "--k1", "0.9")
    rows = {r["key"]: r for r in json.loads(out)["rows"]}
    assert status == 0 and rows["CVS_k1"]["speed_m_s"] == pytest.approx(cvs_k1(0.9), rel=1e-12)
    assert rows["CVS_k1"]["paper_km_h"] is None  # Table 2's CVS2 is for k1 = 0.404
    assert rows["CVS"]["speed_m_s"] == pytest.approx(cvs_measured(), rel=1e-12)  # measured I_xx: unchanged


def test_table_inertia_from_k1_and_fraction():
    status, out = run("table", "--json", "--inertia-source", "k1", "--k1", "1/3")
    rows = {r["key"]: r for r in json.loads(out)["rows"]}
    assert status == 0 and rows["CVS"]["speed_m_s"] == pytest.approx(cvs_k1(1 / 3), rel=1e-12)


def test_table_preset():
    status, out = run("table", "--json", "--preset", "Paper coach, H_g +20 % (Fig 8)")
    doc = json.loads(out)
    assert status == 0 and doc["parameters"]["cg_height"] == 1.2996
    rows = {r["key"]: r for r in doc["rows"]}
    assert rows["CVS1"]["speed_m_s"] == pytest.approx(cvs_k1(1 / 3, hg=1.2996), rel=1e-12)


# ---- curves -----------------------------------------------------------------------------------------
def test_curves_obstacle_json():
    dts = [0.005, 0.05, 0.5, 1.0]
    status, out = run("curves", "--model", "obstacle", "--vy0", "10", "--dt", ",".join(map(str, dts)), "--json")
    assert status == 0
    doc = json.loads(out)
    assert doc["durations_s"] == dts and doc["quantity"] == "k_G" and doc["vy0_km_h"] == pytest.approx(10)
    for dt, k, status_code in zip(dts, doc["k"], doc["status"]):
        root = obstacle_root(dt, 10 / 3.6)
        if root > ssf():
            assert status_code == 0 and k == pytest.approx(root, rel=1e-9)
        else:
            assert k is None and status_code == 2
    assert doc["k"][0] > 10  # a 5 ms impact needs many times the weight


def test_curves_obstacle_above_cvs_has_no_root_for_short_impacts():
    status, out = run("curves", "--vy0", "30", "--dt", "0.01", "--json")
    doc = json.loads(out)
    assert status == 0 and doc["k"] == [None] and doc["status"] == [1]
    assert "every impact rolls" in doc["reason"][0]


def test_curves_rigid_pivot_closed_form():
    status, out = run("curves", "--model", "two-vehicle-z", "--variant", "rigid-pivot", "--dt", "0.1", "--json")
    assert status == 0
    r1 = math.hypot(T / 2, HG)
    i_d = IXX + M * r1**2
    k_a = 2 * i_d * (r1 - HG) / (M * G * T**2)
    x = -0.25 + math.sqrt(1 / 16 + k_a / 0.1**2)
    assert json.loads(out)["k"][0] == pytest.approx(x + 0.5, rel=1e-12)
    assert round(json.loads(out)["k"][0], 3) == 2.833


def test_curves_text_default_grid():
    status, out = run("curves", "--model", "two-vehicle-y")
    assert status == 0
    assert "k_Gy" in out and "variant printed" in out and len(out.strip().splitlines()) == 2 + 10


# ---- bad values -------------------------------------------------------------------------------------
BAD = [
    (["table", "--mass", "1"], "--mass must lie in [500, 60000] kg"),
    (["table", "--vy0", "70"], "--vy0 must lie in [0, 60] km/h"),
    (["table", "--track", "-2"], "--track must lie in [0.8, 3.5] m"),
    (["table", "--k1", "5"], "--k1 must lie in [0.05, 2]"),
    (["table", "--g", "nan"], "--g"),
    (["table", "--mass", "abc"], "--mass"),
    (["table", "--body-height", "1.0"], "--body-height must be > --cg-height"),
    (["table", "--cg-height", "0.4", "--trip-height", "0.45"], "--trip-height"),
    (["curves", "--dt", "0,0.1"], "--dt"),
    (["curves", "--model", "two-vehicle-y", "--impact-height", "0"], "--impact-height"),
    (["curves", "--model", "nope"], "--model"),
    (["curves", "--friction", "3"], "--friction must lie in [0, 1.5]"),
    (["table", "--preset", "no such coach"], "--preset must be one of"),
    (["report", "--n-dt", "2"], "--n-dt must lie in [10, 20000]"),
]


@pytest.mark.parametrize("argv, message", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_values_exit_2_with_one_line(argv, message, capsys):
    status = main(argv, out=io.StringIO())
    err = capsys.readouterr().err
    assert status == 2
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err


@pytest.mark.parametrize("argv", [["table", "--mass", "1e9"], ["curves", "--dt", "x"],
                                  ["table", "--body-height", "0.9"]])
def test_bad_values_print_nothing_on_stdout(argv, capsys):
    out = io.StringIO()
    assert model_cli.main(argv, out=out) == 2  # what python -m rollover runs
    captured = capsys.readouterr()
    assert out.getvalue() == "" and captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rollover ") and "Traceback" not in captured.err


def test_bad_values_through_python_m():
    proc = run_module("table", "--mass", "1e9")
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rollover ") and "Traceback" not in proc.stderr


def test_json_through_python_m():
    proc = run_module("table", "--json")
    assert proc.returncode == 0
    rows = {r["key"]: r for r in json.loads(proc.stdout)["rows"]}
    assert round(rows["CVS1"]["speed_km_h"], 2) == 15.60


# ---- import weight ----------------------------------------------------------------------------------
def test_import_rollover_does_not_load_panel_or_holoviews():
    code = ("import sys, rollover, rollover.cli\n"
            "heavy = sorted(m for m in sys.modules if m.split('.')[0] in ('panel', 'holoviews', 'bokeh'))\n"
            "print(heavy)\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, cwd=ROOT, env=env)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


# ---- report -----------------------------------------------------------------------------------------
def test_report_command_writes_a_file(tmp_path, capsys):
    path = tmp_path / "report.html"
    status = main(["report", "-o", str(path), "--vy0", "20", "--variant", "energy-consistent"])
    assert status == 0 and path.exists()
    text = path.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>") and "15.60" in text and "energy-consistent" in text
    assert path.stat().st_size <= 5e6
    assert "wrote" in capsys.readouterr().err


def test_report_unwritable_path_is_a_one_line_error(tmp_path, capsys):
    status = main(["report", "-o", str(tmp_path / "missing-dir" / "r.html")])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and "--output" in err


@pytest.mark.parametrize("where", ["missing-dir/r.html", "a-file/r.html"])
def test_report_into_a_folder_that_is_not_one_fails_before_the_report_is_built(tmp_path, capsys, monkeypatch, where):
    import dashboards.report as R

    (tmp_path / "a-file").write_text("x", encoding="utf-8")
    built = []
    monkeypatch.setattr(R, "write_report", lambda *a, **k: built.append(a))
    monkeypatch.setattr(R, "report_html", lambda *a, **k: built.append(a))
    status = main(["report", "-o", str(tmp_path / where)])
    err = capsys.readouterr().err
    assert status == 2 and built == [] and err.count("\n") == 1
    reason = "No such file or directory" if where.startswith("missing") else "Not a directory"
    assert "-o/--output" in err and reason in err and where.split("/")[0] in err


# ---- serve ------------------------------------------------------------------------------------------
def test_serve_starts_the_dashboard():
    from dashboards.testing import free_port, stop_server, wait_until_serving

    port = free_port()
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen([sys.executable, "-m", "dashboards", "serve", "--port", str(port)], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        page = wait_until_serving(f"http://127.0.0.1:{port}/app", proc, timeout=90)
        assert proc.poll() is None
        assert "Coach tripped rollover" in page
        # the served command applies the local-host check: a rebinding Host is refused
        import http.client
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
        conn.request("GET", "/app", headers={"Host": f"evil.example.com:{port}"})
        assert conn.getresponse().status == 403
        conn.close()
    finally:
        stop_server(proc, timeout=15)


def test_serve_bad_port(capsys):
    assert main(["serve", "--port", "70000"]) == 2
    assert "--port must lie in [0, 65535]" in capsys.readouterr().err


def test_table_header_names_the_inertia_actually_used(capsys):
    """Measured: 11529/(10138·(0.99755² + 1.083²)) = 0.525; from k1 = 1/3: 10138·2.16800/3 = 7326 kg m²."""
    assert main(["table"]) == 0
    assert "I_xx = 11,529 kg m² (measured; effective k₁ = 0.525)" in capsys.readouterr().out
    assert main(["table", "--inertia-source", "k1", "--k1", "1/3"]) == 0
    assert "I_xx = 7,326 kg m² (from k₁ = 0.333333: k₁ m (T²/4 + H_g²))" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [["table", "--mass=--"], ["table", "--vy0=--"], ["curves", "--dt=--"],
                                  ["uncertainty", "--samples=--"]])
def test_a_numeric_option_given_a_bare_double_dash_is_one_line(argv, capsys):
    """argparse drops the "--" of "--mass=--" and stored [] (then: abs() of a list, a traceback)."""
    status, _ = run(*argv)
    err = capsys.readouterr().err
    assert status == 2 and len(err.strip().splitlines()) == 1 and "expected one value, not '--'" in err, err


@pytest.mark.parametrize("vy0", ["15", "33.3", "7.7", "0.1"])
@pytest.mark.parametrize("command", [["table"], ["curves", "--model", "obstacle"]])
def test_json_km_h_is_the_number_typed(command, vy0):
    """``vy0_km_h`` round-trips exactly (it printed 15.000000000000002 from the m/s round trip)."""
    status, out = run(*command, "--json", "--vy0", vy0)
    doc = json.loads(out)
    assert status == 0 and doc["parameters"]["vy0_km_h"] == float(vy0)
    assert f'"vy0_km_h": {float(vy0)!r}' in out


def test_an_inertia_about_the_ground_is_one_warning_line_and_a_table_note(capsys):
    """The paper coach's I_xx given about the ground (+ m H_g² = 23,420 kg m²): accepted, with one plain
    warning line on stderr and the same sentence in the CVS row's explanation."""
    status, out = run("table", "--roll-inertia", "23420")
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 0 and len(err) == 1
    assert err[0].startswith("rollover table: warning: Is I_xx about the CG? I_xx = 23,420 kg m²")
    assert err[0].removeprefix("rollover table: warning: ") in out
    status, out = run("table")
    assert status == 0 and capsys.readouterr().err == "" and "Is I_xx about the CG?" not in out
