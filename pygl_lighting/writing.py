"""Files the package writes (images, arrays, goldens, reports, scenes), written so that nothing a
user had is lost: each goes to a temporary file in the same folder, is flushed to disk, and is
renamed over the target only when complete. A failure (a full disk, a file-size limit, an error in
the writer) leaves the old file untouched and removes the temporary one; two processes writing the
same path leave one complete file from one of them (a rename is atomic on POSIX). A process killed
mid-write leaves the target untouched and, at worst, a hidden ``.NAME.*`` temporary file beside it.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

Save = Callable[[Path], object]  # writes the whole file at the path it is given


class WriteError(OSError):
    """Writing ``path`` failed (the file system's error is the cause); the target is untouched."""

    def __init__(self, path: Path, cause: OSError) -> None:
        super().__init__(cause.errno, cause.strerror or str(cause))
        self.path = path


def write_atomically(path: Path, save: Save) -> None:
    """``save(temporary)`` then rename the temporary file to ``path`` (see the module docstring)."""
    write_all_atomically([(path, save)])


def write_all_atomically(files: Sequence[tuple[Path, Save]]) -> None:
    """Write every file to its temporary first and rename them only when all are complete, so a
    failure in any leaves every target as it was. The folders must exist. An OSError (a full disk,
    a file-size limit, a folder that cannot be written) becomes a WriteError naming the file; what
    else a writer raises passes through."""
    temporaries: list[Path] = []
    try:
        for path, save in files:
            try:
                temporary = _temporary(path)
                temporaries.append(temporary)
                save(temporary)
                _flush(temporary)
            except OSError as exc:
                raise WriteError(path, exc) from exc
        for (path, _), temporary in zip(files, temporaries):
            try:
                os.replace(temporary, path)
            except OSError as exc:
                raise WriteError(path, exc) from exc
    except BaseException:
        for temporary in temporaries:
            with contextlib.suppress(FileNotFoundError):
                temporary.unlink()
        raise
    for folder in {path.parent for path, _ in files}:
        _flush_folder(folder)


def _temporary(path: Path) -> Path:
    """A new empty file beside ``path``, hidden, with the same suffix (writers pick the format by it)
    and the permissions the target has, or a new file would get (mkstemp makes it private)."""
    handle, name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=path.parent)
    try:
        os.fchmod(handle, _mode(path))
    finally:
        os.close(handle)
    return Path(name)


def _mode(path: Path) -> int:
    try:
        return path.stat().st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def _flush(path: Path) -> None:
    with open(path, "rb+") as file:
        os.fsync(file.fileno())


def _flush_folder(folder: Path) -> None:
    """Make the renames durable (the folder's entry), where the platform allows it."""
    with contextlib.suppress(OSError):
        handle = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(handle)
        finally:
            os.close(handle)
