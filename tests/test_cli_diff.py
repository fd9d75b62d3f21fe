"""``pygl-lighting diff A B``: exit 0 within tolerance, 1 over it, 2 on bad input, via
``python -m pygl_lighting`` (cwd = a temporary folder) and ``main(argv)`` in process. No OpenGL.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pygl_lighting.cli import main

REPO = Path(__file__).resolve().parents[1]
PREFIX = "pygl-lighting: error: "
IN_RANGE = "must be in [0, 1] (the images' scale; N/255 for N steps at 8 bits)"
W, H = 32, 20


def run_cli(*args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), *filter(None, [env.get("PYTHONPATH")])])
    return subprocess.run([sys.executable, "-m", "pygl_lighting", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


def one_error_line(result: subprocess.CompletedProcess, *fragments: str) -> str:
    assert result.returncode == 2, result.stdout + result.stderr
    assert "Traceback" not in result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(PREFIX), lines[0]
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


@pytest.fixture
def images(tmp_path: Path) -> dict[str, np.ndarray]:
    """base.png; spike.png (one pixel +40 LSB on R at x=25, y=3); shift.png (+1 LSB everywhere);
    small.png (16x20); garbage.png (not an image)."""
    rng = np.random.default_rng(7)
    base = rng.integers(20, 200, size=(H, W, 4), dtype=np.uint8)
    base[..., 3] = 255
    spike = base.copy()
    spike[3, 25, 0] += 40
    shift = base.copy()
    shift[..., :3] += 1
    arrays = {"base": base, "spike": spike, "shift": shift, "small": base[:, :16]}
    for name, array in arrays.items():
        Image.fromarray(array).save(tmp_path / f"{name}.png")
    (tmp_path / "garbage.png").write_bytes(b"not a png\n")
    return arrays


def report_lines(result: subprocess.CompletedProcess) -> list[str]:
    assert "Traceback" not in result.stderr
    return result.stdout.splitlines()


def test_identical_images_pass(tmp_path, images):
    result = run_cli("diff", "base.png", "base.png", cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stderr == ""
    lines = report_lines(result)
    assert lines[-1] == "PASS"
    assert lines[0].split() == ["actual", "base.png"] and lines[1].split() == ["expected", "base.png"]
    assert "max abs error           R 0.000e+00  G 0.000e+00  B 0.000e+00  A 0.000e+00" in lines
    assert "PSNR                    inf dB" in lines
    for line in lines[:-1]:
        assert line[23] == " " and line[24] != " ", line  # aligned like the `check` report


def test_spike_fails_and_is_located(tmp_path, images):
    result = run_cli("diff", "spike.png", "base.png", cwd=tmp_path)
    assert result.returncode == 1, result.stdout + result.stderr
    lines = report_lines(result)
    assert lines[-1] == "FAIL"
    assert f"pixels > 3.922e-03      1 of {W * H} ({100 / (W * H):.4f}%), 0 allowed" in lines
    assert any(line.startswith("worst pixel             x=25 y=3 ") for line in lines), lines
    assert any(line.startswith("max abs error           R 1.569e-01  G 0.000e+00") for line in lines), lines


@pytest.mark.parametrize(
    ("options", "reason"),
    [
        (["--allowed-bad-pixels", "1"], "--allowed-bad-pixels 1"),
        (["--threshold", "40/255"], "--threshold 0.156863"),
        (["--threshold", "0.2"], "--threshold 0.2"),
    ],
)
def test_tolerance_options_let_the_spike_pass(tmp_path, images, options, reason):
    result = run_cli("diff", "spike.png", "base.png", *options, cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = report_lines(result)
    assert lines[-1] == "PASS"
    assert f"tolerance reason        given on the command line: {reason}" in lines


def test_one_lsb_shift_passes_the_default_and_fails_a_smaller_threshold(tmp_path, images):
    default = run_cli("diff", "shift.png", "base.png", cwd=tmp_path)
    assert default.returncode == 0, default.stdout + default.stderr
    assert "max abs error           R 3.922e-03  G 3.922e-03  B 3.922e-03  A 0.000e+00" in report_lines(default)
    strict = run_cli("diff", "shift.png", "base.png", "--threshold", "0.003", cwd=tmp_path)
    assert strict.returncode == 1, strict.stdout + strict.stderr
    assert f"pixels > 3.000e-03      {W * H} of {W * H} (100.0000%), 0 allowed" in report_lines(strict)


def test_heatmap_output(tmp_path, images):
    result = run_cli("diff", "spike.png", "base.png", "-o", "out/diff.png", cwd=tmp_path)
    assert result.returncode == 1, result.stdout + result.stderr  # written even when over tolerance
    assert report_lines(result)[0] == f"wrote {Path('out/diff.png')}"
    with Image.open(tmp_path / "out" / "diff.png") as image:
        assert image.size == (W, H)
        heat = np.asarray(image.convert("RGB")).astype(int)
    assert tuple(heat[3, 25]) == (255, 0, 0)  # +40 LSB: red, saturated
    heat[3, 25] = 0
    assert heat.max() == 0
    again = run_cli("diff", "base.png", "spike.png", "-o", "out/diff.png", cwd=tmp_path)
    assert again.returncode == 1
    assert report_lines(again)[0] == f"wrote {Path('out/diff.png')} (replaced the existing file)"
    with Image.open(tmp_path / "out" / "diff.png") as image:
        assert tuple(np.asarray(image.convert("RGB"))[3, 25]) == (0, 0, 255)  # now negative: blue


def test_npy_inputs(tmp_path, images):
    np.save(tmp_path / "base.npy", images["base"] / 255.0)
    result = run_cli("diff", "base.npy", "base.png", cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr


def test_missing_file(tmp_path, images):
    result = run_cli("diff", "base.png", "nope.png", "-o", "d.png", cwd=tmp_path)
    line = one_error_line(result, "nope.png")
    assert line == f"{PREFIX}nope.png: image file not found"
    assert result.stdout == ""
    assert not (tmp_path / "d.png").exists()


def test_unreadable_file(tmp_path, images):
    one_error_line(run_cli("diff", "garbage.png", "base.png", cwd=tmp_path), "garbage.png", "cannot read the image")


def test_size_mismatch_names_both_sizes(tmp_path, images):
    result = run_cli("diff", "base.png", "small.png", "-o", "d.png", cwd=tmp_path)
    line = one_error_line(result, "base.png", "small.png")
    assert line == (f"{PREFIX}image sizes differ: base.png is {W}x{H} with 4 channel(s), "
                    f"small.png is 16x{H} with 4 channel(s)")
    assert result.stdout == ""
    assert not (tmp_path / "d.png").exists()


def test_bad_output_suffix_is_checked_before_reading(tmp_path, images):
    result = run_cli("diff", "nope.png", "base.png", "-o", "diff.jpg", cwd=tmp_path)
    line = one_error_line(result)
    assert line == f"{PREFIX}-o: diff.jpg: the file name must end in .png"
    assert not (tmp_path / "diff.jpg").exists()


def test_output_that_is_a_directory(tmp_path, images, capsys):
    (tmp_path / "dir.png").mkdir()
    assert main(["diff", str(tmp_path / "base.png"), str(tmp_path / "base.png"), "-o", str(tmp_path / "dir.png")]) == 2
    err = capsys.readouterr().err
    assert err == f"{PREFIX}-o: {tmp_path / 'dir.png'}: is a directory\n"


def test_threshold_one_is_the_top_of_its_range(tmp_path, images):
    result = run_cli("diff", "spike.png", "base.png", "--threshold", "1", cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr


def test_a_threshold_out_of_range_is_refused_before_any_comparison(tmp_path, images):
    noise = np.random.default_rng(3).integers(0, 256, size=(H, W, 4), dtype=np.uint8)
    Image.fromarray(noise).save(tmp_path / "noise.png")
    result = run_cli("diff", "noise.png", "base.png", "--threshold", "3", cwd=tmp_path)
    assert result.returncode == 2, result.stdout + result.stderr
    assert result.stdout == "" and "Traceback" not in result.stderr
    assert result.stderr.splitlines() == [f"pygl-lighting: error: argument --threshold: {IN_RANGE}, not '3' "
                                          "(usage: pygl-lighting diff [-h] [-o DIFF.png] [--threshold T] "
                                          "[--allowed-bad-pixels N] A B)"]


@pytest.mark.parametrize(
    ("option", "value", "message"),
    [
        ("--threshold", "abc", "expected a number such as 0.004 or 2/255, not 'abc'"),
        ("--threshold", "1/0", "expected a number such as 0.004 or 2/255, not '1/0'"),
        ("--threshold", "-0.5", f"{IN_RANGE}, not '-0.5'"),
        ("--threshold", "nan", f"{IN_RANGE}, not 'nan'"),
        ("--threshold", "3", f"{IN_RANGE}, not '3'"),  # once passed two unrelated images at PSNR 7.8 dB
        ("--threshold", "256/255", f"{IN_RANGE}, not '256/255'"),
        ("--allowed-bad-pixels", "1.5", "expected a whole number, not '1.5'"),
        ("--allowed-bad-pixels", "-1", "must be >= 0, not '-1'"),
    ],
)
def test_bad_option_values_are_argparse_errors(tmp_path, images, capsys, option, value, message):
    with pytest.raises(SystemExit) as info:
        main(["diff", str(tmp_path / "base.png"), str(tmp_path / "base.png"), f"{option}={value}"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {option}: {message}" in err
    assert "Traceback" not in err


def test_in_process_exit_codes(tmp_path, images, capsys):
    base, spike = str(tmp_path / "base.png"), str(tmp_path / "spike.png")
    assert main(["diff", base, base]) == 0
    assert main(["diff", spike, base]) == 1
    assert main(["diff", spike, base, "--allowed-bad-pixels", "1"]) == 0
    assert main(["diff", base, str(tmp_path / "small.png")]) == 2
    out = capsys.readouterr().out.splitlines()
    assert [line for line in out if line in ("PASS", "FAIL")] == ["PASS", "FAIL", "PASS"]
