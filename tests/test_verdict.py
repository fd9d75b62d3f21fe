"""One Tolerance for the oracle check too: ``compare_to_oracle`` on synthetic images whose errors
are known exactly, and the report family's shared output. No OpenGL here."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pygl_lighting import OracleReport, Report, Tolerance, compare_to_oracle
from pygl_lighting.oracle_report import MAX_UNDETERMINED_SHARE
from pygl_lighting.verdict import LSB8, to_rgba8

H, W = 6, 8
BACKGROUND = (0.0, 0.0, 0.0, 1.0)


def scene_images() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(reference float64, coverage ids, float32 render equal to the reference): every pixel but
    the first row covered, values on exact 8-bit codes so the RGBA8 render rounds without doubt."""
    ids = np.zeros((H, W, 2), np.int32)
    ids[1:, :, 0] = 1
    codes = np.arange(H * W * 4).reshape(H, W, 4) % 200 + 20
    reference = codes / 255.0
    reference[0] = BACKGROUND
    return reference, ids, reference.astype(np.float32)


def test_the_float_render_is_held_to_max_abs():
    reference, ids, render = scene_images()
    render[2, 3, 0] += 3e-5
    assert not compare_to_oracle(render, reference, ids, BACKGROUND).passed
    looser = Tolerance(max_abs=4e-5, reason="test: a float32 error of 3e-5")
    report = compare_to_oracle(render, reference, ids, BACKGROUND, tolerance=looser)
    assert report.passed and report.pixels_over_tolerance == 0


def test_the_rgba8_render_is_held_to_the_threshold():
    reference, ids, render = scene_images()
    rgba8 = to_rgba8(reference)
    rgba8[4, 5, 1] += 2  # 2 LSB off the oracle's rounded value
    default = compare_to_oracle(render, reference, ids, BACKGROUND, rgba8)
    assert (default.rgba8_max_lsb, default.rgba8_pixels_beyond_allowance, default.passed) == (2, 1, False)
    two_lsb = Tolerance(threshold=2 * LSB8, reason="test: 2 LSB")
    assert compare_to_oracle(render, reference, ids, BACKGROUND, rgba8, tolerance=two_lsb).passed
    rgba8[4, 5, 1] -= 1  # 1 LSB: within the default threshold, exactly as in the image diff
    assert compare_to_oracle(render, reference, ids, BACKGROUND, rgba8).passed


def test_the_allowance_adds_whole_lsbs_to_the_threshold():
    reference, ids, render = scene_images()
    rgba8 = to_rgba8(reference)
    rgba8[4, 5, 1] += 3
    allowance = np.zeros((H, W))
    allowance[4, 5] = 1.5 * LSB8  # rounded up: 2 LSB more
    assert compare_to_oracle(render, reference, ids, BACKGROUND, rgba8, allowance).passed
    allowance[4, 5] = 0.5 * LSB8
    assert not compare_to_oracle(render, reference, ids, BACKGROUND, rgba8, allowance).passed


def test_allowed_bad_pixels_counts_on_each_render():
    reference, ids, render = scene_images()
    render[2, 3, 0] += 1e-3
    rgba8 = to_rgba8(reference)
    rgba8[4, 5, 1] += 5
    one = Tolerance(allowed_bad_pixels=1, reason="test: one bad pixel per render")
    report = compare_to_oracle(render, reference, ids, BACKGROUND, rgba8, tolerance=one)
    assert report.passed and report.pixels_beyond_allowance == 1 and report.rgba8_pixels_beyond_allowance == 1
    render[2, 4, 0] += 1e-3
    assert not compare_to_oracle(render, reference, ids, BACKGROUND, rgba8, tolerance=one).passed


def test_a_check_that_leaves_too_many_pixels_uncompared_fails_and_says_so():
    """Covered pixels left undetermined are not verified: past MAX_UNDETERMINED_SHARE of them a
    check fails, whatever the others show (40 pixels covered: 2 left out is 5 %, 3 is 7.5 %)."""
    reference, ids, render = scene_images()
    assert MAX_UNDETERMINED_SHARE == 0.05 and (ids[..., 0] > 0).sum() == 40
    undetermined = np.zeros((H, W), bool)
    undetermined[1, :2] = True
    report = compare_to_oracle(render, reference, ids, BACKGROUND, undetermined=undetermined)
    assert report.passed and report.undetermined_share == 0.05
    undetermined[1, 2] = True
    report = compare_to_oracle(render, reference, ids, BACKGROUND, undetermined=undetermined)
    assert not report.passed and report.undetermined_share == 0.075
    assert "7.5% of the covered pixels are undetermined, more than the 5%" in report.format()


def test_nan_fails_whatever_the_allowed_bad_pixels():
    reference, ids, render = scene_images()
    render[2, 3, 0] = np.nan
    many = Tolerance(allowed_bad_pixels=10, reason="test: NaN is never allowed")
    assert not compare_to_oracle(render, reference, ids, BACKGROUND, tolerance=many).passed


def test_oracle_report_shares_the_report_output():
    reference, ids, render = scene_images()
    render[2, 3, 0] = np.inf
    tolerance = Tolerance(allowed_bad_pixels=2, reason="test: json")
    report = compare_to_oracle(render, reference, ids, BACKGROUND, tolerance=tolerance)
    assert isinstance(report, OracleReport) and isinstance(report, Report)
    data = json.loads(report.to_json(), parse_constant=lambda name: pytest.fail(f"non-standard JSON {name}"))
    assert data["passed"] is False and data["max_abs_error"] == "inf" and data["inf_count"] == 1
    assert data["tolerance"] == {"threshold": LSB8, "max_abs": 2e-5, "allowed_bad_pixels": 2, "reason": "test: json"}
    lines = report.format().splitlines()
    assert lines[-1] == "FAIL"
    assert "tolerance reason        test: json" in lines
    assert "allowed bad pixels      2 per render" in lines
    for line in lines[:-1]:
        assert line[23] == " " and line[24] != " ", line  # values from column 24, as in the image diff


def test_report_is_abstract():
    with pytest.raises(TypeError):
        Report(tolerance=Tolerance())  # type: ignore[abstract]
