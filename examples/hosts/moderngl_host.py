"""A host program for the pygl_lighting shader pack in plain Python + moderngl (no pygl_lighting).

    pygl-lighting export SCENE --target glsl330 -o DIR
    python moderngl_host.py DIR out.png [--size 320x200]

It draws what DIR's ``scene_data.json`` describes with DIR's shader pairs (their #defines already
written in), headless, and writes an RGBA8 PNG. Everything the shaders take is set here by the
contract in shaders/README.md: attributes at fixed locations, the uniforms, the std140 light block
at binding 0 with the lights in eye space, the maps on their texture units.
"""

from __future__ import annotations

import argparse
import base64
import json
from pathlib import Path

import moderngl
import numpy as np
from PIL import Image

LIGHT_BLOCK_BINDING = 0
GL_WRAPS = {"REPEAT": 0x2901, "CLAMP_TO_EDGE": 0x812F, "MIRRORED_REPEAT": 0x8370, "CLAMP_TO_BORDER": 0x812D}


def normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def look_at(eye, target, up) -> np.ndarray:
    """World -> eye space (gluLookAt), row-major float64."""
    eye, target, up = (np.asarray(v, np.float64) for v in (eye, target, up))
    f = normalize(target - eye)
    s = normalize(np.cross(f, up))
    u = normalize(np.cross(s, f))
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """Eye -> clip space: OpenGL's symmetric frustum, row-major float64."""
    ymax = near * np.tan(np.radians(fov_y_deg) / 2.0)
    xmax = ymax * aspect
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = near / xmax, near / ymax
    m[2, 2], m[2, 3] = -(far + near) / (far - near), -2.0 * far * near / (far - near)
    m[3, 2] = -1.0
    return m


def column_major(m: np.ndarray) -> bytes:
    return np.ascontiguousarray(m.T, np.float32).tobytes()


def floats(data: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(data), "<f4")


def light_block(obj: dict, layout: dict, view: np.ndarray) -> bytes:
    """The std140 bytes of u_light[]: each light moved to eye space by ``view``."""
    block = bytearray(layout["stride"] * len(obj["lights"]))
    for i, light in enumerate(obj["lights"]):
        values = dict(light["fields"])
        vector = np.asarray(light["vector"], np.float64)
        if light["type"] == "directional":
            values["position"] = [*normalize(view[:3, :3] @ vector), 0.0]
        else:
            values["position"] = [*(view[:3, :3] @ vector + view[:3, 3]), 1.0]
        values["spotDirection"] = normalize(view[:3, :3] @ np.asarray(light["spot_direction"], np.float64))
        for field in layout["fields"]:
            start = i * layout["stride"] + field["offset"]
            data = np.asarray(values[field["name"]], np.float32).reshape(-1).tobytes()
            block[start:start + len(data)] = data
    return bytes(block)


def set_uniform(program: moderngl.Program, name: str, value) -> None:
    """One uniform: a matrix as its column-major float32 bytes, a vector as a tuple, else as is."""
    if name not in program:
        return  # declared but unread: the driver dropped it
    if isinstance(value, bytes):
        program[name].write(value)
    else:
        program[name].value = tuple(value) if isinstance(value, list) else value


def draw(folder: Path, size: tuple[int, int]) -> np.ndarray:
    """The scene in ``folder`` drawn at ``size``: RGBA8, top row first."""
    scene = json.loads((folder / "scene_data.json").read_text())
    ctx = moderngl.create_context(standalone=True, require=330, backend="egl")
    color = ctx.texture(size, 4)
    fbo = ctx.framebuffer([color], ctx.depth_renderbuffer(size))
    fbo.use()
    ctx.clear(*scene["background"], depth=1.0)
    ctx.enable(moderngl.DEPTH_TEST)
    camera = scene["camera"]
    view = look_at(camera["eye"], camera["target"], camera["up"])
    projection = perspective(camera["fov_y_deg"], size[0] / size[1], camera["near"], camera["far"])
    lights = ctx.buffer(reserve=max(96 * 8, 1))
    for obj in scene["objects"]:
        program = ctx.program(vertex_shader=(folder / obj["shaders"]["vert"]).read_text(),
                              fragment_shader=(folder / obj["shaders"]["frag"]).read_text())
        model_view = view @ np.asarray(obj["model"], np.float64).reshape(4, 4).T
        values = {**obj["uniforms"], "u_model_view": column_major(model_view), "u_projection": column_major(projection),
                  "u_normal_matrix": column_major(np.linalg.inv(model_view[:3, :3]).T)}
        for name, value in values.items():
            set_uniform(program, name, value)
        for m in obj["maps"]:
            texels = floats(m["texels"])
            texture = ctx.texture((m["width"], m["height"]), 4, texels.tobytes(), dtype="f4")
            texture.filter = (moderngl.NEAREST if m["filter"] == "NEAREST" else moderngl.LINEAR,) * 2
            texture.repeat_x, texture.repeat_y = (wrap == "REPEAT" for wrap in m["wrap"])
            if {"MIRRORED_REPEAT", "CLAMP_TO_BORDER"} & set(m["wrap"]):
                raise SystemExit(f"{folder}: this example host sets only repeat and clamp wraps (moderngl's)")
            texture.use(m["unit"])
        if obj["lights"]:
            lights.write(light_block(obj, scene["light_block"], view))
            program[scene["light_block"]["block"]].binding = LIGHT_BLOCK_BINDING
            lights.bind_to_uniform_block(LIGHT_BLOCK_BINDING)
        buffers = [(ctx.buffer(floats(a["data"]).tobytes()), f"{a['components']}f", a["name"])
                   for a in obj["attributes"]]
        if obj["cull_back_faces"]:  # where back faces are hidden: the same pixels as the reference render
            ctx.enable(moderngl.CULL_FACE)
        else:
            ctx.disable(moderngl.CULL_FACE)
        ctx.vertex_array(program, buffers).render(moderngl.TRIANGLES)
    pixels = np.frombuffer(fbo.read(components=4), np.uint8).reshape(size[1], size[0], 4)
    return pixels[::-1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path, help="a folder written by `pygl-lighting export --target glsl330`")
    parser.add_argument("output", type=Path, help="the PNG to write")
    parser.add_argument("--size", default="320x200", help="WxH (default 320x200)")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    Image.fromarray(np.ascontiguousarray(draw(args.folder, (width, height))), "RGBA").save(args.output)


if __name__ == "__main__":
    main()
