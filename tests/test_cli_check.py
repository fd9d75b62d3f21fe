"""What CI users read of ``check`` and ``render``: ``check --json``, the progress bar, float TIFFs."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest
from PIL import Image

import pygl_lighting.stage_progress as stage_progress
from pygl_lighting.cli import CHECK_BYTES_PER_PIXEL, CHECK_FORMAT, main
from pygl_lighting.stage_progress import StageProgress

TOP_KEYS = {"format", "scene", "renderer", "backend", "size", "memory_estimate_bytes", "budget_choice",
            "compared_with", "culling", "seconds", "report", "passed"}


def text_value(text: str, label: str) -> str:
    """The value of the text report's line ``label``."""
    return next(line[len(label):].strip() for line in text.splitlines() if line.startswith(label))


def test_check_json_gives_the_text_reports_figures_under_stable_keys(capsys):
    assert main(["check", "--size", "64x40"]) == 0
    text = capsys.readouterr().out
    assert main(["check", "--size", "64x40", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)  # nothing but the JSON on stdout
    assert set(data) == TOP_KEYS and data["format"] == CHECK_FORMAT
    assert data["passed"] is True and data["report"]["passed"] is True and data["compared_with"] == "oracle"
    assert data["size"] == [64, 40] and data["memory_estimate_bytes"] == 64 * 40 * CHECK_BYTES_PER_PIXEL
    report = data["report"]
    assert str(report["covered_pixels"]) == text_value(text, "covered pixels")
    assert f"x={report['worst_pixel'][0]} y={report['worst_pixel'][1]}" in text_value(text, "worst pixel")
    assert f"skipped {data['culling']['skipped_lights']} of {data['culling']['lit_pairs']}" in text_value(
        text, "culling")
    assert text_value(text, "renderer").startswith(data["renderer"])


def test_check_json_fails_with_exit_1_and_says_so(monkeypatch, capsys):
    import pygl_lighting.verify as verify

    exact = verify.reference_image
    monkeypatch.setattr(verify, "reference_image", lambda scene, ids: exact(scene, ids) + 0.01)
    assert main(["check", "--size", "48x32", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["passed"] is False and data["report"]["pixels_beyond_allowance"] > 0


def test_check_json_with_a_budget_holds_the_choice_and_the_budgets_figures(capsys):
    assert main(["check", "--size", "48x32", "--budget", "1lsb", "--json"]) in (0, 1)
    data = json.loads(capsys.readouterr().out)
    assert data["compared_with"] == "ideal" and data["budget_choice"][0].startswith("budget     1lsb")
    assert set(data["report"]) == {"budget", "float32", "rgba8", "passed"}


def test_the_progress_bar_shows_only_after_a_while(monkeypatch, capsys):
    with StageProgress(("render", "oracle"), "about 1 MB of memory") as progress:
        progress("render")
        progress("oracle")
    assert capsys.readouterr().err == ""  # a short run: no bar
    monkeypatch.setattr(stage_progress, "SHOW_AFTER", 0.0)
    monkeypatch.setattr(stage_progress, "_REFRESH", 0.05)
    with StageProgress(("render", "oracle"), "about 1 MB of memory") as progress:
        progress("render")
        progress("oracle")
        time.sleep(0.2)
    err = capsys.readouterr().err
    assert "oracle: 1/2 stages" in err and "about 1 MB of memory" in err


def test_check_prints_its_memory_estimate(capsys):
    assert main(["check", "--size", "64x40"]) == 0
    assert text_value(capsys.readouterr().out, "memory") == "about 1 MB for the images (320 bytes a pixel)"


@pytest.mark.parametrize("suffix", [".tif", ".tiff"])
def test_render_float_as_a_32_bit_float_tiff(tmp_path, capsys, suffix):
    tiff, npy = tmp_path / f"x{suffix}", tmp_path / "x.npy"
    assert main(["render", "-o", str(tmp_path / "x.png"), "--float", str(npy), "--float", str(tiff),
                 "--size", "40x24"]) == 0
    assert capsys.readouterr().out.splitlines()[1:] == [f"wrote {npy}", f"wrote {tiff}"]
    expected = np.load(npy)
    with Image.open(tiff) as image:
        assert image.format == "TIFF" and image.n_frames == 4
        channels = []
        for page in range(4):
            image.seek(page)
            assert image.mode == "F" and image.size == (40, 24)
            channels.append(np.asarray(image))
    assert np.array_equal(np.stack(channels, axis=-1), expected)
