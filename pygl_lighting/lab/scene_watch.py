"""Noticing that a scene file changed on disk: its modification time, size or inode moved."""

from __future__ import annotations

import os
from pathlib import Path


class FileWatch:
    """``changed()`` is True once after each change of the file at ``path`` (a file that appears,
    disappears or is replaced by a rename counts as changed)."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._stamp = self._read()

    def changed(self) -> bool:
        stamp = self._read()
        if stamp == self._stamp:
            return False
        self._stamp = stamp
        return True

    def accept(self) -> None:
        """Take the file as it is now as seen (after the lab wrote it itself)."""
        self._stamp = self._read()

    def _read(self) -> tuple[int, int, int] | None:
        try:
            info = os.stat(self.path)
        except OSError:
            return None
        return (info.st_mtime_ns, info.st_size, info.st_ino)
