"""The ``pschema`` command line: one typer sub-app per command module."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable

import typer

from pschema import __version__
from pschema.errors import SIGINT_SEEN, PschemaError


def _flags_without_type() -> None:
    """typer 0.29 labels every flag ``<bool>`` in ``--help`` (``--version <bool>``) as if it
    took a value; a flag takes none, so its help shows none."""
    from typer import core

    option = getattr(core, "TyperOption", None)
    shown = getattr(option, "display_type_rich", None)
    if option is None or shown is None or getattr(shown, "_pschema", False):
        return

    def display_type_rich(self, ctx):  # type: ignore[no-untyped-def]
        if getattr(self, "is_flag", False) and self.metavar is None:
            return None
        return shown(self, ctx)

    display_type_rich._pschema = True  # type: ignore[attr-defined]
    option.display_type_rich = display_type_rich


_flags_without_type()

app = typer.Typer(
    name="pschema",
    help=(
        "Developmental-robotics experiment runner (PSchema, Sheldon's thesis).\n\n"
        "Exit codes: 0 ok, 1 runtime failure, 2 invalid input, 3 partial result, "
        "130 interrupted."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"pschema {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """pschema: run, compare and replay developmental curricula."""


_REGISTERED = False


def _register() -> None:
    """Attach the command modules (imported lazily so ``--help`` stays fast), once."""
    from importlib import import_module

    global _REGISTERED
    if _REGISTERED:
        return
    _REGISTERED = True
    for mod in ("validate", "run", "replay", "compare", "inspect", "init", "listing",
                "caregiver", "scene", "generations", "dataset"):
        try:
            m = import_module(f"pschema.cli.{mod}")
        except ModuleNotFoundError as exc:  # a command module not written yet
            if exc.name != f"pschema.cli.{mod}":
                raise
            continue
        m.register(app)


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the app, turning PschemaError into ``Error: ...`` and its exit code."""
    SIGINT_SEEN.clear()  # a new command (in-process callers run several)
    restore = _watch_sigint()
    try:
        _register()
        argv = optional_values(sys.argv[1:] if argv is None else list(argv))
        rv = app(args=argv, standalone_mode=False, prog_name="pschema")
        # non-standalone typer returns the exit code of typer.Exit (130 for Ctrl-C)
        if isinstance(rv, int) and not isinstance(rv, bool) and rv:
            if rv == 130:
                print("Error: interrupted", file=sys.stderr)
            sys.exit(rv)
    except PschemaError as exc:
        if os.environ.get("PSCHEMA_FULL_ERROR") == "1":
            raise
        print(f"Error: {exc}", file=sys.stderr)
        sys.exit(exc.exit_code)
    except KeyboardInterrupt:
        print("Error: interrupted", file=sys.stderr)
        sys.exit(130)
    except SystemExit:
        raise
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except typer.Abort:
        print("Error: interrupted", file=sys.stderr)
        sys.exit(130)
    except Exception as exc:  # click usage errors arrive here in non-standalone mode
        if _is_click_exception(exc):
            if type(exc).__name__ == "NoArgsIsHelpError" or not hasattr(exc, "format_message"):
                exc.show()  # type: ignore[attr-defined]
                sys.exit(2)
            # one line, like every other error (click's usage block is what --help is for)
            ctx = getattr(exc, "ctx", None)
            where = f" (see {ctx.command_path} --help)" if ctx is not None else ""
            message = " ".join(exc.format_message().replace("Value error, ", "").split())
            print(f"Error: {message}{where}", file=sys.stderr)
            sys.exit(getattr(exc, "exit_code", 2))
        if _SIGINT_SEEN:  # Ctrl-C inside a C extension (an import, OpenGL) arrives disguised
            print("Error: interrupted", file=sys.stderr)
            sys.exit(130)
        raise
    finally:
        # an in-process caller (a test, a notebook) gets its SIGINT handling back, and no
        # record of this command's Ctrl-Cs for a run it starts later to take as its own
        restore()
        SIGINT_SEEN.clear()


_SIGINT_SEEN = SIGINT_SEEN

#: Options whose value may be left out (click has no optional option values that cannot eat
#: the next argument): option -> the value it means alone.
OPTIONAL_VALUES = {"--realtime": "1"}


def optional_values(argv: list[str]) -> list[str]:
    """``--realtime`` alone means ``--realtime 1``: given without a number after it (at the
    end, before another option or before the curriculum), its value is put in."""
    out: list[str] = []
    for i, arg in enumerate(argv):
        if arg == "--":
            out += argv[i:]
            break
        if arg in OPTIONAL_VALUES:
            nxt = argv[i + 1] if i + 1 < len(argv) else None
            if nxt is None or not _is_number(nxt):
                out.append(f"{arg}={OPTIONAL_VALUES[arg]}")
                continue
        out.append(arg)
    return out


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _watch_sigint() -> Callable[[], None]:
    """Behave as Python does on Ctrl-C (KeyboardInterrupt), remembering that it happened;
    returns what puts the handler found back."""
    import signal

    def handle(signum: int, frame: object) -> None:
        _SIGINT_SEEN.append(signum)
        raise KeyboardInterrupt

    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        return lambda: None  # someone else's handling (or not the main thread's to change)
    try:
        signal.signal(signal.SIGINT, handle)
    except ValueError:  # not the main thread
        return lambda: None

    def restore() -> None:
        if signal.getsignal(signal.SIGINT) is handle:
            signal.signal(signal.SIGINT, signal.default_int_handler)

    return restore


def _is_click_exception(exc: BaseException) -> bool:
    """typer may vendor click (``typer._click``) or use the real one."""
    for modname in ("click.exceptions", "typer._click.exceptions"):
        try:
            mod = __import__(modname, fromlist=["ClickException"])
        except ImportError:
            continue
        if isinstance(exc, mod.ClickException):
            return True
    return False
