"""MCAP run logs: recording (:class:`Recorder`) and reading back (:func:`read_log`).

See docs/LOG_FORMAT.md. Importing this package imports ``mcap``; the CLI imports it lazily.
"""

from pschema.log.memory import memory_at
from pschema.log.reader import LogData, read_log
from pschema.log.topics import FIXED_EPOCH, SceneBody
from pschema.log.writer import Recorder

__all__ = ["FIXED_EPOCH", "LogData", "Recorder", "SceneBody", "memory_at", "read_log"]
