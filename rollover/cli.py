"""The ``rollover`` command line: critical-speed table, critical-force curves, HTML report, dashboard.

::

    rollover table [--json] [parameter options]
    rollover curves --model obstacle|two-vehicle-y|two-vehicle-z [--variant V] [--vy0 KMH] [--dt LIST] [--json]
    rollover report -o report.html [--title TEXT] [parameter options]
    rollover serve [--port N] [--show]

Parameter options use the model's parameter names (``--cg-height`` is ``Coach.cg_height``) in SI
units, except ``--vy0`` which is in km/h: the command line converts km/h only here, at its edge.
A bad value exits with status 2 and a one-line message naming the option and its allowed range.

This module imports neither Panel nor HoloViews at module level (``report`` and ``serve`` do, when
they run), so ``import rollover`` stays light.

Examples
--------
>>> main(["table", "--json"]) == 0  # doctest: +ELLIPSIS
{...
True
"""
from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from fractions import Fraction

from . import __version__, geometry, presets
from .coach import Coach
from .domain import STATUS_REASONS
from .scenario import Scenario, from_kmh, to_kmh
from .two_vehicle_impact import VARIANTS

__all__ = ["main", "build_parser", "scenario_from_args", "table_data", "curves_data", "CliError",
           "PARAMETER_OPTIONS", "MODELS"]

#: The --model choices of ``rollover curves``: (Scenario method, component).
MODELS = {"obstacle": ("obstacle", None), "two-vehicle-y": ("two_vehicle", "y"),
          "two-vehicle-z": ("two_vehicle", "z")}

#: Default --dt of ``rollover curves`` [s]: a 1-2-5 grid over the paper's plotted range.
DEFAULT_DT = (0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0)


class _Option:
    """A command-line option bound to a ``param`` parameter of :class:`Coach` or :class:`Scenario`."""

    def __init__(self, flag, owner, name, metavar=None, unit="", scale=1.0, kind=float):
        self.flag, self.owner, self.name, self.metavar = flag, owner, name, metavar
        self.unit, self.scale, self.kind = unit, scale, kind

    @property
    def parameter(self):
        cls = Coach if self.owner == "coach" else Scenario
        return cls.param[self.name]

    @property
    def dest(self):
        return self.flag.lstrip("-").replace("-", "_")

    def to_model(self, value):
        """Command-line units -> SI (only --vy0 differs: km/h -> m/s)."""
        return float(from_kmh(value)) if self.scale != 1.0 else value

    def to_cli(self, value):
        return float(to_kmh(value)) if self.scale != 1.0 else value

    def range_text(self):
        p = self.parameter
        lo, hi = (None if b is None else self.to_cli(b) for b in p.bounds)
        lo_inc, hi_inc = getattr(p, "inclusive_bounds", (True, True))
        unit = f" {self.unit}" if self.unit and self.unit != "-" else ""
        return (f"{'[' if lo_inc else '('}{_g(lo, '-inf')}, {_g(hi, 'inf')}{']' if hi_inc else ')'}{unit}")

    def check(self, value):
        """Raise :class:`CliError` when ``value`` (command-line units) is outside the param bounds."""
        p = self.parameter
        lo, hi = (None if b is None else self.to_cli(b) for b in p.bounds)
        lo_inc, hi_inc = getattr(p, "inclusive_bounds", (True, True))
        tol = 1e-12 * max(1.0, abs(value))  # km/h <-> m/s round trip
        bad = ((lo is not None and (value < lo - tol if lo_inc else value <= lo)) or
               (hi is not None and (value > hi + tol if hi_inc else value >= hi)))
        if bad:
            raise CliError(f"{self.flag} must lie in {self.range_text()} (got {_g(value)})")

    def help(self, coach):
        p = self.parameter
        doc = (p.doc or "").strip()
        if self.scale != 1.0:
            doc = doc.replace("[m/s]", "[km/h]")
        if self.owner == "coach":
            default = f"default: the preset's (Table 1 coach: {_g(self.to_cli(getattr(coach, self.name)))})"
        else:
            default = f"default {_g(self.to_cli(p.default))}"
        return f"{doc} Range {self.range_text()}; {default}.".replace("%", "%%")


#: Every parameter option, in the order of ``--help``.
PARAMETER_OPTIONS = [
    _Option("--mass", "coach", "mass", "KG", "kg"),
    _Option("--track", "coach", "track", "M", "m"),
    _Option("--cg-height", "coach", "cg_height", "M", "m"),
    _Option("--roll-inertia", "coach", "roll_inertia", "KGM2", "kg m²"),
    _Option("--k1", "coach", "k1", "K1", "-"),
    _Option("--impact-height", "coach", "impact_height", "M", "m"),
    _Option("--body-height", "coach", "body_height", "M", "m"),
    _Option("--trip-height", "coach", "trip_height", "M", "m"),
    _Option("--g", "coach", "g", "M/S2", "m/s²"),
    _Option("--vy0", "scenario", "lateral_speed", "KMH", "km/h", scale=3.6),
    _Option("--friction", "scenario", "friction", "KF", "-"),
    _Option("--dt-min", "scenario", "duration_min", "S", "s"),
    _Option("--dt-max", "scenario", "duration_max", "S", "s"),
    _Option("--n-dt", "scenario", "n_durations", "N", "", kind=int),
]

#: Model parameter name -> option, to rewrite the model's ValueError messages in option names.
_PARAM_TO_FLAG = {o.name: o.flag for o in PARAMETER_OPTIONS}
_PARAM_TO_FLAG.update(inertia_source="--inertia-source", variant="--variant", preset="--preset",
                      duration="--dt", lateral_speed="--vy0")


class CliError(Exception):
    """A bad command-line value: reported as one line on stderr with exit status 2."""

    def __init__(self, message, prog=None):
        super().__init__(message)
        self.prog = prog


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage block) and exit status 2."""

    def error(self, message):
        raise CliError(f"{message} (see '{self.prog} --help')", prog=self.prog)


def _g(value, none="?"):
    if value is None:
        return none
    if isinstance(value, float) and math.isfinite(value):
        return f"{value:.6g}"
    return str(value)


def _number(kind):
    def parse(text):
        try:
            value = float(Fraction(text.strip())) if "/" in text else float(text)
        except (ValueError, ZeroDivisionError):
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"must be finite (got {text!r})")
        if kind is int:
            if value != int(value):
                raise argparse.ArgumentTypeError(f"not an integer: {text!r}")
            return int(value)
        return value
    parse.__name__ = kind.__name__
    return parse


def _duration_list(text):
    parse = _number(float)
    values = [parse(part) for part in text.replace(";", ",").split(",") if part.strip()]
    if not values:
        raise argparse.ArgumentTypeError("give at least one duration, e.g. 0.01,0.1,1")
    return values


def _add_parameter_options(parser):
    paper = Coach.paper()
    names = presets.preset_names()
    group = parser.add_argument_group(
        "vehicle and scenario parameters",
        "SI units except --vy0 (km/h). Unset options take the preset's value (the paper's Table 1 coach "
        "by default). A value outside its range exits with status 2.")
    group.add_argument("--preset", metavar="NAME", default=presets.PAPER_PRESET,
                       help="Start from this vehicle preset; one of: "
                            + "; ".join(repr(n) for n in names).replace("%", "%%")
                            + f". Default {presets.PAPER_PRESET!r}.")
    for opt in PARAMETER_OPTIONS:
        group.add_argument(opt.flag, dest=opt.dest, metavar=opt.metavar, type=_number(opt.kind),
                           default=None, help=opt.help(paper))
    group.add_argument("--inertia-source", choices=Coach.param.inertia_source.objects, default=None,
                       help="'measured': use --roll-inertia; 'k1': I_xx = k1 m (T²/4 + H_g²), and the "
                            "mass cancels. Default: the preset's (measured for the paper coach).")
    group.add_argument("--variant", choices=list(VARIANTS), default=None,
                       help="Energy balance of §2.2: eq (24) as printed (dimensionally inconsistent), "
                            "energy-consistent, or rigid-pivot. Default printed.")


def build_parser():
    """The argparse parser of ``rollover`` with its four subcommands."""
    parser = _Parser(prog="rollover", description=(
        "Coach tripped rollover (Wu, Wang & Chen, Symmetry 2024, 16, 543): critical speeds, "
        "critical impact forces, HTML reports and the dashboard."))
    parser.add_argument("--version", action="version", version=f"rollover {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    p = sub.add_parser("table", help="critical speeds CVS, CVS1, CVS2, V2 beside the paper's values",
                       description="The critical-speed table (eqs 28–31 and §3.2) for the vehicle, each "
                                   "speed in km/h and m/s beside the value the paper prints, with why "
                                   "they differ, and the outcome at --vy0.")
    p.add_argument("--json", action="store_true", help="print JSON instead of a readable table")
    _add_parameter_options(p)

    p = sub.add_parser("curves", help="critical impact force against collision duration (§2.1, §2.2)",
                       description="Critical force coefficient k = F/(m g) against the collision duration "
                                   "Δt: obstacle (§2.1, eq 14), or two-vehicle k_Gy with k_Gz = 0 and "
                                   "k_Gz with k_Gy = 0 (§2.2, eq 24 and its variants). Points with no "
                                   "critical force say why.")
    p.add_argument("--model", choices=list(MODELS), default="obstacle", help="which model (default obstacle)")
    p.add_argument("--dt", type=_duration_list, metavar="LIST", default=None,
                   help="comma-separated collision durations Δt [s], each > 0; default "
                        + ",".join(f"{x:g}" for x in DEFAULT_DT))
    p.add_argument("--json", action="store_true", help="print JSON instead of a readable table")
    _add_parameter_options(p)

    p = sub.add_parser("report", help="write a standalone, offline HTML report",
                       description="Write one self-contained HTML file (JavaScript and CSS inline, no "
                                   "network) with the inputs, the critical-speed table, every figure "
                                   "family as interactive Bokeh plots, the paper check and a run record.")
    p.add_argument("-o", "--output", metavar="PATH", default="rollover-report.html",
                   help="output file ('-' for stdout); default rollover-report.html")
    p.add_argument("--title", metavar="TEXT", default=None, help="report title (default from the preset)")
    _add_parameter_options(p)

    p = sub.add_parser("serve", help="start the Panel dashboard (the same as 'panel serve app.py')",
                       description="Serve the interactive dashboard with Panel/Bokeh on localhost.")
    p.add_argument("--port", type=_number(int), default=5006, metavar="N", help="port (default 5006; 0 = any free)")
    p.add_argument("--address", default="localhost", metavar="HOST", help="address to bind (default localhost)")
    p.add_argument("--show", action="store_true", help="open the page in a web browser")
    p.add_argument("--allow-websocket-origin", action="append", default=None, metavar="HOST[:PORT]",
                   help="extra allowed websocket origin (repeatable)")
    return parser


# ---- parameters -----------------------------------------------------------------------------
def _model_error(exc):
    """A model ValueError rewritten with option names instead of parameter names."""
    text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    names = sorted(_PARAM_TO_FLAG, key=len, reverse=True)
    pattern = re.compile(r"\b(" + "|".join(map(re.escape, names)) + r")\b")
    # rewrite outside quoted values only (a preset name may contain "k1")
    parts = re.split(r"('[^']*'|\"[^\"]*\")", text)
    text = "".join(part if i % 2 else pattern.sub(lambda m: _PARAM_TO_FLAG[m.group(1)], part)
                   for i, part in enumerate(parts))
    # param's own messages: "Number parameter 'Coach.mass' must be at least 500.0, not 1."
    return re.sub(r"\w+ parameter '(?:Coach|Scenario)\.(--[\w-]+)'", r"\1", text)


def scenario_from_args(args):
    """Build the :class:`Scenario` the options describe; raise :class:`CliError` on a bad value."""
    coach_kw, scenario_kw = {}, {}
    for opt in PARAMETER_OPTIONS:
        value = getattr(args, opt.dest, None)
        if value is None:
            continue
        opt.check(value)
        (coach_kw if opt.owner == "coach" else scenario_kw)[opt.name] = opt.to_model(value)
    if getattr(args, "inertia_source", None):
        coach_kw["inertia_source"] = args.inertia_source
    if getattr(args, "variant", None):
        scenario_kw["variant"] = args.variant
    try:
        coach = presets.coach_from_preset(args.preset, **coach_kw)
        coach.check()
        return Scenario(coach=coach, **scenario_kw)
    except ValueError as exc:
        raise CliError(_model_error(exc)) from None


def _parameters(scenario):
    """The inputs as a JSON-able dict, SI plus V_y0 in km/h."""
    c = scenario.coach
    out = {name: getattr(c, name) for name in ("mass", "track", "cg_height", "roll_inertia", "k1",
                                               "inertia_source", "impact_height", "body_height",
                                               "trip_height", "g")}
    out.update(vy0_km_h=float(to_kmh(scenario.lateral_speed)), lateral_speed_m_s=scenario.lateral_speed,
               friction=scenario.friction, variant=scenario.variant)
    return out


def outcome(scenario, rows):
    """What the coach does at the scenario's V_y0 as a phrase after "the coach" (see Scenario.outcome)."""
    out = scenario.outcome(rows)
    return ("ends " if out.outcome.startswith("on its") else "") + out.summary


def table_data(scenario, preset=None):
    """The ``rollover table --json`` document: parameters, rows, outcome."""
    rows = scenario.critical_speed_table()
    clean = [{k: _json_number(v) for k, v in row.items()} for row in rows]
    return {"version": __version__, "preset": preset or scenario.coach.name,
            "source": scenario.coach.source, "parameters": _parameters(scenario), "rows": clean,
            "outcome": outcome(scenario, rows)}


def curves_data(scenario, model, durations, preset=None):
    """The ``rollover curves --json`` document for one model at the scenario's V_y0."""
    kind, component = MODELS[model]
    try:
        if kind == "obstacle":
            sol = scenario.obstacle_curve(durations=durations)
        else:
            sol = scenario.two_vehicle_curve(component, durations=durations)
    except ValueError as exc:
        raise CliError(_model_error(exc)) from None
    symbol = {"obstacle": "k_G", "two-vehicle-y": "k_Gy", "two-vehicle-z": "k_Gz"}[model]
    return {"version": __version__, "preset": preset or scenario.coach.name, "model": model,
            "quantity": symbol, "variant": scenario.variant if kind == "two_vehicle" else None,
            "vy0_km_h": float(to_kmh(scenario.lateral_speed)), "parameters": _parameters(scenario),
            "durations_s": [float(x) for x in durations],
            "k": [_json_number(x) for x in sol.value],
            "status": [int(x) for x in sol.status], "reason": [str(x) for x in sol.reason],
            "status_reasons": {str(k): v for k, v in STATUS_REASONS.items()}}


def _json_number(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if hasattr(value, "item"):
        return _json_number(value.item())
    return value


# ---- output ---------------------------------------------------------------------------------
def _print_table(doc, out):
    p = doc["parameters"]
    print(f"Critical speeds: {doc['preset']}  (source: {doc['source'] or '-'})", file=out)
    if p["inertia_source"] == "k1":
        inertia = (f"I_xx = {float(geometry.roll_inertia_from_k1(p['k1'], p['mass'], p['track'], p['cg_height'])):.0f}"
                   f" kg m² (from k1 = {p['k1']:g})")
    else:
        k1_eff = float(geometry.effective_k1(p["roll_inertia"], p["mass"], p["track"], p["cg_height"]))
        inertia = f"I_xx = {p['roll_inertia']:g} kg m² (measured; effective k1 = {k1_eff:.3f})"
    print(f"  m = {p['mass']:g} kg, T = {p['track']:g} m, H_g = {p['cg_height']:g} m, {inertia}, "
          f"H = {p['body_height']:g} m, trip height = {p['trip_height']:g} m, g = {p['g']:g} m/s²", file=out)
    header = ("speed", "eq", "km/h", "m/s", "paper km/h", "slip repr.")
    lines = [header]
    for r in doc["rows"]:
        lines.append((r["name"], r["equation"], _fmt(r["speed_km_h"], 2), _fmt(r["speed_m_s"], 3),
                      "-" if r["paper_km_h"] is None else f"{r['paper_km_h']:g}",  # as printed
                      _fmt(r["paper_reproduction"], 4, "-")))
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    for i, line in enumerate(lines):
        print("  " + "  ".join(c.ljust(w) if j < 2 else c.rjust(w) for j, (c, w) in enumerate(zip(line, widths))),
              file=out)
        if i == 0:
            print("  " + "  ".join("-" * w for w in widths), file=out)
    print(file=out)
    for r in doc["rows"]:
        print(f"  {r['key']}: {r['explanation']}", file=out)
    print(f"\nAt V_y0 = {p['vy0_km_h']:g} km/h the coach {doc['outcome']}.", file=out)


def _fmt(value, digits, none="nan"):
    if value is None:
        return none
    return f"{value:.{digits}f}"


def _print_curves(doc, out):
    variant = f", variant {doc['variant']}" if doc["variant"] else ""
    print(f"{doc['quantity']} against Δt ({doc['model']}{variant}) at V_y0 = {doc['vy0_km_h']:g} km/h: "
          f"{doc['preset']}", file=out)
    print(f"  {'Δt [s]':>10}  {doc['quantity'] + ' [-]':>12}  status", file=out)
    for dt, k, reason in zip(doc["durations_s"], doc["k"], doc["reason"]):
        print(f"  {dt:>10.6g}  {_fmt(k, 4, '-'):>12}  {reason}", file=out)


def _emit(doc, as_json, printer, out):
    """Write ``doc`` as JSON or through its human-readable ``printer``; exit status 0."""
    if as_json:
        json.dump(doc, out, indent=2, ensure_ascii=False)
        out.write("\n")
    else:
        printer(doc, out)
    return 0


def _cmd_table(args, out):
    scenario = scenario_from_args(args)
    try:
        doc = table_data(scenario, args.preset)
    except ValueError as exc:
        raise CliError(_model_error(exc)) from None
    return _emit(doc, args.json, _print_table, out)


def _cmd_curves(args, out):
    scenario = scenario_from_args(args)
    durations = args.dt if args.dt is not None else list(DEFAULT_DT)
    for dt in durations:
        if dt <= 0:
            raise CliError(f"--dt must contain durations > 0 s (got {_g(dt)})")
    doc = curves_data(scenario, args.model, durations, args.preset)
    return _emit(doc, args.json, _print_curves, out)


def _cmd_report(args, out):
    scenario = scenario_from_args(args)
    from dashboards.report import report_html  # imports Bokeh/HoloViews only now

    start = time.perf_counter()
    try:
        html = report_html(scenario, title=args.title, preset=args.preset)
    except ValueError as exc:
        raise CliError(_model_error(exc)) from None
    if args.output == "-":
        out.write(html)
        return 0
    from pathlib import Path

    path = Path(args.output)
    try:
        path.write_text(html, encoding="utf-8")
    except OSError as exc:
        raise CliError(f"-o/--output: cannot write {args.output!r}: {exc.strerror or exc}") from None
    print(f"wrote {path} ({path.stat().st_size / 1e6:.2f} MB in {time.perf_counter() - start:.2f} s)",
          file=sys.stderr)
    return 0


def _cmd_serve(args, out):
    if not 0 <= args.port <= 65535:
        raise CliError(f"--port must lie in [0, 65535] (got {args.port})")
    import panel as pn

    from dashboards import create_dashboard

    origins = list(args.allow_websocket_origin or [])
    if args.address not in ("localhost", "127.0.0.1"):
        origins.append(f"{args.address}:{args.port}")
    print(f"serving the dashboard on http://{args.address}:{args.port}/app (Ctrl-C stops)", file=sys.stderr)
    # the same app and URL as `panel serve app.py`: one fresh dashboard per browser session at /app
    pn.serve({"app": create_dashboard}, port=args.port, address=args.address, show=args.show,
             title="Coach tripped rollover", websocket_origin=origins or None, threaded=False)
    return 0


COMMANDS = {"table": _cmd_table, "curves": _cmd_curves, "report": _cmd_report, "serve": _cmd_serve}


def main(argv=None, out=None):
    """Run the command line; return the exit status (0, or 2 for a bad value)."""
    out = sys.stdout if out is None else out
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        return COMMANDS[args.command](args, out)
    except CliError as exc:
        prog = exc.prog or (f"rollover {args.command}" if "args" in locals() else "rollover")
        message = str(exc).replace("\n", " ")
        print(f"{prog}: error: {message}", file=sys.stderr)
        return 2
    except SystemExit as exc:  # --help, --version
        return exc.code if isinstance(exc.code, int) else 0
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
