"""Noticing that a scene file changed on disk: its modification time, size or inode moved."""

from __future__ import annotations

import os
from pathlib import Path


class FileWatch:
    """``changed()`` is True once after each change of the file at ``path`` (a file that appears,
    disappears or is replaced by a rename counts as changed)."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._stamp = file_stamp(path)

    def changed(self) -> bool:
        stamp = file_stamp(self.path)
        if stamp == self._stamp:
            return False
        self._stamp = stamp
        return True

    def accept(self) -> None:
        """Take the file as it is now as seen (after the lab wrote it itself)."""
        self._stamp = file_stamp(self.path)


def file_stamp(path: Path) -> tuple[int, int, int] | None:
    """The file's modification time, size and inode (None where there is no file): what moves when it changes."""
    try:
        info = os.stat(path)
    except OSError:
        return None
    return (info.st_mtime_ns, info.st_size, info.st_ino)
