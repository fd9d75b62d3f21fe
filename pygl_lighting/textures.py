"""Texture images, and OpenGL's sampling of them in float64. No OpenGL here.

``load_texture`` reads an image's texels as stored: c / 255 (in float32, exactly what the host
uploads), no sRGB decoding, as fixed-function OpenGL used them, bottom row first (t = 0).
``sample`` is the GL 4.5 specification's level-0 sampling (§8.14.2: GL_NEAREST and GL_LINEAR, with
GL_REPEAT, GL_CLAMP_TO_EDGE and GL_MIRRORED_REPEAT), which the oracle uses. The host uploads
textures as float32 (RGBA32F): llvmpipe filters those exactly (within 1e-6 of ``sample``), while it
blends RGBA8 textures with 8-bit weights (errors of 5e-3).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
from PIL import Image, ImageFile

from .errors import TextureError
from .files import check_regular_file
from .model import Filter, Wrap

# The largest width or height accepted: GL_MAX_TEXTURE_SIZE of most GPUs and of llvmpipe.
MAX_TEXTURE_SIZE = 16384
# The memory budget, checked from the file's header before decoding: each texel takes 16 bytes
# (float32 RGBA), so a map takes at most 1 GiB (plus 256 MiB while decoding), e.g. 8192 x 8192.
MAX_TEXTURE_TEXELS = 8192 * 8192

# Pillow modes of 8-bit images, all of which convert to RGBA exactly: L -> (L, L, L, 1),
# LA -> (L, L, L, A), RGB -> A = 1, P -> its palette's colours, transparency kept.
_MODES = ("L", "LA", "RGB", "RGBA", "P")


def load_texture(path: Path) -> np.ndarray:
    """The texels of an image file as (H, W, 4) float32 RGBA in [0, 1], row 0 the image's bottom
    row (t = 0 in OpenGL), values c / 255 rounded to float32 (no sRGB decoding), as the GPU gets them.

    Any format Pillow reads, in an 8-bit mode: L, LA, RGB, RGBA or palette; at most
    MAX_TEXTURE_SIZE texels a side and MAX_TEXTURE_TEXELS in all, checked before decoding. Each file
    is read once until it changes (the cache key has its modification time and size); the array
    returned is read-only. Raises TextureError, naming the file and what is wrong, for a missing,
    unreadable, corrupt or non-regular file (a FIFO is not opened) or an unsupported image.
    """
    try:
        status = check_regular_file(path)
    except FileNotFoundError:
        raise TextureError(f"{path}: texture file not found") from None
    except IsADirectoryError:
        raise TextureError(f"{path}: is a directory, not an image") from None
    except OSError as exc:
        raise TextureError(f"{path}: cannot read texture ({exc.strerror or exc})") from None
    return _load(path, status.st_mtime_ns, status.st_size)


@lru_cache(maxsize=16)
def _load(path: Path, mtime_ns: int, size: int) -> np.ndarray:
    """``load_texture``'s work, cached by the file's identity as well as its path."""
    try:
        with Image.open(path) as image:
            mode = _stored_mode(image)
            if mode not in _MODES:
                raise TextureError(f"{path}: image mode {mode!r} is not supported: use an 8-bit L, LA, RGB, "
                                   "RGBA or palette image")
            width, height = image.size
            if not (0 < width <= MAX_TEXTURE_SIZE and 0 < height <= MAX_TEXTURE_SIZE):
                raise TextureError(f"{path}: the image is {width}x{height}; a texture must have 1 to "
                                   f"{MAX_TEXTURE_SIZE} texels a side")
            if width * height > MAX_TEXTURE_TEXELS:
                raise TextureError(f"{path}: the image is {width}x{height}, {width * height * 16:,} bytes as "
                                   f"float32 RGBA; a texture may have at most {MAX_TEXTURE_TEXELS:,} texels "
                                   "(MAX_TEXTURE_TEXELS)")
            rgba = np.asarray(image.convert("RGBA"))  # decodes the pixels: a truncated file fails here
    except (OSError, SyntaxError, ValueError, Image.DecompressionBombError) as exc:  # Pillow's ways to fail
        raise TextureError(f"{path}: cannot read the image ({type(exc).__name__}: {exc})") from None
    # Divided in float32, c / 255 is the float64 quotient rounded to float32 for every c (IEEE division
    # rounds correctly), without a float64 copy of the image; the file's first row is the top.
    texels = np.ascontiguousarray(rgba[::-1].astype(np.float32) / np.float32(255.0))
    texels.flags.writeable = False  # shared by every caller through the cache
    return texels


def _stored_mode(image: ImageFile.ImageFile) -> str:
    """The mode of the pixels as the file stores them: Pillow opens a 16-bit RGB(A) or LA PNG as mode
    RGB(A), keeping each channel's high byte, and only its decoder's raw mode ('RGB;16B') says so."""
    if image.mode in _MODES:
        for tile in image.tile:
            raw = tile.args[0] if isinstance(tile.args, tuple) and tile.args else tile.args
            if isinstance(raw, str) and ";16" in raw:
                return raw
    return image.mode


def sample(texels: np.ndarray, uv: np.ndarray, filter: Filter, wrap: tuple[Wrap, Wrap],
           shift: float | np.ndarray = 0.0, border_color: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)) -> np.ndarray:
    """The (4, k) RGBA samples of ``texels`` (H, W, 4, bottom row first) at texture coordinates
    ``uv`` (2, k), exactly as OpenGL samples level 0 (GL 4.5 §8.14.2), in float64.

    With x = u W + shift and y = v H + shift (``shift`` in texels, a scalar or (k,): it moves the
    sample position, e.g. by a float32 rounding allowance), ``"nearest"`` takes texel
    (wrap(floor(x)), wrap(floor(y))); ``"bilinear"`` blends the four texels around (x - 1/2, y - 1/2)
    with weights frac(x - 1/2), frac(y - 1/2). ``wrap`` is (along u, along v), applied to integer
    texel coordinates c of a size-N axis: ``"repeat"`` c mod N; ``"clamp"`` (GL_CLAMP_TO_EDGE)
    clamp(c, 0, N - 1); ``"mirror"`` (GL_MIRRORED_REPEAT) (N - 1) - m((c mod 2N) - N), where
    m(a) = a if a >= 0 else -(1 + a); ``"border"`` (GL_CLAMP_TO_BORDER) c inside [0, N), and
    ``border_color`` for a texel outside. Raises ValueError for a non-finite sample position.
    """
    texels = np.asarray(texels)
    if texels.ndim != 3 or texels.shape[2] != 4 or not texels.shape[0] or not texels.shape[1]:
        raise ValueError(f"texels must be an (H, W, 4) array, got shape {texels.shape}")
    uv = np.asarray(uv, np.float64)
    if uv.ndim != 2 or uv.shape[0] != 2:
        raise ValueError(f"uv must be a (2, k) array, got shape {uv.shape}")
    height, width = texels.shape[:2]
    x, y = uv[0] * width + shift, uv[1] * height + shift
    if "border" in wrap:  # a frame of the border colour around the image; the indices move by one
        framed = np.empty((height + 2, width + 2, 4), texels.dtype)
        framed[:] = border_color
        framed[1:-1, 1:-1] = texels
        texels = framed
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        bad = np.count_nonzero(~(np.isfinite(x) & np.isfinite(y)))
        raise ValueError(f"{bad} of {uv.shape[1]} texture sample positions are not finite (NaN or infinity)")
    def index(c: np.ndarray, size: int, mode: Wrap) -> np.ndarray:
        return _wrap(c, size, mode) + ("border" in wrap)

    if filter == "nearest":
        return texels[index(np.floor(y), height, wrap[1]), index(np.floor(x), width, wrap[0])].T
    if filter != "bilinear":
        raise ValueError(f"unknown texture filter {filter!r}")
    x0, y0 = np.floor(x - 0.5), np.floor(y - 0.5)
    alpha, beta = (x - 0.5 - x0)[:, None], (y - 0.5 - y0)[:, None]
    i0, i1 = index(x0, width, wrap[0]), index(x0 + 1.0, width, wrap[0])
    j0, j1 = index(y0, height, wrap[1]), index(y0 + 1.0, height, wrap[1])
    blended = ((1.0 - alpha) * (1.0 - beta) * texels[j0, i0] + alpha * (1.0 - beta) * texels[j0, i1]
               + (1.0 - alpha) * beta * texels[j1, i0] + alpha * beta * texels[j1, i1])
    return blended.T


def _wrap(c: np.ndarray, size: int, wrap: Wrap) -> np.ndarray:
    """Indices in [0, size) of the integer texel coordinates ``c``, wrapped as ``sample`` says, or -1
    and ``size`` for the border; ``c`` is held in floats, so huge coordinates wrap without overflowing."""
    if wrap == "repeat":
        wrapped = np.mod(c, size)
    elif wrap == "clamp":
        wrapped = np.clip(c, 0, size - 1)
    elif wrap == "mirror":
        a = np.mod(c, 2 * size) - size
        wrapped = (size - 1) - np.where(a >= 0, a, -(1 + a))
    elif wrap == "border":
        wrapped = np.clip(c, -1, size)
    else:
        raise ValueError(f"unknown texture wrap mode {wrap!r}")
    return wrapped.astype(np.intp)
