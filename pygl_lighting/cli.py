"""The ``pygl-lighting`` command: render a scene, or check a render against the oracle."""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .errors import PglError

DEFAULT_SIZE = (960, 540)
MAX_SIZE = 8192  # the oracle holds a few float64 images of this size: 2 GB each at 8192x8192


class UsageError(PglError):
    """A bad command-line value."""


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, e.g. 960x540, not {text!r}") from None
    if not (1 <= width <= MAX_SIZE and 1 <= height <= MAX_SIZE):
        raise argparse.ArgumentTypeError(f"width and height must be in [1, {MAX_SIZE}], not {text!r}")
    return width, height


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pygl-lighting", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("scene", nargs="?", help="scene file (JSON); default: the built-in scene")
        p.add_argument("--size", type=_size, default=DEFAULT_SIZE, metavar="WxH", help="image size (default 960x540)")
        p.add_argument("--backend", choices=("auto", "egl", "osmesa"), default=None,
                       help="OpenGL backend (default: $PGL_BACKEND, else auto: EGL, then OSMesa)")

    render = commands.add_parser("render", help="render a scene to an RGBA8 PNG (and float32 .npy)")
    common(render)
    render.add_argument("-o", "--output", required=True, type=Path, help="output PNG (RGBA8)")
    render.add_argument("--float", dest="float_output", type=Path, help="also write float32 RGBA as .npy")

    check = commands.add_parser("check", help="render, recompute every pixel with the oracle, report the error")
    common(check)
    return parser


def _output(path: Path, suffix: str, option: str) -> Path:
    if path.suffix.lower() != suffix:
        raise UsageError(f"{option}: {path}: the file name must end in {suffix}")
    if path.is_dir():
        raise UsageError(f"{option}: {path}: is a directory")
    return path


def _write(path: Path, option: str, save: Callable[[Path], object]) -> None:
    """Create the folders and call ``save(path)``; say so, and whether a file was replaced."""
    existed = path.exists()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        save(path)
    except OSError as exc:
        raise UsageError(f"{option}: {path}: cannot write ({exc.strerror or exc})") from None
    print(f"wrote {path}" + (" (replaced the existing file)" if existed else ""))


def _render(args: argparse.Namespace) -> int:
    from PIL import Image

    from .gl import Renderer, create_context
    from .scene_file import load_scene

    png = _output(args.output, ".png", "-o")
    npy = _output(args.float_output, ".npy", "--float") if args.float_output else None
    scene = load_scene(args.scene)
    renderer = Renderer(create_context(args.backend))
    color8 = renderer.render(scene, args.size, "f1").color
    _write(png, "-o", lambda path: Image.fromarray(color8, "RGBA").save(path))
    if npy is not None:
        color = renderer.render(scene, args.size, "f4").color
        _write(npy, "--float", lambda path: np.save(path, color))
    return 0


def _check(args: argparse.Namespace) -> int:
    from .gl import Renderer, create_context
    from .scene_file import load_scene
    from .verify import check_scene

    scene = load_scene(args.scene)
    ctx = create_context(args.backend)
    start = time.perf_counter()
    result = check_scene(Renderer(ctx), scene, args.size)
    seconds = time.perf_counter() - start
    width, height = args.size
    print(f"scene      {scene.source}")
    print(f"renderer   {ctx.info['GL_RENDERER']} via {ctx.extra['backend']}, {width}x{height}")
    print(f"time       {seconds:.2f} s (render, oracle, comparison)")
    print(result.report.format())
    return 0 if result.report.passed else 1


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return _render(args) if args.command == "render" else _check(args)
    except PglError as exc:
        print(f"pygl-lighting: error: {exc}", file=sys.stderr)
        return 2
    except MemoryError:
        print(f"pygl-lighting: error: --size {args.size[0]}x{args.size[1]}: out of memory; try a smaller size",
              file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
