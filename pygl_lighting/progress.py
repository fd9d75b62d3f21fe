"""How far a long job has come, on stderr: nothing for its first DELAY seconds, then a line at most
every INTERVAL seconds. Only the command line turns it on (``start``), and only for a terminal, or
where PYGL_LIGHTING_PROGRESS=1 asks for it (a log, a test): a library caller's stderr stays its own.
"""

from __future__ import annotations

import os
import sys
import time

DELAY = 3.0  # a job this short says nothing
INTERVAL = 2.0
PROGRESS_ENV = "PYGL_LIGHTING_PROGRESS"

_state: dict[str, float] = {}  # "start" and "last" (time.monotonic) while turned on


def start() -> None:
    """Begin timing a job (the command line calls it); report only where stderr is a terminal or
    PYGL_LIGHTING_PROGRESS is 1."""
    _state.clear()
    if os.environ.get(PROGRESS_ENV) == "1" or (os.environ.get(PROGRESS_ENV) != "0" and sys.stderr.isatty()):
        _state["start"] = _state["last"] = time.monotonic()


def stop() -> None:
    """Stop reporting."""
    _state.clear()


def report(stage: str, done: int, total: int, unit: str) -> None:
    """Say that ``stage`` has done ``done`` of ``total`` ``unit``, once the job has run DELAY seconds
    and the last line is INTERVAL seconds old. Cheap when it says nothing: call it every step."""
    if not _state:
        return
    now = time.monotonic()
    if now - _state["start"] < DELAY or now - _state["last"] < INTERVAL:
        return
    _state["last"] = now
    print(f"pygl-lighting: {stage}: {done:,} of {total:,} {unit} ({now - _state['start']:.0f} s)",
          file=sys.stderr, flush=True)
