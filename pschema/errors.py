"""The PschemaError tree and the exit codes it maps to.

Exit codes (documented in the README): 0 ok, 1 runtime failure, 2 usage error or invalid
input (curriculum, memory file, log), 3 partial result (a sweep with a failed job, a truncated
log), 130 interrupted by Ctrl-C.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

EXIT_OK = 0
EXIT_RUNTIME = 1
EXIT_USAGE = 2
EXIT_PARTIAL = 3
EXIT_INTERRUPTED = 130

#: SIGINTs the command line saw (``pschema.cli``): one that lands while a C extension imports or
#: builds a scene can be swallowed there, so a run starting afterwards checks this record
SIGINT_SEEN: list[int] = []


class PschemaError(Exception):
    """Base of every error pschema raises on purpose; carries its exit code."""

    exit_code = EXIT_RUNTIME


class UsageError(PschemaError):
    """Bad input a user can fix: a file, a name, an option."""

    exit_code = EXIT_USAGE


class ObservationError(UsageError):
    """An observation or world state that cannot be built as asked."""


class SchemaError(UsageError):
    """A schema that is inconsistent (e.g. an unbound variable in a post-condition)."""


class MemoryFileError(UsageError):
    """A schema-memory JSON file that is unreadable, malformed or from a newer version."""


class CurriculumError(UsageError):
    """An invalid curriculum; the message starts with ``file:line:col``."""


class UnknownNameError(UsageError):
    """A name that is not one of the known ones; suggests the closest."""

    def __init__(self, kind: str, name: str, known: Iterable[str]) -> None:
        known = sorted(known)
        self.kind, self.name, self.known = kind, name, known
        super().__init__(f"unknown {kind} {name!r}{suggest(name, known)}")


class EmbodimentError(PschemaError):
    """The robot or scene refused a request (unknown action, impossible placement)."""


class RenderingUnavailableError(PschemaError):
    """Headless OpenGL is missing; rendered perception cannot run."""


class LogError(UsageError):
    """A file that is not a readable pschema MCAP log."""


class TruncatedLogError(PschemaError):
    """A log that ends mid-chunk; what could be read was read."""

    exit_code = EXIT_PARTIAL


def suggest(name: str, known: Iterable[str]) -> str:
    """Return ``"; did you mean 'x'?"`` for the closest known name, or a list of choices."""
    known = list(known)
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.5)
    if close:
        return f"; did you mean {close[0]!r}?"
    if known and len(known) <= 12:
        return "; expected one of: " + ", ".join(known)
    return ""
