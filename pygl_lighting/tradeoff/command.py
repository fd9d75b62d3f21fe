"""The ``pygl-lighting tradeoff`` subcommand: its options and what it does with them."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..arguments import parse_size, whole_number
from ..errors import PglError

DEFAULT_OUTPUT = Path("tradeoff_results")
DEFAULT_SIZE = (960, 540)
BYTES_PER_VARIANT_PIXEL = 4  # each variant's signed error map (float32), kept for the heatmaps of the front


class TradeoffError(PglError):
    """A bad output folder for the sweep."""


def add_parser(commands: Any) -> None:
    """Add ``tradeoff`` to the CLI's subcommands."""
    tradeoff = commands.add_parser(
        "tradeoff", help="time every speed lever on a scene against its error to the ideal; the Pareto front",
        description="Render the scene with every shading frequency, crossed with each tessellation of its "
                    "primitives, light culling epsilon and colour target; measure each render against the ideal "
                    "(the float64 per-fragment oracle on the scene as given) and time it (draw + glFinish, "
                    "readback excluded, interleaved rounds, medians). Prints the table and writes tradeoff.json, "
                    "tradeoff.md, tradeoff.png (ms per frame against the largest error, the Pareto front "
                    "labelled) and a signed error heatmap per point of the front.")
    tradeoff.add_argument("scene", nargs="?", help="scene file (JSON); default: the built-in scene")
    tradeoff.add_argument("--size", type=parse_size, default=DEFAULT_SIZE, metavar="WxH",
                          help="image size (default 960x540)")
    tradeoff.add_argument("-o", "--output", type=Path, default=DEFAULT_OUTPUT, metavar="DIR",
                          help=f"folder for tradeoff.json, .md, .png and the heatmaps (default {DEFAULT_OUTPUT})")
    tradeoff.add_argument("--quick", action="store_true",
                          help="a small sweep: tessellations x0.5 and x1, one other epsilon, one other target")
    tradeoff.add_argument("--frames", type=whole_number(1), default=10, metavar="N",
                          help="timed frames per variant per round (default 10)")
    tradeoff.add_argument("--rounds", type=whole_number(1), default=3, metavar="R",
                          help="interleaved rounds (default 3)")
    tradeoff.add_argument("--backend", choices=("auto", "egl", "osmesa"), default=None,
                          help="OpenGL backend (default: $PGL_BACKEND, else auto: EGL, then OSMesa)")


def run(args: argparse.Namespace) -> int:
    """Sweep the scene as ``args`` say; write the files; print the table."""
    from tqdm import tqdm

    from ..cli import CHECK_BYTES_PER_PIXEL, _check_memory
    from ..extras import require
    from ..gl import Renderer, create_context
    from ..scene_file import load_scene
    from .report import table_text, write_heatmaps, write_json, write_markdown, write_plot
    from .sweep import run_sweep
    from .variants import sweep_variants

    out: Path = args.output
    if out.exists() and not out.is_dir():
        raise TradeoffError(f"-o: {out}: is not a folder")
    require("matplotlib", "plots", "tradeoff's plot (tradeoff.png)")
    scene = load_scene(args.scene)
    variants = sweep_variants(scene, args.quick)
    _check_memory(args.size, CHECK_BYTES_PER_PIXEL + BYTES_PER_VARIANT_PIXEL * len(variants))
    with Renderer(create_context(args.backend)) as renderer:
        result = run_sweep(renderer, scene, args.size, variants, args.frames, args.rounds,
                           lambda description, total: tqdm(desc=description, total=total, unit="variant",
                                                           leave=False))
    try:
        out.mkdir(parents=True, exist_ok=True)
        write_json(result, out / "tradeoff.json")
        write_markdown(result, out / "tradeoff.md")
        write_plot(result, out / "tradeoff.png")
        heatmaps = write_heatmaps(result, out)
    except OSError as exc:
        raise TradeoffError(f"-o: {out}: cannot write ({exc.strerror or exc})") from None
    print(table_text(result))
    print(f"wrote {out / 'tradeoff.json'}, tradeoff.md, tradeoff.png and {len(heatmaps)} heatmaps of the front")
    return 0
