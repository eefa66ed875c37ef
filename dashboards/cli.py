"""The ``rollover`` console script: the model commands of :mod:`rollover.cli` plus ``report`` and ``serve``.

::

    rollover table [--json] [parameter options]          (rollover.cli)
    rollover curves --model ... [--json]                 (rollover.cli)
    rollover screen VEHICLES.csv -o RESULTS.csv [--html FILE]    (rollover.cli; --html needs this package)
    rollover uncertainty | compare | engine-check ...    (rollover.cli)
    rollover report -o report.html [--title TEXT] [parameter options]
    rollover serve [--port N] [--show]

The model commands live in :mod:`rollover.cli` (``python -m rollover`` runs them without the UI
package); this module extends its command table with the two commands that need Panel/Bokeh. Adding
a command is one entry of :data:`COMMANDS` here (UI) or of :data:`rollover.cli.COMMANDS` (model).
Panel and Bokeh are imported only when ``report`` or ``serve`` runs.
"""
from __future__ import annotations

import dataclasses
import os
import stat
import sys
import time

from rollover import cli as model_cli
from rollover.cli import CliError, Command, model_error, scenario_from_args

from .serve_options import add_serve_options, serve_arguments

__all__ = ["main", "build_parser", "COMMANDS", "serve_app"]


def _report_options(parser):
    parser.add_argument("-o", "--output", metavar="PATH", default="rollover-report.html",
                        help="output file ('-' for stdout); default rollover-report.html")
    parser.add_argument("--title", metavar="TEXT", default=None, help="report title (default from the preset)")
    parser.add_argument("--uncertainty", action="store_true",
                        help="add the uncertainty and sensitivity section (default spreads; a few seconds more)")
    parser.add_argument("--engine", action="store_true",
                        help="add the MuJoCo check of CVS and V2 (the [engine] extra; ~5-10 s more)")
    parser.add_argument("--compare", nargs="+", metavar="VEHICLE", default=None,
                        help="add a Compare section of 2-4 vehicles (preset names or vehicle files)")


def _missing_folder(path):
    """Why the folder of output ``path`` cannot take a file ("No such file or directory", "Not a directory"),
    or "" where it is a folder."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        mode = os.stat(folder).st_mode
    except OSError as exc:
        return f"{exc.strerror} ({folder!r})"
    return "" if stat.S_ISDIR(mode) else f"Not a directory ({folder!r})"


def _cmd_report(args, out):
    scenario = scenario_from_args(args)
    compare = None
    if args.compare is not None:
        if not 2 <= len(args.compare) <= 4:
            raise CliError(f"--compare takes 2-4 vehicles (got {len(args.compare)})")
        compare = [model_cli.coach_from_name_or_file(v) for v in args.compare]
    engine = None
    if args.engine:
        from rollover.cli.engine_check import engine_data

        engine = engine_data(scenario.coach)  # CliError naming the [engine] extra when MuJoCo is missing
    if args.output != "-":  # before any work: a device, FIFO or input file is never replaced
        from rollover._io import check_output

        try:
            check_output(args.output, inputs=(getattr(args, "vehicle", None), *(args.compare or ())),
                         what="-o/--output")
        except OSError as exc:  # a device or FIFO there, or a file where a folder should be
            raise CliError(f"-o/--output: cannot write {args.output!r}: {exc.strerror}") from None
        except ValueError as exc:
            raise CliError(str(exc)) from None
        folder = _missing_folder(args.output)  # before the report is built (seconds), not after
        if folder:
            raise CliError(f"-o/--output: cannot write {args.output!r}: {folder}")
    from .report import report_html, write_report  # imports Bokeh only now

    start = time.perf_counter()
    kw = dict(title=args.title, preset=model_cli.vehicle_label(args, scenario), uncertainty=args.uncertainty,
              engine=engine, compare=compare)
    try:
        if args.output == "-":
            out.write(report_html(scenario, **kw))
            return 0
        path = write_report(scenario, args.output, **kw)  # a temporary file, renamed: never half-written
    except ValueError as exc:
        raise CliError(model_error(exc)) from None
    except BrokenPipeError:
        raise  # stdout's reader closed the pipe: exit 141 like every command (rollover.cli.main)
    except OSError as exc:
        raise CliError(f"-o/--output: cannot write {args.output!r}: {exc.strerror or exc}") from None
    print(f"wrote {path} ({path.stat().st_size / 1e6:.2f} MB in {time.perf_counter() - start:.2f} s)",
          file=sys.stderr)
    return 0


def serve_app(*, port, address, show, allowed_hosts, num_procs=1, use_xheaders=False):
    """Serve the dashboard at ``/app`` (blocking): the same app and URL as ``panel serve app.py``, with
    the local-host check of :func:`dashboards.serving.serve_dashboard`."""
    from .serving import serve_dashboard

    serve_dashboard(port=port, address=address, allowed_hosts=allowed_hosts, show=show, num_procs=num_procs,
                    use_xheaders=use_xheaders)


def _cmd_serve(args, out):
    try:
        kw = serve_arguments(args)
    except (TypeError, ValueError) as exc:
        raise CliError(str(exc)) from None
    print(f"serving the dashboard on http://{args.address}:{args.port}/app (Ctrl-C stops)", file=sys.stderr)
    serve_app(**kw)
    return 0


def _cmd_screen(args, out):
    """``rollover screen`` with ``--html`` rendered by :func:`dashboards.fleet_report.write_fleet_report`."""
    def write_html(summary):
        from .fleet_report import write_fleet_report  # Bokeh only when --html is given

        return write_fleet_report(summary)

    return model_cli.run_screen_command(args, out, html_writer=write_html)


#: Every command of the ``rollover`` script: the model commands (``screen`` with its HTML report
#: writer), then the UI ones.
COMMANDS = {
    **model_cli.COMMANDS,
    "screen": dataclasses.replace(model_cli.COMMANDS["screen"], run=_cmd_screen),
    "report": Command(
        help="write a standalone, offline HTML report",
        description="Write one self-contained HTML file (JavaScript and CSS inline, no network) with the "
                    "inputs, the critical-speed table, every figure family as interactive Bokeh plots, the "
                    "paper check and a run record.",
        add_arguments=_report_options, run=_cmd_report),
    "serve": Command(
        help="start the Panel dashboard (the same as 'panel serve app.py')",
        description="Serve the interactive dashboard with Panel/Bokeh on localhost.",
        add_arguments=add_serve_options, run=_cmd_serve, parameters=False),
}


def build_parser():
    """The parser of the ``rollover`` script (every command of :data:`COMMANDS`)."""
    return model_cli.build_parser(COMMANDS)


def main(argv=None, out=None):
    """Run the ``rollover`` script; return the exit status.

    0 success; 1 ``screen`` only, some rows bad; 2 a bad option, value, vehicle file or missing
    optional package (one line on stderr); 130 Ctrl-C; 141 stdout's reader closed the pipe
    (quietly). See :func:`rollover.cli.main`.
    """
    return model_cli.main(argv, out, commands=COMMANDS)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
