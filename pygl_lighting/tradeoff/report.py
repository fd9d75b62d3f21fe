"""What ``pygl-lighting tradeoff`` writes: the table (terminal, and ``tradeoff.md``), ``tradeoff.json``
(everything, every frame), ``tradeoff.png`` (ms per frame against the largest error, the Pareto
front drawn and labelled) and a signed error heatmap per point of the front."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..image_diff import write_heatmap
from ..verdict import LSB8
from ..writing import write_atomically
from .error import PERCENTILE
from .sweep import SweepResult, VariantResult
from .variants import LEVERS, SHADINGS, TARGET_NAMES

FORMAT, VERSION = "pygl_lighting/tradeoff", 1
HEADER = ["variant", "lever", "lights skipped", "median ms", "min ms", "CPU ms", "max abs", f"p{PERCENTILE:g}",
          "mean", "max LSB", "px > 1 LSB", "coverage px", "front"]
MARKERS = dict(zip(LEVERS, "os^D"))
MIN_PLOTTED_ERROR = 1e-9  # log axes: an error of 0 is drawn here


def _row(result: SweepResult, n: int) -> list[str]:
    r = result.results[n]
    e, t = r.error, r.timing
    share = 100.0 * e.over_1_lsb / e.covered
    return [r.variant.label, r.variant.lever, f"{r.skipped_lights} of {r.lit_pairs}", f"{t.wall.median:.2f}",
            f"{t.wall.min:.2f}", f"{t.cpu.median:.2f}", f"{e.max_abs:.3g}", f"{e.p999:.3g}", f"{e.mean:.3g}",
            f"{e.max_lsb}", f"{e.over_1_lsb} ({share:.3g} %)", f"{e.coverage_differs}",
            "*" if n in result.front else ""]


def table(result: SweepResult) -> tuple[list[str], list[list[str]]]:
    """Header and a row per variant, fastest first."""
    order = sorted(range(len(result.results)), key=lambda n: result.results[n].timing.wall.median)
    return HEADER, [_row(result, n) for n in order]


def heading(result: SweepResult) -> list[str]:
    """What was measured, how, and on what."""
    width, height = result.size
    m = result.machine
    load = ", ".join(f"{v:.2f}" for v in m["load_average_before"])
    return [f"scene {result.scene.source}, {width}x{height}, {result.ideal_covered} covered pixels; the ideal "
            f"(float64, per fragment) took {result.ideal_seconds:.2f} s",
            f"renderer {m['renderers']['ours']}; {m['cpu_count']} cores, load average {load} before; CPU ms: the "
            "process's CPU time, the rasteriser's threads included",
            f"{result.rounds} rounds x {result.frames} frames per variant, interleaved; draw + glFinish, readback "
            "excluded; medians; errors against the ideal over the covered pixels (* = on the Pareto front)"]


def table_text(result: SweepResult) -> str:
    """The table aligned for the terminal, under its heading."""
    header, rows = table(result)
    widths = [max(len(line[i]) for line in (header, *rows)) for i in range(len(header))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(line, widths)).rstrip() for line in (header, *rows)]
    return "\n".join([*heading(result), "", *lines])


def write_markdown(result: SweepResult, path: Path) -> None:
    """The heading as a list and the table, as markdown (docs/tradeoff.md shows these)."""
    header, rows = table(result)
    lines = [*(f"- {line}" for line in heading(result)), "", "| " + " | ".join(header) + " |",
             "|" + "---|" * len(header), *("| " + " | ".join(row) + " |" for row in rows), ""]
    write_atomically(path, lambda temporary: temporary.write_text("\n".join(lines), encoding="utf-8"))


def _variant_json(result: SweepResult, n: int) -> dict:
    r = result.results[n]
    v, e, t = r.variant, r.error, r.timing
    return {
        "label": v.label, "lever": v.lever, "shading": v.shading, "tessellation": v.tessellation,
        "light_epsilon": v.light_epsilon, "target": TARGET_NAMES[v.target], "on_front": n in result.front,
        "lights_skipped": r.skipped_lights, "light_object_pairs": r.lit_pairs,
        "error": {"covered": e.covered, "max_abs": e.max_abs, "p99_9": e.p999, "mean": e.mean,
                  "max_lsb": e.max_lsb, "pixels_over_1_lsb": e.over_1_lsb, "coverage_differs": e.coverage_differs},
        "wall_ms": {"median": t.wall.median, "min": t.wall.min},
        "cpu_ms": {"median": t.cpu.median, "min": t.cpu.min},
        "frames_ms": [[s.wall_ms, s.cpu_ms] for s in r.samples],
    }


def to_json(result: SweepResult) -> dict:
    """The whole sweep as JSON data: settings, machine, scene, and per variant its error and timings."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "settings": {"frames": result.frames, "rounds": result.rounds, "size": list(result.size),
                     "readback": "excluded", "ideal": "float64 oracle, per fragment, on the scene's own coverage",
                     "covered": "an object covers the pixel centre in the ideal's coverage or the variant's"},
        "machine": result.machine,
        "scene": {"source": result.scene.source, "objects": len(result.scene.objects),
                  "lights": len(result.scene.lights)},
        "ideal_seconds": result.ideal_seconds,
        "ideal_covered": result.ideal_covered,
        "front": [result.results[n].variant.label for n in result.front],
        "variants": [_variant_json(result, n) for n in range(len(result.results))],
    }


def write_json(result: SweepResult, path: Path) -> None:
    text = json.dumps(to_json(result), indent=1) + "\n"
    write_atomically(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))


def write_plot(result: SweepResult, path: Path) -> None:
    """ms per frame against the largest error, log axes: a colour per frequency, a marker per lever,
    the front joined and labelled, 1 LSB dotted."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt
    from matplotlib.lines import Line2D

    colors = {shading: f"C{i}" for i, shading in enumerate(SHADINGS)}
    figure, ax = plt.subplots(figsize=(8.0, 5.5))
    for r in result.results:
        ax.scatter(r.timing.wall.median, max(r.error.max_abs, MIN_PLOTTED_ERROR), marker=MARKERS[r.variant.lever],
                   color=colors[r.variant.shading], s=36, alpha=0.8)
    front: list[VariantResult] = [result.results[n] for n in result.front]
    ax.plot([r.timing.wall.median for r in front], [max(r.error.max_abs, MIN_PLOTTED_ERROR) for r in front],
            "k-", lw=0.8, zorder=0)
    for rank, r in enumerate(front):  # labels alternately above and below, so that neighbours stay apart
        ax.annotate(r.variant.label, (r.timing.wall.median, max(r.error.max_abs, MIN_PLOTTED_ERROR)), fontsize=7,
                    xytext=(4, 5 if rank % 2 == 0 else -11), textcoords="offset points")
    ax.axhline(LSB8, color="grey", ls=":", lw=0.8)
    ax.text(0.01, LSB8, "1 LSB", fontsize=7, va="bottom", color="grey", transform=ax.get_yaxis_transform())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("ms per frame (median)")
    ax.set_ylabel("largest error against the ideal")
    width, height = result.size
    ax.set_title(f"{Path(result.scene.source).name}, {width}x{height}", fontsize=9)
    handles = [Line2D([], [], ls="", marker="o", color=c, label=s) for s, c in colors.items()]
    handles += [Line2D([], [], ls="", marker=MARKERS[lever], color="grey", label=lever) for lever in LEVERS]
    handles.append(Line2D([], [], color="k", lw=0.8, label="Pareto front"))
    ax.legend(handles=handles, fontsize=7, loc="best")
    figure.tight_layout()
    write_atomically(path, lambda temporary: figure.savefig(temporary, dpi=110, format="png"))
    plt.close(figure)


def heatmap_name(n: int, result: VariantResult) -> str:
    """The file name of a front point's heatmap: its rank on the front and its label."""
    return f"heatmap_{n:02d}_" + "".join(ch if ch.isalnum() else "_" for ch in result.variant.label) + ".png"


def write_heatmaps(result: SweepResult, folder: Path) -> list[Path]:
    """A signed error heatmap per point of the front (red: brighter than the ideal, blue: darker;
    half bright at 1 LSB, full at 2; green: NaN or Inf), as ``pygl-lighting diff`` draws them."""
    paths = []
    for rank, n in enumerate(result.front):
        r = result.results[n]
        paths.append(write_heatmap(folder / heatmap_name(rank, r), r.signed, np.zeros_like(r.signed)))
    return paths
