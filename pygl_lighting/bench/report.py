"""What a bench run writes: ``bench.json`` (everything, every frame), ``bench.md`` (the tables),
``bench.png`` (a bar chart), and a one-screen summary for the terminal."""

from __future__ import annotations

import json
from pathlib import Path

from ..writing import write_atomically
from .aggregate import aggregate, aggregate_json, aggregate_lines, aggregate_table
from .cases import ALL_CASES
from .run import BenchResult, CaseResult

FORMAT, VERSION = "pygl_lighting/bench", 1
CHART_COLUMNS = 8
ENGINE_NAMES = {"ours": "ours", "fixed-function": "GL fixed function",
                "fixed-function, OSMesa": "GL fixed function, OSMesa", "vtk": "VTK"}


def to_json(result: BenchResult) -> dict:
    """The whole run as JSON data: settings, machine, scenes, per case its status, image
    difference, statistics, ratio and every frame's (wall, CPU) milliseconds, and per peer its
    ratios over the scenes (``aggregate``)."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "settings": {"frames": result.frames, "rounds": result.rounds, "peers": result.peers,
                     "target": "RGBA8", "readback": "excluded"},
        "machine": result.machine,
        "unavailable": result.unavailable,
        "scenes": [{"name": s.name, "file": s.file, "size": list(s.size), "triangles": s.triangles,
                    "lights": len(s.scene.lights)} for s in result.scenes],
        "cases": [_case_json(result, r) for r in result.results],
        "aggregates": aggregate_json(aggregate(result)),
    }


def _case_json(result: BenchResult, r: CaseResult) -> dict:
    d, stats, ratio = r.difference, r.stats, result.ratio(r)
    return {
        "scene": r.scene.name,
        "case": r.case.name,
        "engine": r.case.engine,
        "shading": r.case.shading,
        "specular_model": r.case.specular_model,
        "reproduces": r.case.reproduces,
        "status": r.status,
        "reason": r.reason,
        "image": None if d is None else {"max_abs_lsb": d.max_abs, "pixels_over_1_lsb": d.over_1_lsb,
                                         "edge_pixels_over_1_lsb": d.edge_over_1_lsb,
                                         "coverage_difference": d.coverage, "covered": d.covered},
        "wall_ms": None if stats is None else {"median": stats.wall.median, "min": stats.wall.min},
        "cpu_ms": None if stats is None else {"median": stats.cpu.median, "min": stats.cpu.min},
        "ratio": None if ratio is None else {"wall": ratio.wall, "cpu": ratio.cpu},
        "frames_ms": [[s.wall_ms, s.cpu_ms] for s in r.samples],
    }


def write_json(result: BenchResult, path: Path) -> None:
    text = json.dumps(to_json(result), indent=1) + "\n"
    write_atomically(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))


def _cell(result: BenchResult, r: CaseResult | None) -> str:
    """A summary cell: the median (ms), and for a peer ours / its median; or why it was not timed."""
    if r is None:
        return "-"
    stats = r.stats
    if stats is None:
        return r.status if r.difference is None else f"{r.status} ({r.difference.max_abs} LSB)"
    ratio = result.ratio(r)
    return f"{stats.wall.median:.1f}" + (f" (ours {ratio.wall:.2f}x, CPU {ratio.cpu:.2f}x)" if ratio else "")


def summary_table(result: BenchResult) -> tuple[list[str], list[list[str]]]:
    """Header and rows: a row per scene, a column per case (median ms; ours / peer for peers)."""
    cases = [c for c in ALL_CASES if any(r.case == c for r in result.results)]
    header = ["scene", "size", "triangles", "lights", *[c.name for c in cases]]
    rows = [[s.name, f"{s.size[0]}x{s.size[1]}", f"{s.triangles}", f"{len(s.scene.lights)}",
             *[_cell(result, result.find(s, c.name)) for c in cases]] for s in result.scenes]
    return header, rows


def detail_table(result: BenchResult) -> tuple[list[str], list[list[str]]]:
    """Header and rows: a row per case, with minima, CPU time and the image check."""
    header = ["scene", "case", "status", "median ms", "min ms", "CPU median ms", "ours / peer", "CPU ours / peer",
              "image vs ours: max LSB off edges", "px > 1 LSB off edges", "edge px > 1 LSB",
              "coverage px"]
    rows = []
    for r in result.results:
        ratio, d, stats = result.ratio(r), r.difference, r.stats
        numbers = (None, None, None) if stats is None else (stats.wall.median, stats.wall.min, stats.cpu.median)
        ratios = (None, None) if ratio is None else (ratio.wall, ratio.cpu)
        rows.append([r.scene.name, r.case.name, r.status + (f": {r.reason}" if r.reason else ""),
                     *(f"{v:.2f}" if v is not None else "-" for v in (*numbers, *ratios)),
                     *(("-",) * 4 if d is None else (f"{d.max_abs}", f"{d.over_1_lsb}", f"{d.edge_over_1_lsb}",
                                                     f"{d.coverage}"))])
    return header, rows


def _markdown(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header),
            *("| " + " | ".join(row) + " |" for row in rows)]


def machine_lines(result: BenchResult) -> list[str]:
    m = result.machine
    before, after = (", ".join(f"{v:.2f}" for v in m[key]) for key in ("load_average_before", "load_average_after"))
    lines = [f"machine: {m['platform']}, {m['cpu_count']} cores; load average (1, 5, 15 min) before {before}, "
             f"after {after}"]
    lines += [f"{ENGINE_NAMES.get(engine, engine)}: {info}" for engine, info in m["renderers"].items()]
    lines += [f"{ENGINE_NAMES.get(engine, engine)}: not run: {why}" for engine, why in result.unavailable.items()]
    lines.append(f"{result.rounds} rounds x {result.frames} frames per case, interleaved; RGBA8, readback "
                 "excluded; medians of all frames; ours / peer = ratio of medians (wall clock, and process CPU time)")
    return lines


def write_markdown(result: BenchResult, path: Path) -> None:
    lines = ["# pygl-lighting bench", "", *(f"- {line}" for line in machine_lines(result)), "",
             "## Median ms per frame (for the peers, ours / peer)", "", *_markdown(*summary_table(result)), "",
             *_aggregate_markdown(result), "## Every case", "", *_markdown(*detail_table(result)), ""]
    write_atomically(path, lambda temporary: temporary.write_text("\n".join(lines), encoding="utf-8"))


def _aggregate_markdown(result: BenchResult) -> list[str]:
    """Each peer over the scenes, and every scene it was not timed on, with why; nothing without peers."""
    aggregates = aggregate(result)
    if not aggregates:
        return []
    lines = ["## Over the scenes: ours / peer (geometric mean, p90, worst)", "",
             *_markdown(*aggregate_table(aggregates)), ""]
    for a in aggregates:
        lines += [f"- {a.peer}, not counted: {scene} ({why})" for scene, why in a.not_counted]
    return [*lines, ""] if any(a.not_counted for a in aggregates) else lines


def write_chart(result: BenchResult, path: Path) -> None:
    """A panel per scene (up to 8 a row), a bar per timed case (median ms), a dot at each minimum."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    colors = {"ours": "tab:blue", "fixed-function": "tab:orange", "fixed-function, OSMesa": "tab:brown",
              "vtk": "tab:green"}  # the skips: grey
    columns = min(len(result.scenes), CHART_COLUMNS)
    panel_rows = -(-len(result.scenes) // columns)
    figure, axes = plt.subplots(panel_rows, columns, figsize=(3.2 * columns, 4.2 * panel_rows), squeeze=False)
    for ax in axes.ravel()[len(result.scenes):]:
        ax.set_visible(False)
    for ax, scene in zip(axes.ravel(), result.scenes):
        rows = [r for r in result.results if r.scene is scene]
        x = range(len(rows))
        stats = [r.stats for r in rows]
        ax.bar(x, [s.wall.median if s else 0.0 for s in stats],
               color=[colors.get(r.case.engine, "tab:gray") for r in rows])
        ax.plot([i for i, s in zip(x, stats) if s], [s.wall.min for s in stats if s], "k.")
        ax.set_xticks(list(x), [r.case.name + ("" if s else f"\n({r.status})") for r, s in zip(rows, stats)],
                      rotation=60, ha="right", fontsize=7)
        ax.set_title(f"{scene.name}\n{scene.size[0]}x{scene.size[1]}", fontsize=8)
        ax.set_ylabel("ms per frame (median; dot: min)", fontsize=7)
        ax.tick_params(axis="y", labelsize=7)
    figure.tight_layout()
    write_atomically(path, lambda temporary: figure.savefig(temporary, dpi=110))
    plt.close(figure)


def summary_text(result: BenchResult) -> str:
    """The terminal summary: the machine, per scene a line per case (median, CPU, ratio, image),
    then each peer over the scenes."""
    lines = machine_lines(result)
    width = max((len(r.case.name) for r in result.results), default=0)
    for scene in result.scenes:
        lights = len(scene.scene.lights)
        lines += ["", f"{scene.name}: {scene.size[0]}x{scene.size[1]}, {scene.triangles} triangles, "
                      f"{lights} light{'s' if lights != 1 else ''}"]
        for r in (r for r in result.results if r.scene is scene):
            stats = r.stats
            if stats is None:
                text = r.status + (f": {r.reason}" if r.reason else "")
            else:
                ratio = result.ratio(r)
                text = f"{stats.wall.median:8.2f} ms (min {stats.wall.min:.2f}, CPU {stats.cpu.median:.2f})"
                text += f"  ours {ratio.wall:.2f}x (CPU {ratio.cpu:.2f}x)" if ratio else ""
            if r.difference is not None:
                text += f"  image: max {r.difference.max_abs} LSB, {r.difference.edge_over_1_lsb} edge px > 1 LSB"
            lines.append(f"  {r.case.name:{width}s}  {text}")
    over_scenes = [f"  {line}" for line in aggregate_lines(aggregate(result))]
    return "\n".join([*lines, *(["", "over the scenes:", *over_scenes] if over_scenes else [])])
