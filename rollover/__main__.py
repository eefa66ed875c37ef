"""``python -m rollover``: the same as the ``rollover`` command (see :mod:`rollover.cli`)."""
from .cli import main

if __name__ == "__main__":
    raise SystemExit(main())
