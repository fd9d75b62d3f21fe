"""Texture loading and level-0 sampling: exact texel values, the spec's formulas, and agreement with
the OpenGL driver's own sampler."""

from __future__ import annotations

import ctypes
import re

import moderngl
import numpy as np
import pytest
from PIL import Image

from pygl_lighting import textures
from pygl_lighting.errors import TextureError
from pygl_lighting.gl.context import gl_function
from pygl_lighting.textures import load_texture, sample

# A 2 x 3 image, top row first as in the file, with distinct values in every channel.
PIXELS = np.array([[[10, 20, 30, 40], [50, 60, 70, 80], [90, 100, 110, 120]],
                   [[130, 140, 150, 160], [170, 180, 190, 200], [210, 220, 230, 255]]], np.uint8)


def about(path, message: str) -> str:
    """A pattern for an error message about ``path``: the path, then ``message`` (a regex)."""
    return "^" + re.escape(f"{path}: ") + message


def save(image: Image.Image, path, **options):
    image.save(path, **options)
    return path


# ---- loading -----------------------------------------------------------------------------------


def _channels(mode: str) -> tuple[np.ndarray, np.ndarray]:
    """PIXELS as an 8-bit ``mode`` image stores them, and the RGBA texels that should give."""
    r, g, b, a = np.moveaxis(PIXELS / 255, -1, 0)
    one = np.ones_like(r)
    stored = {"L": PIXELS[..., 0], "LA": PIXELS[..., [0, 3]], "RGB": PIXELS[..., :3], "RGBA": PIXELS}[mode]
    rgba = {"L": (r, r, r, one), "LA": (r, r, r, a), "RGB": (r, g, b, one), "RGBA": (r, g, b, a)}[mode]
    return stored, np.stack(rgba, -1)


@pytest.mark.parametrize("mode", ["L", "LA", "RGB", "RGBA"])
def test_modes_give_exact_rgba_bottom_row_first(tmp_path, mode):
    stored, expected = _channels(mode)
    image = Image.fromarray(stored)
    assert image.mode == mode
    texels = load_texture(save(image, tmp_path / "t.png"))
    assert texels.shape == (2, 3, 4) and texels.dtype == np.float32
    # c / 255 as the float32 texture holds it, the file's last row first
    np.testing.assert_array_equal(texels, expected[::-1].astype(np.float32))
    np.testing.assert_array_equal(texels[0, 0], expected[1, 0].astype(np.float32))


def test_palette_image_keeps_its_colours_and_transparency(tmp_path):
    image = Image.new("P", (3, 2))
    image.putpalette([255, 0, 0, 0, 255, 0, 0, 0, 255, 51, 102, 153])
    image.putdata([0, 1, 2, 3, 3, 0])
    texels = load_texture(save(image, tmp_path / "p.png", transparency=1))
    np.testing.assert_array_equal(texels[1], [[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 1]])  # the top row
    np.testing.assert_array_equal(texels[0], np.float32([[0.2, 0.4, 0.6, 1], [0.2, 0.4, 0.6, 1], [1, 0, 0, 1]]))


@pytest.mark.parametrize(("mode", "colour", "rgb"), [("RGB", (200, 120, 40), (200, 120, 40)), ("L", 90, (90, 90, 90))])
def test_jpeg_loads(tmp_path, mode, colour, rgb):
    path = save(Image.new(mode, (16, 8), colour), tmp_path / "t.jpg", quality=95)
    assert Image.open(path).mode == mode
    texels = load_texture(path)
    assert texels.shape == (8, 16, 4) and (texels[..., 3] == 1).all()
    np.testing.assert_allclose(texels[..., :3], np.broadcast_to(np.array(rgb) / 255, (8, 16, 3)), atol=2 / 255)


def test_a_changed_file_is_read_again(tmp_path):
    path = save(Image.fromarray(PIXELS), tmp_path / "t.png")
    first = load_texture(path)
    assert load_texture(path) is first and not first.flags.writeable
    save(Image.fromarray(PIXELS[:1]), path)
    assert load_texture(path).shape == (1, 3, 4)


def test_missing_file(tmp_path):
    with pytest.raises(TextureError, match=about(tmp_path / "no.png", "texture file not found$")):
        load_texture(tmp_path / "no.png")


def test_directory(tmp_path):
    with pytest.raises(TextureError, match=about(tmp_path, "is a directory, not an image$")):
        load_texture(tmp_path)


def test_garbage_and_truncated_files(tmp_path):
    garbage = tmp_path / "garbage.png"
    garbage.write_bytes(b"not an image at all")
    with pytest.raises(TextureError, match=about(garbage, r"cannot read the image \(UnidentifiedImageError: ")):
        load_texture(garbage)
    noise = np.random.default_rng(0).integers(0, 256, (40, 50, 3), np.uint8)  # does not compress away
    data = save(Image.fromarray(noise), tmp_path / "whole.png").read_bytes()
    truncated = tmp_path / "truncated.png"
    truncated.write_bytes(data[: len(data) // 2])
    with pytest.raises(TextureError, match=about(truncated, r"cannot read the image \(OSError: image file is trunc")):
        load_texture(truncated)


@pytest.mark.parametrize(("mode", "suffix"), [("I;16", ".png"), ("F", ".tif"), ("I", ".tif"), ("1", ".png"),
                                              ("CMYK", ".jpg")])
def test_unsupported_modes(tmp_path, mode, suffix):
    path = save(Image.new(mode, (3, 2)), tmp_path / f"t{suffix}")
    message = rf"image mode '{re.escape(mode)}' is not supported: use an 8-bit L, LA, RGB, RGBA or palette image$"
    with pytest.raises(TextureError, match=about(path, message)):
        load_texture(path)


def test_too_large(tmp_path, monkeypatch):
    monkeypatch.setattr(textures, "MAX_TEXTURE_SIZE", 2)
    path = save(Image.fromarray(PIXELS), tmp_path / "t.png")
    with pytest.raises(TextureError, match=about(path, "the image is 3x2; a texture must have 1 to 2 texels a side$")):
        load_texture(path)


# ---- sampling on the CPU -----------------------------------------------------------------------

WRAPS = ["repeat", "clamp", "mirror", "border"]
FILTERS = ["nearest", "bilinear"]
TEXELS = np.random.default_rng(7).random((3, 5, 4))  # H = 3, W = 5: not powers of two
H, W = TEXELS.shape[:2]


def dyadic(values) -> np.ndarray:
    """Coordinates on a 1/1024 grid: u W, u + 1 and the like are exact, so the properties hold exactly."""
    return np.round(np.asarray(values, np.float64) * 1024) / 1024


@pytest.mark.parametrize("filter", FILTERS)
@pytest.mark.parametrize("wrap", WRAPS)
def test_texel_centres_give_the_texels(filter, wrap):
    j, i = np.meshgrid(np.arange(H), np.arange(W), indexing="ij")
    uv = np.stack([(i.ravel() + 0.5) / W, (j.ravel() + 0.5) / H])
    np.testing.assert_array_equal(sample(TEXELS, uv, filter, (wrap, wrap)), TEXELS.reshape(-1, 4).T)


def test_bilinear_halfway_between_texels_is_their_mean():
    uv = np.array([[2.0 / W], [1.5 / H]])  # between columns 1 and 2 of row 1
    np.testing.assert_allclose(sample(TEXELS, uv, "bilinear", ("clamp", "clamp"))[:, 0],
                               (TEXELS[1, 1] + TEXELS[1, 2]) / 2, rtol=0, atol=1e-15)


@pytest.mark.parametrize("filter", FILTERS)
def test_repeat_is_periodic(filter):
    uv = dyadic(np.random.default_rng(1).uniform(-2, 2, (2, 200)))
    base = sample(TEXELS, uv, filter, ("repeat", "repeat"))
    for offset in ([1.0], [0.0]), ([0.0], [1.0]), ([-3.0], [2.0]):
        np.testing.assert_array_equal(sample(TEXELS, uv + np.array(offset), filter, ("repeat", "repeat")), base)


@pytest.mark.parametrize("filter", FILTERS)
def test_mirror_is_symmetric_about_both_edges(filter):
    uv = dyadic(np.random.default_rng(2).uniform(-2, 2, (2, 200)))
    base = sample(TEXELS, uv, filter, ("mirror", "mirror"))
    for mirrored in (-uv, 2.0 - uv, uv + 2.0, np.stack([-uv[0], uv[1]])):
        # the same weights, but summed in another order: equal to the last bit or two
        np.testing.assert_allclose(sample(TEXELS, mirrored, filter, ("mirror", "mirror")), base, rtol=0, atol=1e-15)


@pytest.mark.parametrize("filter", FILTERS)
def test_clamp_beyond_the_edges_gives_the_edge_texels(filter):
    u = np.concatenate([np.linspace(-3.0, 0.5 / W, 20), np.linspace(1.0 - 0.5 / W, 4.0, 20)])
    rows = np.repeat(np.arange(H), len(u))
    uv = np.stack([np.tile(u, H), (rows + 0.5) / H])
    edge = np.where(np.tile(u, H) < 0.5, 0, W - 1)
    np.testing.assert_allclose(sample(TEXELS, uv, filter, ("clamp", "clamp")), TEXELS[rows, edge].T, rtol=0,
                               atol=1e-15)


@pytest.mark.parametrize("filter", FILTERS)
def test_border_is_the_border_colour_a_texel_beyond_the_edge(filter):
    """Nearest: every sample outside the image is the border colour; bilinear: half a texel outside
    the edge, the edge texel and the border are blended half and half."""
    border = (0.25, 0.5, 0.75, 0.125)
    outside = np.array([[-0.5, 1.5, 0.3, 0.3, -2.0], [0.5, 0.5, -0.2, 1.7, 3.0]])
    np.testing.assert_array_equal(sample(TEXELS, outside, filter, ("border", "border"), border_color=border).T,
                                  [border] * 5)
    edge = np.array([[0.0], [1.5 / H]])  # on the left edge of row 1
    expected = (TEXELS[1, 0] + np.array(border)) / 2 if filter == "bilinear" else TEXELS[1, 0]
    np.testing.assert_allclose(sample(TEXELS, edge, filter, ("border", "repeat"), border_color=border)[:, 0],
                               expected, rtol=0, atol=1e-15)


def test_shift_moves_the_sample_position_in_texels():
    uv = np.array([[0.5 / W, 0.5 / W], [0.5 / H, 0.5 / H]])
    shifted = sample(TEXELS, uv, "nearest", ("clamp", "clamp"), shift=np.array([0.0, 1.0]))
    np.testing.assert_array_equal(shifted.T, [TEXELS[0, 0], TEXELS[1, 1]])


def test_non_finite_coordinates_are_refused():
    with pytest.raises(ValueError, match=r"^2 of 3 texture sample positions are not finite \(NaN or infinity\)$"):
        sample(TEXELS, np.array([[0.5, np.nan, 0.5], [0.5, 0.5, np.inf]]), "bilinear", ("repeat", "repeat"))


# ---- against the OpenGL driver -----------------------------------------------------------------

_GL_TEXTURE_2D, _GL_TEXTURE_WRAP_S, _GL_TEXTURE_WRAP_T, _GL_TEXTURE_BORDER_COLOR = 0x0DE1, 0x2802, 0x2803, 0x1004
_GL_WRAPS = {"mirror": 0x8370, "border": 0x812D}  # moderngl 5.13 sets only GL_REPEAT and GL_CLAMP_TO_EDGE
BORDER = (0.25, 0.5, 0.75, 0.125)
_GPU_SIZE = 64  # pixels a side of the render
_UV_RANGE = (-1.3, 2.2)  # beyond [0, 1] on both sides, so every wrap mode shows
_GPU_TOLERANCE = 2e-6


def _render_texture_lookups(ctx: moderngl.Context, texture: moderngl.Texture, corners: np.ndarray) -> np.ndarray:
    """textureLod(texture, uv, 0) over a full-screen quad whose uv runs from ``corners[0]`` at the
    bottom-left to ``corners[1]`` at the top-right: (size, size, 4) float32, bottom row first."""
    program = ctx.program(
        vertex_shader="""#version 330
            in vec2 a_position; in vec2 a_uv; out vec2 v_uv;
            void main() { gl_Position = vec4(a_position, 0.0, 1.0); v_uv = a_uv; }""",
        fragment_shader="""#version 330
            uniform sampler2D u_texture; in vec2 v_uv; out vec4 o_color;
            void main() { o_color = textureLod(u_texture, v_uv, 0.0); }""")
    (u0, v0), (u1, v1) = corners
    quad = np.array([[-1, -1, u0, v0], [1, -1, u1, v0], [-1, 1, u0, v1], [1, 1, u1, v1]], np.float32)
    buffer = ctx.buffer(quad.tobytes())
    vao = ctx.vertex_array(program, [(buffer, "2f 2f", "a_position", "a_uv")])
    target = ctx.renderbuffer((_GPU_SIZE, _GPU_SIZE), 4, dtype="f4")
    framebuffer = ctx.framebuffer([target])
    try:
        with ctx.scope(framebuffer):  # binds the framebuffer bound before on leaving: ours is released
            texture.use(0)
            vao.render(moderngl.TRIANGLE_STRIP)
            pixels = framebuffer.read(components=4, dtype="f4")
    finally:
        for gl_object in (framebuffer, target, vao, buffer, program):
            gl_object.release()
    return np.frombuffer(pixels, np.float32).reshape(_GPU_SIZE, _GPU_SIZE, 4)


@pytest.mark.parametrize("filter", FILTERS)
@pytest.mark.parametrize("wrap", [(w, w) for w in WRAPS] + [("mirror", "clamp"), ("clamp", "repeat"),
                                                             ("border", "mirror")], ids=lambda w: "-".join(w))
def test_sample_matches_the_driver(ctx, filter, wrap):
    texels = TEXELS.astype(np.float32).astype(np.float64)  # what the float32 texture holds
    texture = ctx.texture((W, H), 4, texels.astype(np.float32).tobytes(), dtype="f4")  # row 0 is t = 0
    try:
        gl_filter = moderngl.NEAREST if filter == "nearest" else moderngl.LINEAR
        texture.filter = (gl_filter, gl_filter)
        texture.repeat_x, texture.repeat_y = (w == "repeat" for w in wrap)
        texture.use(0)
        integer = gl_function(ctx, "glTexParameteri", [ctypes.c_uint, ctypes.c_uint, ctypes.c_int])
        for parameter, mode in zip((_GL_TEXTURE_WRAP_S, _GL_TEXTURE_WRAP_T), wrap):
            if mode in _GL_WRAPS:
                integer(_GL_TEXTURE_2D, parameter, _GL_WRAPS[mode])
        border = (ctypes.c_float * 4)(*BORDER)
        gl_function(ctx, "glTexParameterfv", [ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p])(
            _GL_TEXTURE_2D, _GL_TEXTURE_BORDER_COLOR, ctypes.addressof(border))
        corners = np.array([[_UV_RANGE[0]] * 2, [_UV_RANGE[1]] * 2], np.float32).astype(np.float64)
        rendered = _render_texture_lookups(ctx, texture, corners)
    finally:
        texture.release()
    # The rasteriser interpolates uv linearly in screen space, evaluated at the pixel centres.
    centres = (np.arange(_GPU_SIZE) + 0.5) / _GPU_SIZE
    v, u = np.meshgrid(*(corners[0, k] + (corners[1, k] - corners[0, k]) * centres for k in (1, 0)), indexing="ij")
    expected = sample(texels, np.stack([u.ravel(), v.ravel()]), filter, wrap, border_color=BORDER).T.reshape(
        rendered.shape)
    error = np.abs(rendered - expected).max(axis=-1)
    if filter == "nearest":
        # Where the exact position is within 1e-4 texel of a texel boundary, float32 may pick either side.
        x, y = u * W, v * H
        near_boundary = (np.abs(x - np.round(x)) < 1e-4) | (np.abs(y - np.round(y)) < 1e-4)
        assert near_boundary.mean() < 0.01
        error = error[~near_boundary]
    assert error.max() <= _GPU_TOLERANCE, f"{filter} {wrap}: max error {error.max():.3g}"


# ---- inputs refused before they are decoded (issue 10 §4) -----------------------------------------


def _png_16bit(path, colour_type: int, channels: int):
    """A 2x2 PNG of 16 bits a channel, which Pillow opens as mode RGB(A) keeping each high byte."""
    import struct
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    rows = b"".join(b"\x00" + b"\x12\x34" * channels * 2 for _ in range(2))
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 16, colour_type, 0, 0, 0))
                     + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
    return path


@pytest.mark.parametrize(("colour_type", "channels", "stored"), [(2, 3, "RGB;16B"), (6, 4, "RGBA;16B"), (4, 2, "LA;16B")])
def test_16_bit_colour_is_refused_like_16_bit_grey(tmp_path, colour_type, channels, stored):
    path = _png_16bit(tmp_path / "t.png", colour_type, channels)
    message = rf"image mode '{re.escape(stored)}' is not supported: use an 8-bit L, LA, RGB, RGBA or palette image$"
    with pytest.raises(TextureError, match=about(path, message)):
        load_texture(path)


def test_over_the_texel_budget(tmp_path, monkeypatch):
    monkeypatch.setattr(textures, "MAX_TEXTURE_TEXELS", 5)
    path = save(Image.fromarray(PIXELS), tmp_path / "t.png")
    with pytest.raises(TextureError, match=about(path, r"the image is 3x2, 96 bytes as float32 RGBA; a texture may "
                                                       r"have at most 5 texels")):
        load_texture(path)


def test_a_fifo_is_refused_without_opening_it(tmp_path):
    import os

    os.mkfifo(tmp_path / "t.png")
    with pytest.raises(TextureError, match=about(tmp_path / "t.png", r"cannot read texture \(is a FIFO, not a regular file\)$")):
        load_texture(tmp_path / "t.png")
