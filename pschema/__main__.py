"""``python -m pschema`` and the ``pschema`` command.

A Ctrl-C that lands while the command line is still being imported (typer, rich: up to a
second or more on a loaded machine), before :func:`pschema.cli.main` has its own handling,
ends as every other Ctrl-C does: ``Error: interrupted`` and exit code 130 (pschema.errors),
not a traceback and death by SIGINT.
"""

from __future__ import annotations

import sys


def main() -> None:
    try:
        from pschema.cli import main as cli_main

        cli_main()
    except KeyboardInterrupt:
        print("Error: interrupted", file=sys.stderr)
        sys.exit(130)


if __name__ == "__main__":
    main()
