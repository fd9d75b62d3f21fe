"""Accuracy table: every test scene (lighting, material sources), every example, and the default
scene at full sizes, checked against the oracle.

Run from the repository root: ``.venv/bin/python benchmarks/accuracy.py``. Prints, per scene, the
max abs error and 99.9th percentile on the float32 target, how many pixels exceed 2e-5 and how
many of those exceed their float32 allowance (must be 0), and the RGBA8 max error in LSB.
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pygl_lighting.gl import Renderer, create_context
from pygl_lighting.scene_file import load_scene
from pygl_lighting.verify import check_scene
from tests import assets
from tests.test_examples import EXAMPLES
from tests.test_gpu_vs_oracle import CASES
from tests.test_material_sources import CASES as SOURCE_CASES


def main() -> None:
    ctx = create_context()
    renderer = Renderer(ctx)
    print(f"{ctx.info['GL_RENDERER']} via {ctx.extra['backend']}")
    rows = []
    files = assets.source_case_files(Path(tempfile.mkdtemp()))
    for shading in ("fragment", "vertex", "hybrid"):
        default = replace(load_scene(), shading=shading)
        rows += [(f"default scene, per {shading}", default, size) for size in ((960, 540), (1920, 1080))]
        rows += [(f"{name}, per {shading}", replace(make(), shading=shading), (256, 192))
                 for name, make in CASES.items()]
        rows += [(f"{name}, per {shading}", replace(make(files), shading=shading), (256, 192))
                 for name, make in SOURCE_CASES.items()]
    rows += [(f"example {path.stem}", load_scene(path), (960, 600)) for path in EXAMPLES]
    print(f"{'scene':54s} {'size':>9s} {'max abs':>9s} {'p99.9':>9s} {'>2e-5':>6s} {'beyond':>6s} {'RGBA8':>5s}")
    for name, scene, (width, height) in rows:
        r = check_scene(renderer, scene, (width, height)).report
        print(f"{name:54s} {width:>4d}x{height:<4d} {r.max_abs_error:9.2e} {r.p999_abs_error:9.2e} "
              f"{r.pixels_over_tolerance:6d} {r.pixels_beyond_allowance:6d} {r.rgba8_max_lsb:5d}"
              f"  {'PASS' if r.passed else 'FAIL'}")


if __name__ == "__main__":
    main()
