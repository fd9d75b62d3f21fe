"""Input files a user names (scenes, meshes, textures, images), checked before anything opens them.

Opening a FIFO for reading blocks until a writer comes, and /dev/zero never ends: only regular files
are read. The errors raised are OSErrors, so a caller's ``except OSError`` that reports
``exc.strerror or exc`` words them too; their text is a short rule without the path.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path


class NotARegularFileError(OSError):
    """The path names a FIFO, a device or a socket."""


class FileTooLargeError(OSError):
    """The file is larger than its format's limit."""


_KINDS = ((stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISSOCK, "a socket"))


def check_regular_file(path: Path, max_bytes: int | None = None) -> os.stat_result:
    """The status of ``path`` (``os.stat``, links followed), when it names a regular file of at most
    ``max_bytes`` bytes (None: any size).

    Raises FileNotFoundError (or another OSError from ``os.stat``), IsADirectoryError,
    NotARegularFileError or FileTooLargeError.
    """
    status = path.stat()
    if stat.S_ISDIR(status.st_mode):
        raise IsADirectoryError("is a directory")
    if not stat.S_ISREG(status.st_mode):
        kind = next((name for test, name in _KINDS if test(status.st_mode)), "a special file")
        raise NotARegularFileError(f"is {kind}, not a regular file")
    if max_bytes is not None and status.st_size > max_bytes:
        raise FileTooLargeError(f"is {status.st_size:,} bytes, more than the {max_bytes:,} allowed")
    return status
