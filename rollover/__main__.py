"""``python -m rollover``: the same as the ``rollover`` command (see :mod:`rollover.cli`)."""
from .cli import main

raise SystemExit(main())
