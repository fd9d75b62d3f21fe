"""``pygl_lighting.testing``: image comparison on synthetic images whose differences are known exactly,
and the one Tolerance and Report family every comparison shares.

No OpenGL here. FLIP is checked when ``flip_evaluator`` is importable, and its absence (None) when not.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os

import numpy as np
import pytest
from PIL import Image

import pygl_lighting
from pygl_lighting import image_diff, oracle_report, verdict
from pygl_lighting.errors import PglError
from pygl_lighting.testing import (
    LSB8,
    DiffReport,
    ImageError,
    ImageMismatchError,
    Report,
    Tolerance,
    compare_images,
    diff_heatmap,
    load_image,
    triptych,
    write_heatmap,
    write_triptych,
)

try:
    import flip_evaluator  # noqa: F401

    HAVE_FLIP = True
except ImportError:
    HAVE_FLIP = False

W, H = 40, 24  # not square, and W > H, so a swapped (x, y) indexes out of range or lands elsewhere


def base_rgba8(width: int = W, height: int = H, seed: int = 1) -> np.ndarray:
    """A noisy opaque RGBA8 image with codes in [10, 240] (room for +-10 LSB shifts)."""
    rng = np.random.default_rng(seed)
    image = rng.integers(10, 241, size=(height, width, 4), dtype=np.uint8)
    image[..., 3] = 255
    return image


def save_png(path, pixels: np.ndarray):
    Image.fromarray(pixels).save(path)
    return path


# --------------------------------------------------------------------------------------------
# Tolerance


def test_one_tolerance_and_one_report_family_everywhere():
    """The package, the testing API, the image diff and the oracle check share one Tolerance class
    (once, two of them differed: passing one where the other was expected raised AttributeError)."""
    assert pygl_lighting.Tolerance is Tolerance is verdict.Tolerance is image_diff.Tolerance is oracle_report.Tolerance
    assert pygl_lighting.Report is Report is verdict.Report
    assert issubclass(DiffReport, Report) and issubclass(oracle_report.OracleReport, Report)
    assert pygl_lighting.DiffReport is DiffReport


def test_default_tolerance_is_one_lsb_and_no_bad_pixel():
    tol = Tolerance()
    assert tol.threshold == 1 / 255 == LSB8
    assert tol.max_abs == 2e-5
    assert tol.allowed_bad_pixels == 0
    assert tol.reason == ""
    assert tol.is_default


def test_tolerance_fields_are_keyword_only():
    with pytest.raises(TypeError):
        Tolerance(2 / 255, 3, "why")  # type: ignore[misc]


@pytest.mark.parametrize(
    "kwargs",
    [
        pytest.param({"threshold": 2 / 255}, id="looser-threshold"),
        pytest.param({"threshold": 0.0}, id="stricter-threshold"),
        pytest.param({"allowed_bad_pixels": 3}, id="allowed-bad-pixels"),
        pytest.param({"max_abs": 1e-4}, id="looser-max-abs"),
        pytest.param({"threshold": 2 / 255, "reason": "   "}, id="blank-reason"),
    ],
)
def test_non_default_tolerance_needs_a_reason(kwargs):
    with pytest.raises(ValueError, match="reason"):
        Tolerance(**kwargs)


def test_non_default_tolerance_with_a_reason_is_kept():
    tol = Tolerance(threshold=2 / 255, allowed_bad_pixels=4, reason="llvmpipe rounds silhouettes differently")
    assert (tol.threshold, tol.allowed_bad_pixels) == (2 / 255, 4)
    assert tol.reason == "llvmpipe rounds silhouettes differently"
    assert not tol.is_default
    with pytest.raises(dataclasses.FrozenInstanceError):
        tol.threshold = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("kwargs", "error"),
    [
        ({"threshold": -0.1, "reason": "x"}, ValueError),
        ({"threshold": 3, "reason": "x"}, ValueError),
        ({"threshold": 1.0000001, "reason": "x"}, ValueError),
        ({"max_abs": -1e-5, "reason": "x"}, ValueError),
        ({"max_abs": math.inf, "reason": "x"}, ValueError),
        ({"max_abs": "0.1", "reason": "x"}, TypeError),
        ({"threshold": math.inf, "reason": "x"}, ValueError),
        ({"threshold": math.nan, "reason": "x"}, ValueError),
        ({"allowed_bad_pixels": -1, "reason": "x"}, ValueError),
        ({"allowed_bad_pixels": 1.5, "reason": "x"}, TypeError),
        ({"threshold": "0.1", "reason": "x"}, TypeError),
    ],
)
def test_tolerance_rejects_bad_values(kwargs, error):
    with pytest.raises(error):
        Tolerance(**kwargs)


# --------------------------------------------------------------------------------------------
# The metrics on known differences


def test_one_pixel_spike_is_found_and_located():
    expected = base_rgba8()
    actual = expected.copy()
    x, y = 31, 5  # x > H: swapping x and y cannot go unnoticed
    actual[y, x, 1] = expected[y, x, 1] + 7  # G up by 7 LSB
    report = compare_images(actual, expected)
    assert report.bad_pixels == 1
    assert report.bad_fraction == 1 / (W * H)
    assert report.worst_pixel == (x, y)
    assert report.worst_actual == tuple(actual[y, x] / 255.0)
    assert report.worst_expected == tuple(expected[y, x] / 255.0)
    assert report.max_abs_error == (0.0, 7 / 255, 0.0, 0.0)
    assert report.size == (W, H) and report.channels == 4
    assert not report.passed
    # One bad pixel allowed, with a reason: now it passes.
    assert compare_images(actual, expected, Tolerance(allowed_bad_pixels=1, reason="test")).passed


def test_spike_in_alpha_and_at_the_last_pixel():
    expected = base_rgba8()
    actual = expected.copy()
    actual[H - 1, W - 1, 3] = 0
    report = compare_images(actual, expected)
    assert report.worst_pixel == (W - 1, H - 1)
    assert report.max_abs_error == (0.0, 0.0, 0.0, 1.0)
    assert report.bad_pixels == 1


def test_global_one_lsb_shift_is_exactly_one_lsb():
    expected = base_rgba8()
    expected[..., 3] = 200
    actual = expected + np.uint8(1)
    report = compare_images(actual, expected)
    # Exactly 1/255 on every channel, though (v + 1)/255 - v/255 is not 1/255 in float64 for most v.
    assert report.max_abs_error == (1 / 255,) * 4
    assert report.bad_pixels == 0
    assert report.passed
    assert report.psnr_db == pytest.approx(20 * math.log10(255), abs=1e-9)  # 48.13 dB
    stricter = Tolerance(threshold=0.5 / 255, reason="test: half an LSB")
    strict_report = compare_images(actual, expected, stricter)
    assert strict_report.bad_pixels == W * H
    assert strict_report.bad_fraction == 1.0
    assert not strict_report.passed
    # Two LSB fail the default.
    assert not compare_images(expected + np.uint8(2), expected).passed


def test_global_shift_through_png_files(tmp_path):
    expected = base_rgba8()
    actual = expected.copy()
    actual[..., :3] -= 1  # alpha stays 255
    a = save_png(tmp_path / "a.png", actual)
    e = save_png(tmp_path / "e.png", expected)
    report = compare_images(a, str(e))  # Path and str both work
    assert report.max_abs_error == (1 / 255, 1 / 255, 1 / 255, 0.0)
    assert report.passed
    assert (report.actual_name, report.expected_name) == (str(a), str(e))


def test_colour_swap_that_rms_would_call_tiny():
    expected = np.zeros((128, 128, 4), np.uint8)
    expected[...] = (200, 120, 20, 255)
    actual = expected.copy()
    region = (slice(10, 14), slice(40, 44))  # rows 10..13, columns 40..43: 16 pixels
    actual[region + (0,)], actual[region + (2,)] = expected[region + (2,)], expected[region + (0,)]
    diff = actual.astype(np.float64) / 255 - expected / 255
    rms = math.sqrt(float(np.mean(diff**2)))
    assert rms < 0.016  # what an RMS-only test would see: 1.6 % of full scale, under 4 LSB
    report = compare_images(actual, expected)
    assert report.max_abs_error == (180 / 255, 0.0, 180 / 255, 0.0)
    assert report.bad_pixels == 16
    assert report.worst_pixel == (40, 10)  # the first of the region in row order
    assert report.worst_actual == (20 / 255, 120 / 255, 200 / 255, 1.0)
    assert not report.passed
    # Even a generous threshold below the swap's 180 LSB catches every swapped pixel.
    loose = Tolerance(threshold=0.5, allowed_bad_pixels=15, reason="test")
    assert compare_images(actual, expected, loose).bad_pixels == 16
    assert not compare_images(actual, expected, loose).passed


def test_nan_and_inf_are_counted_per_image_and_always_fail():
    expected = np.full((H, W, 4), 0.5, np.float32)
    actual = expected.copy()
    actual[3, 30, 2] = np.nan
    expected[20, 1, 0] = np.inf
    tol = Tolerance(allowed_bad_pixels=10, reason="test: allowance does not cover NaN")
    report = compare_images(actual, expected, tol)
    assert (report.nan_actual, report.inf_actual) == (1, 0)
    assert (report.nan_expected, report.inf_expected) == (0, 1)
    assert report.bad_pixels == 2
    assert report.max_abs_error == (math.inf, 0.0, math.inf, 0.0)
    assert report.worst_pixel == (30, 3)  # the first non-finite pixel in row order
    assert math.isnan(report.worst_actual[2])
    assert report.psnr_db == math.inf  # over the values finite in both, which are equal
    assert not report.passed  # NaN/Inf fail even within allowed_bad_pixels


def test_nan_in_one_image_only():
    expected = np.full((4, 5, 3), 0.25)
    actual = expected.copy()
    actual[2, 4, 1] = np.nan
    report = compare_images(actual, expected)
    assert (report.nan_actual, report.nan_expected, report.inf_actual, report.inf_expected) == (1, 0, 0, 0)
    assert report.bad_pixels == 1 and report.worst_pixel == (4, 2)
    assert not report.passed


def test_identical_images():
    image = base_rgba8()
    report = compare_images(image, image.copy())
    assert report.psnr_db == math.inf
    assert report.max_abs_error == (0.0,) * 4
    assert report.bad_pixels == 0 and report.bad_fraction == 0.0
    assert report.passed
    if HAVE_FLIP:
        assert report.flip_mean == pytest.approx(0.0, abs=1e-6)
    else:
        assert report.flip_mean is None
    assert compare_images(image, image, flip=False).flip_mean is None


@pytest.mark.skipif(not HAVE_FLIP, reason="flip-evaluator is not installed")
def test_flip_grows_with_the_difference():
    expected = base_rgba8()
    small = expected.copy()
    small[5, 5, :3] = 0
    large = expected.copy()
    large[:, : W // 2, :3] = 255 - large[:, : W // 2, :3]
    flip_small = compare_images(small, expected).flip_mean
    flip_large = compare_images(large, expected).flip_mean
    assert flip_small is not None and flip_large is not None
    assert 0 < flip_small < flip_large <= 1


def test_psnr_of_a_known_error():
    expected = np.zeros((10, 10, 1))
    actual = expected + 0.1  # MSE 0.01: 20 dB
    assert compare_images(actual, expected).psnr_db == pytest.approx(20.0)


def test_greyscale_and_rgb_arrays():
    grey = np.zeros((3, 7), np.uint8)
    other = grey.copy()
    other[1, 6] = 255
    report = compare_images(other, grey)
    assert report.channels == 1 and report.size == (7, 3)
    assert report.worst_pixel == (6, 1) and report.max_abs_error == (1.0,)
    assert "L 1.000e+00" in report.format()


# --------------------------------------------------------------------------------------------
# Errors


def test_size_mismatch_names_both_sizes():
    with pytest.raises(ImageMismatchError) as info:
        compare_images(np.zeros((24, 32, 4)), np.zeros((24, 16, 4)))
    assert isinstance(info.value, PglError)
    message = str(info.value)
    assert "32x24" in message and "16x24" in message
    assert "actual" in message and "expected" in message


def test_channel_mismatch_is_named(tmp_path):
    rgb = save_png(tmp_path / "rgb.png", base_rgba8()[..., :3])
    rgba = save_png(tmp_path / "rgba.png", base_rgba8())
    with pytest.raises(ImageMismatchError, match=r"rgb\.png is 40x24 with 3 channel.*rgba\.png is 40x24 with 4"):
        compare_images(rgb, rgba)


def test_missing_file_names_the_path(tmp_path):
    missing = tmp_path / "nope.png"
    with pytest.raises(PglError, match=r"nope\.png: image file not found"):
        compare_images(missing, np.zeros((2, 2, 4)))


@pytest.mark.parametrize("name", ["garbage.png", "garbage.npy"])
def test_unreadable_file_names_the_path(tmp_path, name):
    (tmp_path / name).write_bytes(b"this is not an image\n")
    with pytest.raises(ImageError, match=f"{name}: cannot read the image"):
        load_image(tmp_path / name)


def test_not_an_image_array():
    with pytest.raises(ImageError, match=r"\(2, 2, 5\)"):
        compare_images(np.zeros((2, 2, 5)), np.zeros((2, 2, 5)))
    with pytest.raises(ImageError, match="int32"):
        compare_images(np.zeros((2, 2, 3), np.int32), np.zeros((2, 2, 3), np.int32))


# --------------------------------------------------------------------------------------------
# Loading


def test_png_is_converted_to_float_in_0_1(tmp_path):
    pixels = base_rgba8()
    loaded = load_image(save_png(tmp_path / "a.png", pixels))
    assert loaded.dtype == np.float64 and loaded.shape == (H, W, 4)
    assert np.array_equal(loaded, pixels / 255.0)
    assert load_image(save_png(tmp_path / "b.png", pixels[..., :3])).shape == (H, W, 3)


def test_npy_file_is_used_as_is(tmp_path):
    image = np.linspace(0, 1.5, H * W * 4, dtype=np.float32).reshape(H, W, 4)
    np.save(tmp_path / "a.npy", image)
    assert np.array_equal(load_image(tmp_path / "a.npy"), image.astype(np.float64))
    report = compare_images(tmp_path / "a.npy", image)
    assert report.max_abs_error == (0.0,) * 4 and report.passed


# --------------------------------------------------------------------------------------------
# Heatmap and triptych


def test_heatmap_sign_colours_and_scale():
    expected = np.full((4, 6, 4), 100, np.uint8)
    actual = expected.copy()
    actual[1, 2, 0] += 1  # +1 LSB on R: positive, exactly the threshold
    actual[2, 4, 1] -= 2  # -2 LSB on G: negative, twice the threshold
    actual[3, 5, 2] += 40  # far over: saturates
    actual[0, 0, 3] -= 1  # alpha counts too
    heat = diff_heatmap(actual, expected)
    assert heat.shape == (4, 6, 3) and heat.dtype == np.uint8
    assert tuple(heat[1, 2]) == (128, 0, 0)  # red, half bright at the threshold
    assert tuple(heat[2, 4]) == (0, 0, 255)  # blue, full at twice the threshold
    assert tuple(heat[3, 5]) == (255, 0, 0)
    assert tuple(heat[0, 0]) == (0, 0, 128)
    assert tuple(heat[0, 1]) == (0, 0, 0)  # equal: black
    assert heat[1:, :2].max() == 0
    # Reversing the arguments reverses the colours.
    swapped = diff_heatmap(expected, actual)
    assert tuple(swapped[1, 2]) == (0, 0, 128) and tuple(swapped[2, 4]) == (255, 0, 0)


def test_heatmap_scale_follows_the_threshold_and_marks_nan():
    expected = np.zeros((2, 3, 3))
    actual = expected.copy()
    actual[0, 0, 0] = 0.05
    actual[0, 1, 2] = -0.1
    actual[1, 2, 1] = np.nan
    tol = Tolerance(threshold=0.1, reason="test")
    heat = diff_heatmap(actual, expected, tol)
    assert tuple(heat[0, 0]) == (64, 0, 0)  # 0.05 / 0.2 of full brightness
    assert tuple(heat[0, 1]) == (0, 0, 128)  # exactly the threshold: half
    assert tuple(heat[1, 2]) == (0, 255, 0)  # NaN: green
    assert tuple(diff_heatmap(actual, expected, full_scale=0.1)[0, 0]) == (128, 0, 0)


def test_write_heatmap_png(tmp_path):
    expected = base_rgba8()
    actual = expected.copy()
    actual[7, 33, 0] = 255
    actual[8, 2, 2] = 0
    out = write_heatmap(tmp_path / "heat.png", actual, expected)
    with Image.open(out) as image:
        assert image.mode == "RGB" and image.size == (W, H)
        pixels = np.asarray(image).astype(int)
    red, blue = pixels[7, 33], pixels[8, 2]
    assert red[0] > 200 and red[0] > red[2] + 100  # positive: red-ish
    assert blue[2] > 200 and blue[2] > blue[0] + 100  # negative: blue-ish
    assert pixels.sum() == red.sum() + blue.sum()  # nothing else lit


CAPTION = 14  # the caption strip above each triptych panel


def test_triptych_is_actual_expected_heatmap(tmp_path):
    expected = base_rgba8()
    actual = expected.copy()
    actual[4, 9, 0] = 0
    strip = triptych(actual, expected)
    assert strip.shape == (CAPTION + H, 3 * W, 4) and strip.dtype == np.uint8
    panels = strip[CAPTION:]
    assert np.array_equal(panels[:, :W], actual)
    assert np.array_equal(panels[:, W : 2 * W], expected)
    assert np.array_equal(panels[:, 2 * W :, :3], diff_heatmap(actual, expected))
    assert (panels[:, 2 * W :, 3] == 255).all()
    out = write_triptych(tmp_path / "t.png", save_png(tmp_path / "a.png", actual), expected)
    with Image.open(out) as image:
        assert image.size == (3 * W, CAPTION + H) and image.mode == "RGBA"


def test_triptych_panels_are_captioned_actual_expected_diff():
    image = base_rgba8(width=64)
    captions = triptych(image, image)[:CAPTION]
    assert (captions[..., 3] == 255).all()
    words = []
    for i in range(3):
        caption = captions[:, 64 * i : 64 * (i + 1), :3].astype(int)
        ink = caption.min(axis=-1) < 128  # black text on white
        assert 20 < ink.sum() < 0.5 * ink.size, i
        assert not ink[:, -8:].any(), i  # each word fits in its 64-pixel panel
        words.append(caption)
    # "actual", "expected" and "diff": three different words (and wider ones in more columns).
    widths = [np.flatnonzero((word.min(axis=-1) < 128).any(axis=0)).max() for word in words]
    assert widths[2] < widths[0] < widths[1], widths


def test_triptych_of_greyscale_floats_with_nan():
    expected = np.full((5, 8), 0.5)
    actual = expected.copy()
    actual[2, 3] = np.nan
    strip = triptych(actual, expected)[CAPTION:]
    assert strip.shape == (5, 24, 4)
    assert tuple(strip[0, 0]) == (128, 128, 128, 255)
    assert tuple(strip[2, 3]) == (0, 0, 0, 255)
    assert tuple(strip[2, 16 + 3]) == (0, 255, 0, 255)


# --------------------------------------------------------------------------------------------
# Report output


def test_report_to_json_is_strict_json():
    expected = np.full((H, W, 4), 0.5)
    actual = expected.copy()
    actual[1, 2, 3] = np.nan
    report = compare_images(actual, expected, Tolerance(allowed_bad_pixels=2, reason="json test"))

    def reject(constant: str) -> None:
        raise AssertionError(f"non-standard JSON constant {constant}")

    data = json.loads(report.to_json(), parse_constant=reject)
    assert data["passed"] is False
    assert data["bad_pixels"] == 1
    assert data["worst_pixel"] == [2, 1]
    assert data["max_abs_error"] == [0.0, 0.0, 0.0, "inf"]
    assert data["worst_actual"][3] == "nan"
    assert data["psnr_db"] == "inf"
    assert data["nan_actual"] == 1 and data["nan_expected"] == 0
    assert data["tolerance"] == {"threshold": 1 / 255, "max_abs": 2e-5, "allowed_bad_pixels": 2, "reason": "json test"}
    assert set(data) == {f.name for f in dataclasses.fields(DiffReport)} | {"passed"}


def test_report_format_is_aligned_and_ends_in_the_verdict():
    expected = base_rgba8()
    actual = expected.copy()
    actual[5, 31, 1] += 9
    text = compare_images(actual, expected).format()
    lines = text.splitlines()
    assert lines[-1] == "FAIL"
    for line in lines[:-1]:
        assert line[23] == " " and line[24] != " ", line  # values start in column 24, as in `check`
    assert "pixels > 3.922e-03      1 of 960 (0.1042%), 0 allowed" in lines
    assert any(line.startswith("worst pixel             x=31 y=5 ") for line in lines)
    assert any(line.startswith("PSNR ") for line in lines)
    assert compare_images(expected, expected).format().splitlines()[-1] == "PASS"
    assert "PSNR                    inf dB" in compare_images(expected, expected).format()


def test_image_paths_accept_pathlike(tmp_path):
    path = save_png(tmp_path / "x.png", base_rgba8())
    assert compare_images(os.fspath(path), path).passed
