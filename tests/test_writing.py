"""Nothing a user had is lost: every file the package writes goes through pygl_lighting.writing
(temporary file, flush, rename). Faults are injected: a writer that fails midway, a file-size limit
(a full disk), a kill mid-write, two processes writing the same path, a second output that cannot be
written."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from pygl_lighting.cli import main
from pygl_lighting.writing import WriteError, write_all_atomically, write_atomically

REPO = Path(__file__).resolve().parent.parent
OLD = b"the user's old file\n"


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), *filter(None, [env.get("PYTHONPATH")])])
    return env


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_a_writer_that_fails_midway_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "out.png"
    target.write_bytes(OLD)

    def half_then_fail(path: Path) -> None:
        path.write_bytes(b"\x89PNG half")
        raise RuntimeError("the writer broke")

    with pytest.raises(RuntimeError, match="the writer broke"):
        write_atomically(target, half_then_fail)
    assert target.read_bytes() == OLD and _leftovers(tmp_path) == []


def test_all_or_none_when_the_second_file_fails(tmp_path):
    first, second = tmp_path / "a.png", tmp_path / "b.npy"
    first.write_bytes(OLD)
    second.write_bytes(OLD)

    def fail(path: Path) -> None:
        raise OSError(28, "No space left on device")

    with pytest.raises(WriteError) as error:
        write_all_atomically([(first, lambda p: p.write_bytes(b"new")), (second, fail)])
    assert error.value.path == second and "No space left" in str(error.value)
    assert first.read_bytes() == OLD and second.read_bytes() == OLD and _leftovers(tmp_path) == []


def test_a_new_file_gets_the_usual_permissions_and_a_replaced_one_keeps_its_own(tmp_path):
    fresh, kept = tmp_path / "fresh.txt", tmp_path / "kept.txt"
    kept.write_bytes(OLD)
    kept.chmod(0o640)
    write_atomically(fresh, lambda p: p.write_bytes(b"x"))
    write_atomically(kept, lambda p: p.write_bytes(b"y"))
    umask = os.umask(0)
    os.umask(umask)
    assert fresh.stat().st_mode & 0o777 == 0o666 & ~umask
    assert kept.stat().st_mode & 0o777 == 0o640


def test_a_full_disk_leaves_the_old_png(tmp_path):
    """A file-size limit (what a full disk looks like to a writer: EFBIG/ENOSPC) while render writes
    its PNG: one error line, exit 2, the old PNG untouched, no temporary left."""
    target = tmp_path / "out.png"
    target.write_bytes(OLD)
    script = textwrap.dedent("""
        import resource, sys
        from pygl_lighting.cli import main
        resource.setrlimit(resource.RLIMIT_FSIZE, (2000, 2000))
        sys.exit(main(["render", "-o", sys.argv[1], "--size", "256x256"]))
        """)
    result = subprocess.run([sys.executable, "-c", script, str(target)], capture_output=True, text=True,
                            env=_env(), timeout=120)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"pygl-lighting: error: -o: {target}: cannot write"), lines
    assert "Traceback" not in result.stderr
    assert target.read_bytes() == OLD and _leftovers(tmp_path) == []


def test_a_kill_mid_write_leaves_the_old_file(tmp_path):
    target = tmp_path / "out.npy"
    target.write_bytes(OLD)
    script = textwrap.dedent("""
        import sys, time
        from pathlib import Path
        from pygl_lighting.writing import write_atomically
        def slow(path):
            with open(path, "wb") as f:
                f.write(b"half a file")
                f.flush()
                print("writing", flush=True)
                time.sleep(60)
        write_atomically(Path(sys.argv[1]), slow)
        """)
    process = subprocess.Popen([sys.executable, "-c", script, str(target)], stdout=subprocess.PIPE, env=_env())
    assert process.stdout is not None and process.stdout.readline() == b"writing\n"
    process.send_signal(signal.SIGKILL)
    process.wait(timeout=30)
    assert target.read_bytes() == OLD
    leftovers = _leftovers(tmp_path)
    assert len(leftovers) == 1 and leftovers[0].startswith(".out.")  # hidden, beside it; never the target


def test_concurrent_writers_leave_one_complete_file(tmp_path):
    """Two processes write different arrays to the same path, 20 times each, at once: the file is
    always exactly one of the two."""
    target = tmp_path / "shared.npy"
    script = textwrap.dedent("""
        import sys
        from pathlib import Path
        import numpy as np
        from pygl_lighting.writing import write_atomically
        value = float(sys.argv[2])
        image = np.full((300, 400, 4), value, np.float32)
        for _ in range(20):
            write_atomically(Path(sys.argv[1]), lambda path: np.save(path, image))
        """)
    writers = [subprocess.Popen([sys.executable, "-c", script, str(target), value], env=_env()) for value in ("1", "2")]
    seen = set()
    deadline = time.monotonic() + 120
    while any(w.poll() is None for w in writers) and time.monotonic() < deadline:
        if target.exists():
            image = np.load(target)
            assert image.shape == (300, 400, 4) and len(np.unique(image)) == 1
            seen.add(float(image[0, 0, 0]))
    assert [w.wait(timeout=60) for w in writers] == [0, 0]
    image = np.load(target)
    assert len(np.unique(image)) == 1 and float(image[0, 0, 0]) in (1.0, 2.0) and seen <= {1.0, 2.0}
    assert _leftovers(tmp_path) == []


def test_render_with_an_unwritable_float_output_replaces_nothing(tmp_path, capsys):
    png = tmp_path / "out.png"
    png.write_bytes(OLD)
    (tmp_path / "blocker").write_text("a file where a folder should be")
    assert main(["render", "-o", str(png), "--float", str(tmp_path / "blocker" / "out.npy"), "--size", "32x24"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pygl-lighting: error: --float: ") and err.count("\n") == 1
    assert png.read_bytes() == OLD
