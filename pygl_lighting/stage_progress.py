"""A long command's stages as a progress bar on stderr: nothing for a short run.

``StageProgress(stages, note)`` is called with each stage's name as it begins; once the run has
taken ``SHOW_AFTER`` seconds, a tqdm bar appears on stderr (the stage, how many are done, the time
so far and ``note``), refreshed every second so that a long stage still shows its time. Without
tqdm installed there is no bar.
"""

from __future__ import annotations

import sys
import threading
import time
from types import TracebackType
from typing import Any

SHOW_AFTER = 2.0  # seconds: a check that takes less prints no bar
_REFRESH = 1.0  # seconds between redraws during a stage


class StageProgress:
    """A context manager; call it with each stage's name as that stage begins."""

    def __init__(self, stages: tuple[str, ...], note: str) -> None:
        self._stages, self._note = stages, note
        self._done = -1
        self._stage = ""
        self._bar: Any = None
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._start = time.time()  # tqdm's clock, so that its elapsed time counts from here
        self._thread = threading.Thread(target=self._tick, name="stage-progress", daemon=True)

    def __enter__(self) -> StageProgress:
        self._thread.start()
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        self._stop.set()
        self._thread.join()
        with self._lock:
            if self._bar is not None:
                self._bar.close()

    def __call__(self, stage: str) -> None:
        with self._lock:
            self._done += 1
            self._stage = stage
            self._draw()

    def _tick(self) -> None:
        while not self._stop.wait(_REFRESH):
            with self._lock:
                self._draw()

    def _draw(self) -> None:
        """Show the bar once SHOW_AFTER seconds have passed (the caller holds the lock)."""
        if self._bar is None:
            if time.time() - self._start < SHOW_AFTER:
                return
            try:
                from tqdm import tqdm
            except ImportError:  # no bar without tqdm
                self._stop.set()
                return
            self._bar = tqdm(total=len(self._stages), initial=max(self._done, 0), desc=self._stage,
                             postfix=self._note, file=sys.stderr, leave=False, delay=float("inf"),  # drawn below
                             bar_format="{desc}: {n}/{total} stages [{elapsed}]{postfix}")
            self._bar.start_t = self._start
        self._bar.n = max(self._done, 0)
        self._bar.set_description_str(self._stage, refresh=False)
        self._bar.refresh()
