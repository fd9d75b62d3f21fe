"""Closed mesh files: what the back-face skip and one-sided lighting save, A/B in one process.

Run as ``LP_NUM_THREADS=0 .venv/bin/python benchmarks/closed_mesh_ab.py DIR [--frames N]``. It writes
two user-like scenes into DIR (a folder of its own, created; nothing in it is overwritten), each a
sphere written as a PLY file by trimesh, lit by attenuated point lights of their own colours, two-sided
with a back material, a local viewer:

- ``user_sphere_16k.json``: 16,384 triangles, 3 lights, shininess 32, drawn at 512x512;
- ``user_sphere_200k.json``: 200,704 triangles, 8 lights, shininess 128, drawn at 1920x1080.

Per scene, per vertex and per fragment, it times three plans of the same scene frame by frame, the
order rotating each round: *drawn* (every back face drawn, two-sided: what a mesh file got before the
skip), *culled, two-sided* (the skip alone: what a closed primitive got before one-sided lighting) and
*culled* (the plan as it is: culled and one-sided). Each frame is ``Renderer.execute`` + ``ctx.finish()``
into RGBA8, timed as process CPU time; reported are the median ms and the median of the per-round
ratios to the plan before (the paired ratio). The scene files also run under ``pygl-lighting bench
DIR/user_sphere_16k.json --peers``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

import trimesh

from pygl_lighting.bench.cases import Case
from pygl_lighting.gl import Renderer, create_context
from pygl_lighting.model import Shading
from pygl_lighting.plan import RenderPlan, plan_render
from pygl_lighting.scene_file import load_scene

# name -> (the (latitude, longitude) counts of trimesh's uv_sphere, lights, shininess, size).
SCENES = {
    "user_sphere_16k": ((65, 64), 3, 32.0, (512, 512)),
    "user_sphere_200k": ((225, 224), 8, 128.0, (1920, 1080)),
}
# Light colours, one each, and each light's attenuation (c0, c1, c2): a user's coloured lamps.
COLOURS = [(0.9, 0.35, 0.25), (0.3, 0.55, 0.9), (0.4, 0.85, 0.4), (0.85, 0.75, 0.3),
           (0.7, 0.4, 0.85), (0.35, 0.8, 0.8), (0.9, 0.55, 0.6), (0.6, 0.6, 0.6)]
ATTENUATION = [1.0, 0.09, 0.032]
SHADINGS: tuple[Shading, ...] = ("vertex", "fragment")


def scene_data(mesh_file: str, lights: int, shininess: float) -> dict:
    """A scene file's data: the mesh file, ``lights`` point lights around the sphere, two-sided."""
    places = [(3.0, 1.5, 1.0), (-2.5, -0.8, 2.5), (0.0, 2.0, 3.0), (2.2, -1.2, 2.4),
              (-3.0, 1.2, 0.5), (-1.5, -1.0, -2.5), (0.5, 2.5, -2.0), (2.5, 0.5, -1.5)]
    return {
        "format": "pygl_lighting/scene", "version": 1, "attenuation": "unclamped", "two_sided": True,
        "camera": {"eye": [0.0, 0.3, 3.0], "target": [0.0, 0.0, 0.0], "fov_y_deg": 45.0, "near": 0.5, "far": 10.0},
        "global_ambient": [0.05, 0.05, 0.05], "background": [0.02, 0.02, 0.03, 1.0],
        "lights": [{"type": "positional", "position": list(places[i]), "attenuation": ATTENUATION,
                    "diffuse": list(COLOURS[i]), "specular": list(COLOURS[i])} for i in range(lights)],
        "objects": [{"name": "sphere", "mesh": {"file": mesh_file},
                     "material": {"ambient": [0.6, 0.6, 0.65], "diffuse": [0.6, 0.6, 0.65], "specular": [1.0, 1.0, 1.0],
                                  "shininess": shininess},
                     "back_material": {"ambient": [0.2, 0.5, 0.2], "diffuse": [0.2, 0.6, 0.2],
                                       "specular": [0.5, 0.5, 0.5], "shininess": 16}}],
    }


def write_scenes(folder: Path) -> dict[str, Path]:
    """The scene files (and their PLY spheres) in ``folder``, which must not exist yet."""
    folder.mkdir(parents=True)
    paths = {}
    for name, (count, lights, shininess, _) in SCENES.items():
        trimesh.creation.uv_sphere(1.0, count).export(folder / f"{name}.ply")
        paths[name] = folder / f"{name}.json"
        paths[name].write_text(json.dumps(scene_data(f"{name}.ply", lights, shininess), indent=1) + "\n")
    return paths


def plans(scene_path: Path, shading: Shading, size: tuple[int, int]) -> dict[str, RenderPlan]:
    """The three plans compared: drawn two-sided, culled two-sided, and culled one-sided (the plan)."""
    scene = Case("A/B", "ours", shading, "blinn-phong").scene(load_scene(scene_path))
    drawn = plan_render(scene, size, "f1", cull_back_faces=False)
    culled = plan_render(scene, size, "f1")
    assert all(item.cull_back_faces and not item.variant.two_sided for item in culled.items), "not culled"
    return {"drawn": drawn,
            "culled, two-sided": replace(drawn, items=tuple(replace(i, cull_back_faces=True) for i in drawn.items)),
            "culled": culled}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path, help="a new folder for the scene files")
    parser.add_argument("--frames", type=int, default=10, help="timed frames a plan (default 10)")
    args = parser.parse_args()
    if args.folder.exists():
        sys.exit(f"closed_mesh_ab.py: {args.folder} exists: give a new folder")
    paths = write_scenes(args.folder)
    ctx = create_context()
    renderer = Renderer(ctx)
    for name, (_, lights, _, size) in SCENES.items():
        for shading in SHADINGS:
            compared = plans(paths[name], shading, size)
            for plan in compared.values():  # compiles and uploads: not timed
                renderer.execute(plan)
            ctx.finish()
            names = list(compared)
            times: dict[str, list[float]] = {n: [] for n in names}
            for frame in range(args.frames):
                for n in names[frame % 3:] + names[:frame % 3]:
                    start = time.process_time()
                    renderer.execute(compared[n])
                    ctx.finish()
                    times[n].append((time.process_time() - start) * 1e3)
            print(f"{name}, {size[0]}x{size[1]}, {lights} lights, per {shading}, {args.frames} frames a plan "
                  "(process CPU ms; paired ratio to the plan before)")
            for before, n in zip([None, *names], names):
                paired = "" if before is None else \
                    f"  paired {statistics.median(t / t0 for t, t0 in zip(times[n], times[before])):.3f}"
                print(f"  {n:20s} median {statistics.median(times[n]):8.2f}{paired}")


if __name__ == "__main__":
    main()
