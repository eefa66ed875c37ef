"""The commands added to the ``rollover`` command line: screen, uncertainty, compare, engine-check,
``--vehicle FILE``, and the command-line faults (numbers as typed, the ``--dt`` list and range, a closed pipe).

Numbers are checked against formulas written out here (eq 28 for CVS, T/(2 H_g) for SSF, the eq-29
form for CVS at k1, finite differences of eq 28 for the elasticities) or against direct calls of the
model function the command wraps, made in the test.
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
import subprocess
import sys
import types
from pathlib import Path

import pytest

from dashboards.cli import main
from oracles import HG, IXX, G, M, T, cvs_k1, cvs_measured
from rollover import Coach
from rollover import cli as model_cli
from rollover.vehicle_file import dump_vehicle, save_vehicle

ROOT = Path(__file__).resolve().parent.parent
PAPER = "Paper coach (Table 1)"


def run(*argv):
    """The console script in-process: (status, stdout)."""
    out = io.StringIO()
    status = main(list(argv), out=out)
    return status, out.getvalue()


def env():
    return dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))


def one_line_error(capsys, *needles):
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for needle in needles:
        assert needle in err, (needle, err)
    return err


@pytest.fixture
def vehicle_file(tmp_path):
    """The paper coach with H_g = 1.2 m as a vehicle file."""
    return save_vehicle(Coach.paper(cg_height=1.2, name="Test coach, H_g 1.2 m"), tmp_path / "coach.json")


# ---- numbers as typed, --dt, closed pipe --------------------------------------------------------------
@pytest.mark.parametrize("argv, needle", [
    (["table", "--mass", "1_0000"], "--mass: not a plain number: '1_0000'"),
    (["table", "--mass", "0x2800"], "--mass: not a plain number"),
    (["table", "--g", "inf"], "--g: not a plain number: 'inf'"),
    (["table", "--g", "nan"], "--g: not a plain number: 'nan'"),
    (["table", "--k1", "1/"], "--k1: not a plain number"),
    (["table", "--mass", ""], "--mass: not a plain number"),
    (["curves", "--dt", "0.1,,0.2"], "--dt: item 2 of 3 is empty"),
    (["curves", "--dt", "0.1,"], "--dt: item 2 of 2 is empty"),
    (["curves", "--dt", "0.1,1_0"], "--dt: not a plain number: '1_0'"),
    (["curves", "--dt", "1e-12"], "--dt: each duration must lie in [1e-09, 1000] s (got 1e-12 s)"),
    (["curves", "--dt", "0.1,2000"], "--dt: each duration must lie in [1e-09, 1000] s (got 2000 s)"),
    (["curves", "--dt", "0"], "(got 0 s)"),
    (["table", "--vy0", "60.0000001"], "--vy0 must lie in [0, 60] km/h (got 60.0000001)"),
    (["table", "--mass", "60000.0000001"], "(got 60000.0000001)"),
    (["uncertainty", "--samples", "1_0"], "--samples: not a plain number"),
])
def test_number_options_take_plain_literals_and_echo_them(argv, needle, capsys):
    assert main(argv, out=io.StringIO()) == 2
    one_line_error(capsys, needle)


def test_accepted_number_forms():
    for text, value in (("1.2e4", 12000.0), ("12000", 12000.0), ("+12000.", 12000.0), ("1.2E+4", 12000.0)):
        status, out = run("table", "--json", "--mass", text)
        assert status == 0 and json.loads(out)["parameters"]["mass"] == value
    status, out = run("table", "--json", "--inertia-source", "k1", "--k1", "1 / 3")
    assert status == 0 and json.loads(out)["parameters"]["k1"] == pytest.approx(1 / 3, rel=1e-15)
    status, out = run("curves", "--json", "--dt", "1e-9,0.5;1000")
    assert status == 0 and json.loads(out)["durations_s"] == [1e-9, 0.5, 1000.0]


def test_a_closed_pipe_ends_quietly_in_a_shell_pipeline():
    """A closed pipe: ``rollover curves --json --dt "$(seq -s, 0.001 0.001 3)" | head -c1``."""
    script = (f'"{sys.executable}" -m rollover curves --json --dt "$(seq -s, 0.001 0.001 3)" | head -c1; '
              'echo " status=${PIPESTATUS[0]}"')
    proc = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=120, cwd=ROOT, env=env())
    assert proc.stdout == "{ status=141\n"
    assert proc.stderr == ""


@pytest.mark.parametrize("module", ["rollover", "dashboards"])
def test_a_closed_pipe_is_quiet_for_every_command(module):
    """The reader goes away after one byte: no traceback, status 141 (as a Unix tool on SIGPIPE)."""
    proc = subprocess.Popen([sys.executable, "-m", module, "curves", "--json", "--dt",
                             ",".join(f"{0.001 * i:.3f}" for i in range(1, 3001))],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT, env=env())
    assert proc.stdout.read(1) == b"{"
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141
    assert err == ""


# ---- --vehicle FILE ---------------------------------------------------------------------------------
@pytest.mark.parametrize("command", [name for name, c in model_cli.COMMANDS.items() if c.parameters]
                         + ["report"])
def test_every_command_with_vehicle_options_takes_a_vehicle_file(command, vehicle_file):
    from dashboards.cli import build_parser

    args = build_parser().parse_args([command, "--vehicle", str(vehicle_file), "--mass", "12000"])
    coach = model_cli.scenario_from_args(args).coach
    assert coach.cg_height == 1.2 and coach.mass == 12000.0  # the file, then the explicit option on top
    assert coach.roll_inertia == IXX and coach.name == "Test coach, H_g 1.2 m"


def test_table_from_a_vehicle_file(vehicle_file):
    status, out = run("table", "--json", "--vehicle", str(vehicle_file))
    doc = json.loads(out)
    rows = {r["key"]: r for r in doc["rows"]}
    assert status == 0 and doc["preset"] == "Test coach, H_g 1.2 m"
    assert rows["CVS"]["speed_m_s"] == pytest.approx(cvs_measured(hg=1.2), rel=1e-12)
    status, out = run("table", "--json", "--vehicle", str(vehicle_file), "--cg-height", "1.3", "--vy0", "20")
    rows = {r["key"]: r for r in json.loads(out)["rows"]}
    assert status == 0 and rows["CVS"]["speed_m_s"] == pytest.approx(cvs_measured(hg=1.3), rel=1e-12)


def test_curves_from_a_vehicle_file(vehicle_file):
    a = json.loads(run("curves", "--json", "--vehicle", str(vehicle_file), "--dt", "0.5")[1])
    b = json.loads(run("curves", "--json", "--cg-height", "1.2", "--dt", "0.5")[1])
    assert a["k"] == b["k"] and a["parameters"]["cg_height"] == 1.2


def _bad_document(change):
    doc = json.loads(dump_vehicle(Coach.paper()))
    change(doc)
    return json.dumps(doc)


BAD_FILES = [
    ("unknown key", _bad_document(lambda d: d["parameters"].update(wheelbase=3.0)), "unknown key 'parameters.wheelbase'"),
    ("missing key", _bad_document(lambda d: d["parameters"].pop("mass")), "missing required key 'parameters.mass' [kg]"),
    ("wrong type", _bad_document(lambda d: d["parameters"].update(mass="heavy")), "'parameters.mass' [kg] must be a number"),
    ("out of bounds", _bad_document(lambda d: d["parameters"].update(cg_height=9.0)), "'parameters.cg_height' [m] must lie in"),
    ("impossible", _bad_document(lambda d: d["parameters"].update(body_height=1.0)), "body_height"),
    ("not JSON", "{", "not a JSON vehicle file"),
    ("NaN", _bad_document(lambda d: None).replace("10138.0", "NaN"), "NaN"),
]


@pytest.mark.parametrize("text, needle", [b[1:] for b in BAD_FILES], ids=[b[0] for b in BAD_FILES])
@pytest.mark.parametrize("command", ["table", "curves", "engine-check"])
def test_a_bad_vehicle_file_is_one_line_naming_the_key(command, text, needle, tmp_path, capsys):
    path = tmp_path / "bad.json"
    path.write_text(text, encoding="utf-8")
    assert main([command, "--vehicle", str(path)], out=io.StringIO()) == 2
    one_line_error(capsys, f"rollover {command}: error: --vehicle {path}: ", needle)


def test_vehicle_file_errors(vehicle_file, tmp_path, capsys):
    assert main(["table", "--vehicle", str(tmp_path / "missing.json")], out=io.StringIO()) == 2
    one_line_error(capsys, "cannot read vehicle file")
    assert main(["table", "--vehicle", str(vehicle_file), "--preset", PAPER], out=io.StringIO()) == 2
    one_line_error(capsys, "give --preset or --vehicle, not both")
    assert main(["table", "--vehicle", str(vehicle_file), "--body-height", "1.1"], out=io.StringIO()) == 2
    one_line_error(capsys, "--body-height must be > --cg-height = 1.2 m")


# ---- compare ----------------------------------------------------------------------------------------
def test_compare_a_preset_and_a_file_json(vehicle_file):
    status, out = run("compare", PAPER, str(vehicle_file), "--vy0", "30", "--json")
    assert status == 0
    doc = json.loads(out)
    rows = {r["key"]: r for r in doc["rows"]}
    assert doc["vehicles"] == [PAPER, "Test coach, H_g 1.2 m"] and doc["vy0_km_h"] == 30.0
    assert doc["lateral_speed_m_s"] == pytest.approx(30 / 3.6, rel=1e-15)
    assert rows["ssf"]["values"] == pytest.approx([T / (2 * HG), T / 2.4], rel=1e-15)
    cvs = [cvs_measured(), cvs_measured(hg=1.2)]
    assert rows["cvs_measured"]["unit"] == "m/s"
    assert rows["cvs_measured"]["values"] == pytest.approx(cvs, rel=1e-12)
    assert rows["cvs_measured"]["values_km_h"] == pytest.approx([3.6 * v for v in cvs], rel=1e-12)
    assert rows["cvs_measured"]["diff_km_h"] == pytest.approx([0.0, 3.6 * (cvs[1] - cvs[0])], rel=1e-9, abs=1e-12)
    assert rows["cvs_k1"]["values"] == pytest.approx([cvs_k1(0.404), cvs_k1(0.404, hg=1.2)], rel=1e-12)
    # on a curb of height h the pivot is h higher: eq (28) with H_g − h in place of H_g
    assert rows["cvs_curb_10cm"]["values"] == pytest.approx([cvs_measured(hg=HG - 0.10), cvs_measured(hg=1.1)],
                                                            rel=1e-12)
    assert rows["outcome"]["values"] == ["on its side (90°)", "on its side (90°)"]  # CVS < 30 km/h < V2


def test_compare_matches_the_single_vehicle_table(vehicle_file):
    doc = json.loads(run("compare", PAPER, str(vehicle_file), "--json")[1])
    v2 = {r["key"]: r for r in doc["rows"]}["v2"]["values"]
    for i, argv in enumerate([[], ["--vehicle", str(vehicle_file)]]):
        rows = {r["key"]: r for r in json.loads(run("table", "--json", *argv)[1])["rows"]}
        assert v2[i] == pytest.approx(rows["V2"]["speed_m_s"], rel=1e-12)
    assert doc["vy0_km_h"] is None and "outcome" not in {r["key"] for r in doc["rows"]}


def test_compare_text_in_km_h(vehicle_file):
    status, out = run("compare", PAPER, str(vehicle_file), PAPER)
    assert status == 0
    assert "CVS, measured I_xx [km/h]" in out and "SSF = T/(2 H_g) [-]" in out
    line = next(x for x in out.splitlines() if x.strip().startswith("CVS, measured I_xx"))
    d = 3.6 * (cvs_measured(hg=1.2) - cvs_measured())
    assert f"{3.6 * cvs_measured():.2f}" in line and f"({d:+.2f})" in line and "(+0.00)" in line


@pytest.mark.parametrize("argv, needle", [
    (["compare", PAPER], "give 2 to 4 vehicles (got 1)"),
    (["compare", PAPER, PAPER, PAPER, PAPER, PAPER], "give 2 to 4 vehicles (got 5)"),
    (["compare", PAPER, "no such coach"], "vehicle 'no such coach' is neither a preset name"),
    (["compare", PAPER, PAPER, "--vy0", "70"], "--vy0 must lie in [0, 60] km/h (got 70)"),
    (["compare", PAPER, PAPER, "--vy0", "1_0"], "--vy0: not a plain number"),
])
def test_compare_bad_arguments(argv, needle, capsys):
    assert main(argv, out=io.StringIO()) == 2
    one_line_error(capsys, needle)


def test_compare_a_bad_file_names_the_key(tmp_path, capsys):
    path = tmp_path / "bad.json"
    path.write_text(BAD_FILES[0][1], encoding="utf-8")
    assert main(["compare", PAPER, str(path)], out=io.StringIO()) == 2
    one_line_error(capsys, "unknown key 'parameters.wheelbase'")


# ---- uncertainty ------------------------------------------------------------------------------------
UNC = ("--samples", "256", "--v2-samples", "8", "--v2-sobol-samples", "32", "--seed", "3")


@pytest.fixture(scope="module")
def uncertainty_doc():
    status, out = run("uncertainty", *UNC, "--vy0", "30", "--spread", "cg_height=1%", "--json")
    assert status == 0
    return json.loads(out)


def test_uncertainty_json_shape_and_units(uncertainty_doc):
    doc = uncertainty_doc
    assert doc["vy0_km_h"] == pytest.approx(30.0, rel=1e-15)
    assert doc["lateral_speed_m_s"] == pytest.approx(30 / 3.6, rel=1e-15)
    assert "m/s" in doc["units"]["speeds"] and "km/h" in doc["units"]["speeds"]
    for key in ("CVS", "V2"):
        e = doc[key]
        assert e["unit"] == "m/s"
        for q in ("p05", "median", "p95"):
            assert e[f"{q}_km_h"] == pytest.approx(3.6 * e[q], rel=1e-15)
        assert e["p05"] < e["median"] < e["p95"]
        assert 0.0 <= e["probability_at_vy0"] <= 1.0
        assert set(e["sobol"]) >= {"first_order", "total"} and e["elasticities"]
        assert isinstance(e["n_invalid"], int)
    assert doc["CVS"]["n_samples"] == 256 and doc["V2"]["n_samples"] == 8
    cg = next(s for s in doc["spreads"] if s["parameter"] == "cg_height")
    assert cg["unit"] == "m" and "σ = 0.01 (relative)" in cg["distribution"] and cg["basis"] == "command line"


def test_uncertainty_numbers(uncertainty_doc):
    """Against the direct call and independent checks: eq (28) at the nominal coach, the 0/1 limits of the
    probabilities well inside (CVS, V2), elasticities by finite differences of eq (28), Sobol' sum ≈ 1."""
    from rollover.uncertainty import uncertainty_analysis, uncertainty_from_strings

    doc = uncertainty_doc
    coach = Coach.paper()
    direct = uncertainty_analysis(coach, uncertainty_from_strings(["cg_height=1%"], coach), lateral_speed=30 / 3.6,
                                  n_samples=256, n_v2=8, n_sobol_v2=32, seed=3).to_dict()
    for key in ("CVS", "CVS_k1", "V2"):
        for q in ("p05", "median", "p95", "n_invalid"):
            assert doc[key][q] == direct[key][q]
        assert doc[key]["elasticities"] == direct[key]["elasticities"]
    assert doc["CVS"]["sobol"]["total"] == direct["CVS"]["sobol"]["total"]
    assert doc["CVS"]["nominal"] == pytest.approx(cvs_measured(), rel=1e-12)
    # 30 km/h is above every CVS sample (p95 ≈ 17 km/h) and below every V2 sample (p05 ≈ 40 km/h)
    assert doc["CVS"]["probability_at_vy0"] == 1.0 and doc["V2"]["probability_at_vy0"] == 0.0
    h = 1e-6
    fd = (math.log(cvs_measured(hg=HG * (1 + h))) - math.log(cvs_measured(hg=HG * (1 - h)))) / (2 * h)
    assert doc["CVS"]["elasticities"]["cg_height"] == pytest.approx(fd, rel=1e-6)
    fd_m = (math.log(cvs_measured(m=M * (1 + h))) - math.log(cvs_measured(m=M * (1 - h)))) / (2 * h)
    assert doc["CVS"]["elasticities"]["mass"] == pytest.approx(fd_m, rel=1e-6)
    assert sum(v for v in doc["CVS"]["sobol"]["first_order"].values() if v) == pytest.approx(1.0, abs=0.05)


def test_uncertainty_text_in_km_h():
    status, out = run("uncertainty", *UNC)
    assert status == 0
    header = out.splitlines()[1]
    for column in ("nominal [km/h]", "median [km/h]", "5 % [km/h]", "95 % [km/h]", "P(rolls) at V_y0 [%]",
                   "invalid [samples]"):
        assert column in header
    cvs_line = next(x for x in out.splitlines() if x.strip().startswith("CVS "))
    assert f"{3.6 * cvs_measured():.2f}" in cvs_line
    assert "Sobol' indices of CVS, S1 / ST with 95 % half-widths [-]" in out


@pytest.mark.parametrize("spread, needle", [
    ("cg_height=-1", "--spread: spread of cg_height [m]"),
    ("wheelbase=1", "--spread: spread must be NAME=VALUE"),
    ("cg_height", "--spread: spread must be NAME=VALUE"),
    ("body_height=abc", "--spread: spread of body_height [m]: cannot read 'abc'"),
    ("body_height=9..10", "body_height"),
])
def test_uncertainty_bad_spreads(spread, needle, capsys):
    assert main(["uncertainty", *UNC, "--spread", spread], out=io.StringIO()) == 2
    one_line_error(capsys, "rollover uncertainty: error: ", needle)


def test_uncertainty_bad_sample_count(capsys):
    assert main(["uncertainty", "--samples", "0"], out=io.StringIO()) == 2
    one_line_error(capsys, "--samples must be an integer >= 1 (got 0)")


# ---- engine-check -----------------------------------------------------------------------------------
def fake_engine_check(coach, epsilon=0.02, *, rtol=1e-4, settings=None, kinds=("cvs", "v2")):
    """The shape of rollover.engine.engine_check's dict, with made-up engine values."""
    ours = {"cvs": cvs_measured(coach.mass, coach.track, coach.cg_height, coach.roll_inertia, coach.g), "v2": 11.45}
    out = dict(epsilon=epsilon, rtol=rtol, settings={"timestep": 1e-4}, run_time_s=4.25)
    out["cvs"] = dict(ours=ours["cvs"], below=False, above=True, bracket=True, engine=1.001 * ours["cvs"],
                      engine_low=1.0009 * ours["cvs"], engine_high=1.0011 * ours["cvs"], tolerance=8.5e-5,
                      ratio=1.001, notes=[], runs=12, run_time_s=2.0)
    out["v2"] = dict(ours=11.45, below=True, above=True, bracket=False, engine=float("nan"), engine_low=float("nan"),
                     engine_high=float("nan"), tolerance=float("nan"), ratio=float("nan"),
                     notes=["a corner dipped below the ground"], runs=10, run_time_s=2.25)
    return out


@pytest.fixture
def fake_engine(monkeypatch):
    """The engine faked: :func:`fake_engine_check`, and a stand-in ``mujoco`` module, because the command
    refuses before anything runs when mujoco is missing (the suite runs without the [engine] extra)."""
    monkeypatch.setitem(sys.modules, "mujoco", types.ModuleType("mujoco"))
    monkeypatch.setattr("rollover.engine.engine_check", fake_engine_check)


def test_engine_check_formatting(fake_engine, vehicle_file):
    status, out = run("engine-check", "--json", "--vehicle", str(vehicle_file), "--epsilon", "0.05")
    doc = json.loads(out)
    assert status == 0 and doc["epsilon"] == 0.05 and doc["preset"] == "Test coach, H_g 1.2 m"
    assert doc["cvs"]["bracket"] is True and doc["cvs"]["ratio"] == 1.001
    assert doc["cvs"]["ours"] == pytest.approx(cvs_measured(hg=1.2), rel=1e-12)
    assert doc["cvs"]["ours_km_h"] == pytest.approx(3.6 * cvs_measured(hg=1.2), rel=1e-12)
    assert doc["v2"]["bracket"] is False and doc["v2"]["ratio"] is None and doc["v2"]["engine_km_h"] is None
    assert doc["units"]["ratio"].startswith("-") and doc["run_time_s"] == 4.25
    status, out = run("engine-check")
    assert status == 0
    assert "ours [km/h]" in out and "engine [km/h]" in out and "engine/ours [-]" in out
    cvs_line = next(x for x in out.splitlines() if x.strip().startswith("CVS"))
    assert f"{3.6 * cvs_measured():.2f}" in cvs_line and "1.00100" in cvs_line and cvs_line.rstrip().endswith("yes")
    assert "8.5e-05" in cvs_line and "bisected to ±0.01 %" in out
    assert next(x for x in out.splitlines() if x.strip().startswith("V2 (180°)  ")).rstrip().endswith("NO")
    assert "a corner dipped below the ground" in out and "run time 4.2 s" in out


def test_engine_check_without_mujoco(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco -> ImportError
    assert main(["engine-check"], out=io.StringIO()) == 2
    one_line_error(capsys, "needs the optional 'mujoco' package (the [engine] extra)", "rollover[engine]")


@pytest.mark.parametrize("argv, needle", [(["--epsilon", "0.7"], "--epsilon must lie in (0, 0.5) (got 0.7)"),
                                          (["--epsilon", "0"], "--epsilon must lie in (0, 0.5) (got 0)"),
                                          (["--rtol", "-1"], "--rtol must lie in [1e-06, 0.5)")])
def test_engine_check_bad_options(argv, needle, fake_engine, capsys):
    assert main(["engine-check", *argv], out=io.StringIO()) == 2
    one_line_error(capsys, needle)


@pytest.mark.xdist_group("paper_coach_engine")
def test_engine_check_real_run_on_the_paper_coach(shared_engine_runs):
    """One real MuJoCo run (~5 s): the JSON shape, and the engine within 1 % (CVS) and 2 % (V2) of ours."""
    pytest.importorskip("mujoco")
    from rollover.rollover_180 import critical_velocity_180

    status, out = run("engine-check", "--json")
    assert status == 0
    doc = json.loads(out)
    assert doc["epsilon"] == 0.02 and doc["run_time_s"] > 0
    assert doc["cvs"]["ours"] == pytest.approx(cvs_measured(), rel=1e-12)
    assert doc["v2"]["ours"] == pytest.approx(float(critical_velocity_180(T, HG, 3.2, roll_inertia=IXX, mass=M, g=G)),
                                              rel=1e-12)
    for kind, tol in (("cvs", 0.01), ("v2", 0.02)):
        e = doc[kind]
        assert isinstance(e["bracket"], bool) and isinstance(e["below"], bool) and isinstance(e["above"], bool)
        assert e["ratio"] == pytest.approx(e["engine"] / e["ours"], rel=1e-12)
        assert abs(e["ratio"] - 1) < tol
        # bisected to the stated ±0.01 % (it stopped at ±0.05 %, every ratio on one grid: 1.00081, 1.00157)
        assert doc["rtol"] == 1e-4 and 0 < e["tolerance"] <= 1e-4
        assert e["engine_low"] < e["engine"] < e["engine_high"]
        assert (e["engine_high"] - e["engine_low"]) / 2 <= 1e-4 * e["engine"] * (1 + 1e-12)
        assert e["engine_km_h"] == pytest.approx(3.6 * e["engine"], rel=1e-15)


# ---- screen -----------------------------------------------------------------------------------------
def write_fleet(path):
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["name", "mass", "track", "cg_height", "body_height", "k1", "g"])
        w.writerow(["good", M, T, HG, 3.2, 0.404, G])
        w.writerow(["low body", M, T, HG, 1.0, 0.404, G])
    return path


def test_screen_command(tmp_path, capsys):
    import pandas as pd

    src, dst = write_fleet(tmp_path / "fleet.csv"), tmp_path / "out.csv"
    assert main(["screen", str(src), "-o", str(dst), "--vy0", "20"], out=io.StringIO()) == 1  # one bad row
    err = capsys.readouterr().err
    assert "line 3" in err and "wrote" in err and "Traceback" not in err
    table = pd.read_csv(dst)
    assert list(table["status"])[0] == "ok" and list(table["status"])[1] != "ok"
    assert table["cvs_km_h"][0] == pytest.approx(3.6 * cvs_k1(0.404), rel=1e-12)
    assert table["ssf"][0] == pytest.approx(T / (2 * HG), rel=1e-15)
    assert table["outcome_at_vy0"][0] == "on its side (90°)"  # CVS 16.01 < 20 km/h < V2


def test_screen_all_good_is_0_and_html_through_the_console_script(tmp_path, capsys):
    src = tmp_path / "fleet.csv"
    src.write_text(f"name,mass,track,cg_height,body_height,k1\ngood,{M},{T},{HG},3.2,0.404\n", encoding="utf-8")
    html = tmp_path / "fleet.html"
    assert main(["screen", str(src), "-o", str(tmp_path / "o.csv"), "--html", str(html)], out=io.StringIO()) == 0
    assert html.read_text(encoding="utf-8").lstrip().lower().startswith("<!doctype html>")
    capsys.readouterr()
    # the model command line has no report writer: --html is a one-line error there
    assert model_cli.main(["screen", str(src), "-o", str(tmp_path / "o2.csv"), "--html", str(html)]) == 2
    one_line_error(capsys, "--html needs the dashboards package")


def test_screen_missing_input_is_2(tmp_path, capsys):
    assert main(["screen", str(tmp_path / "none.csv"), "-o", str(tmp_path / "o.csv")], out=io.StringIO()) == 2
    one_line_error(capsys, "rollover screen: error:")


def test_help_states_the_exit_statuses(capsys):
    for argv in (["--help"], ["table", "--help"]):
        assert main(argv) == 0
        text = " ".join(capsys.readouterr().out.split())
        assert "exit status: 0 success; 1 'screen' only" in text and "141" in text and "2 a bad option" in text
    assert "141" in model_cli.main.__doc__ and "1 ``screen`` only" in model_cli.main.__doc__


# ---- start-up weight --------------------------------------------------------------------------------
def test_python_m_rollover_table_loads_no_heavy_package():
    """``python -m rollover table`` builds only the table's options: no pandas (screen), mujoco (engine),
    SALib (uncertainty), panel/bokeh/holoviews (the UI)."""
    code = ("import runpy, sys\n"
            "sys.argv = ['rollover', 'table']\n"
            "try:\n    runpy.run_module('rollover', run_name='__main__', alter_sys=True)\n"
            "except SystemExit as exc:\n    assert exc.code == 0, exc.code\n"
            "heavy = ('pandas', 'panel', 'bokeh', 'holoviews', 'mujoco', 'SALib', 'dashboards', 'dask')\n"
            "print('HEAVY', sorted({m.split('.')[0] for m in sys.modules if m.split('.')[0] in heavy}))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT, env=env())
    assert proc.returncode == 0, proc.stderr
    assert "CVS1 (k1 = 1/3)" in proc.stdout
    assert proc.stdout.strip().splitlines()[-1] == "HEAVY []"


def test_parsed_values_reach_the_model_as_plain_numbers():
    """The typed-text float never leaks: C APIs (socket ports) and the exact-type fast paths need plain types."""
    from dashboards.cli import build_parser

    args = build_parser().parse_args(["serve", "--port", "5006"])
    assert type(args.port) is int
    args = build_parser().parse_args(["table", "--mass", "12000", "--cg-height", "1.2", "--vy0", "20"])
    scenario = model_cli.scenario_from_args(args)
    assert type(scenario.coach.mass) is float and type(scenario.coach.cg_height) is float
    assert type(scenario.lateral_speed) is float


@pytest.mark.parametrize("argv, needle", [(["--vy0", "1_0"], "--vy0: not a plain number: '1_0'"),
                                          (["--vy0", "nan"], "--vy0: not a plain number: 'nan'"),
                                          (["--chunk-rows", "1_000"], "--chunk-rows: not a plain number")])
def test_screen_numbers_follow_the_same_rule(argv, needle, tmp_path, capsys):
    src = write_fleet(tmp_path / "fleet.csv")
    assert main(["screen", str(src), "-o", str(tmp_path / "o.csv"), *argv], out=io.StringIO()) == 2
    one_line_error(capsys, needle)
    assert not (tmp_path / "o.csv").exists()


# ---- report sections: compare, uncertainty, engine check ---------------------------------------------
def test_report_adds_the_compare_uncertainty_and_engine_sections(tmp_path, monkeypatch, capsys, report_file):
    import rollover.cli.engine_check as ec

    fake = {"cvs": {"ours": 4.63, "engine": 4.64, "ratio": 1.0008, "bracket": True, "notes": []},
            "v2": {"ours": 11.45, "engine": 11.47, "ratio": 1.0016, "bracket": True, "notes": []},
            "epsilon": 0.02, "run_time_s": 0.0}
    monkeypatch.setattr(ec, "engine_data", lambda coach, **kw: fake)  # the real run is tested in test_engine*
    out = tmp_path / "r.html"
    names = ["Paper coach (Table 1)", "Paper coach on a 15 cm curb"]
    assert main(["report", "-o", str(out), "--uncertainty", "--engine", "--compare", *names]) == 0
    text = out.read_text(encoding="utf-8")
    for section in ('id="compare"', 'id="uncertainty"', 'id="engine-check"'):
        assert section in text
    assert "1.0016" in text  # the engine ratio reaches the page
    assert 'id="compare"' not in report_file.read_text(encoding="utf-8")  # the default: none


def test_report_compare_needs_two_to_four_vehicles(tmp_path, capsys):
    assert main(["report", "-o", str(tmp_path / "r.html"), "--compare", "Paper coach (Table 1)"]) == 2
    assert "--compare takes 2-4 vehicles (got 1)" in capsys.readouterr().err
