"""Where the oracle's time goes: reference_image and shade, phase by phase, single-threaded.

Run as ``.venv/bin/python benchmarks/profile_oracle.py [--size 1920x1080] [--runs 5]``.
The body below mirrors pygl_lighting.oracle.reference_image and pygl_lighting.lighting.shade step
by step, with a timer around each phase (the library is not changed); the script checks that the
mirror gives exactly reference_image's image, so the phases are those of the real code. Reported:
median seconds per phase over the runs, and its share of the total.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # before numpy is imported

import argparse  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from collections import defaultdict  # noqa: E402
from collections.abc import Iterator  # noqa: E402
from contextlib import contextmanager  # noqa: E402

import numpy as np  # noqa: E402

from pygl_lighting.geometry import build_mesh  # noqa: E402
from pygl_lighting.gl import Renderer, create_context  # noqa: E402
from pygl_lighting.lighting import SpaceLight, _dot, _rgb, attenuation, safe_normalize, specular_factor  # noqa: E402
from pygl_lighting.model import Scene  # noqa: E402
from pygl_lighting.oracle import perspective_barycentrics, pixel_centres_ndc, reference_image  # noqa: E402
from pygl_lighting.scene_file import load_scene  # noqa: E402
from pygl_lighting.transforms import (  # noqa: E402
    light_vector, model_matrix, normal_matrix, projection_matrix, transform_points, view_matrix,
)


class Phases:
    """Accumulates seconds per named phase for one run."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)

    @contextmanager
    def __call__(self, name: str) -> Iterator[None]:
        start = time.perf_counter()
        yield
        self.seconds[name] += time.perf_counter() - start


def shade_timed(t: Phases, P, normals, eye, material, lights, global_ambient, specular_model, attenuation_form):
    """lighting.shade, with phases."""
    with t("shade: normalize N, V"):
        N = safe_normalize(normals)
        V = safe_normalize(eye - P)
    with t("shade: emission + global ambient"):
        k_a, k_d, k_s = _rgb(material.ambient), _rgb(material.diffuse), _rgb(material.specular)
        color = np.broadcast_to(_rgb(material.emission) + _rgb(global_ambient) * k_a, P.shape).copy()
    for space_light in lights:
        light = space_light.light
        with t("shade: L and attenuation"):
            if light.type == "directional":
                L = np.broadcast_to(safe_normalize(space_light.vector), P.shape)
                att = np.ones(len(P))
            else:
                to_light = space_light.vector - P
                d = np.linalg.norm(to_light, axis=-1)
                L = safe_normalize(to_light)
                att = attenuation(light.attenuation, d, attenuation_form)
        with t("shade: N.L, ambient + diffuse"):
            n_dot_l = _dot(N, L)
            term = _rgb(light.ambient) * k_a + _rgb(light.diffuse) * k_d * np.maximum(n_dot_l, 0.0)[:, None]
            lit = n_dot_l > 0.0
        if lit.any():
            with t("shade: specular, mask gathers N/L/V[lit]"):
                Nl, Ll, Vl = N[lit], L[lit], V[lit]
            with t("shade: specular_factor (H, N.H, pow)"):
                s = specular_factor(Nl, Ll, Vl, material.shininess, specular_model)
            with t("shade: specular, term[lit] +="):
                term[lit] += _rgb(light.specular) * k_s * s[:, None]
        with t("shade: color += att * term"):
            color += att[:, None] * term
    with t("shade: clip + alpha concat"):
        alpha = np.full((len(P), 1), material.diffuse[3])
        return np.concatenate([np.clip(color, 0.0, 1.0), alpha], axis=1)


def reference_timed(t: Phases, scene: Scene, ids: np.ndarray) -> np.ndarray:
    """oracle.reference_image (space="eye"), with phases."""
    with t("setup: background fill, matrices"):
        height, width = ids.shape[:2]
        image = np.empty((height, width, 4))
        image[:] = scene.background
        view = view_matrix(scene.camera)
        clip_from_world = projection_matrix(scene.camera, width / height) @ view
        eye = transform_points(view, np.asarray([scene.camera.eye], np.float64))[0]
        lights = [SpaceLight(l, light_vector(view, l)) for l in scene.lights]
    for index, obj in enumerate(scene.objects):
        with t("coverage: ids == i + 1, nonzero"):
            rows, cols = np.nonzero(ids[..., 0] == index + 1)
        if len(rows) == 0:
            continue
        with t("gather: faces = indices[ids]"):
            mesh = build_mesh(obj.mesh)
            model = model_matrix(obj.transform)
            faces = mesh.indices[ids[rows, cols, 1]]
        with t("barycentrics (clip gather, cross, /sum)"):
            clip = np.concatenate([mesh.positions, np.ones((len(mesh.positions), 1))], axis=1) @ (clip_from_world @ model).T
            b = perspective_barycentrics(clip[faces], *pixel_centres_ndc(rows, cols, width, height))
        with t("interpolate P, N (gathers + einsum)"):
            space_model = view @ model
            positions = transform_points(space_model, mesh.positions)
            normals = mesh.normals @ normal_matrix(space_model).T
            P = np.einsum("kj,kjd->kd", b, positions[faces])
            N = np.einsum("kj,kjd->kd", b, normals[faces])
        rgba = shade_timed(t, P, N, eye, obj.material, lights, scene.global_ambient, scene.specular_model, scene.attenuation)
        with t("scatter: image[rows, cols] = rgba"):
            image[rows, cols] = rgba
    return image


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1920x1080")
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    size = tuple(int(v) for v in args.size.lower().split("x"))
    scene = load_scene()
    ids = Renderer(create_context()).render(scene, size, "f4", ids=True).ids
    assert ids is not None
    assert np.array_equal(reference_timed(Phases(), scene, ids), reference_image(scene, ids)), "mirror diverged"
    runs = []
    for _ in range(args.runs):
        phases = Phases()
        start = time.perf_counter()
        reference_timed(phases, scene, ids)
        phases.seconds["(total, wall)"] = time.perf_counter() - start
        runs.append(phases.seconds)
    medians = {name: statistics.median(r[name] for r in runs) for name in runs[0]}
    total = medians.pop("(total, wall)")
    covered = int(np.count_nonzero(ids[..., 0]))
    print(f"{size[0]}x{size[1]}, {covered} covered px, {len(scene.lights)} lights, median of {args.runs} runs")
    print(f"  {'phase':44s} {'ms':>8s} {'share':>6s} {'ns/px':>7s}")
    for name, seconds in sorted(medians.items(), key=lambda kv: -kv[1]):
        print(f"  {name:44s} {seconds * 1e3:8.1f} {seconds / total:6.1%} {seconds / covered * 1e9:7.1f}")
    print(f"  {'total (wall)':44s} {total * 1e3:8.1f} {1:6.1%} {total / covered * 1e9:7.1f}")
    print(f"  -> {covered * len(scene.lights) / total / 1e6:.2f} M pixel-lights/s")


if __name__ == "__main__":
    main()
