"""The ``pygl-lighting`` command. Its help is plain text (argparse prints it as written), so it is
``DESCRIPTION`` rather than this docstring."""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

import numpy as np

from . import __version__, progress
from .arguments import parse_size, whole_number
from .bench import command as bench_command
from .culling import LIGHT_EPSILON
from .errors import PglError
from .lab import command as lab_command
from .model import ErrorBudget, Scene
from .shipped import shipped_dir
from .tradeoff import command as tradeoff_command
from .verdict import threshold_problem
from .writing import Save, WriteError, write_all_atomically

if TYPE_CHECKING:
    from .gl import Renderer
    from .tradeoff.error import Ideal

DEFAULT_SIZE = (960, 540)
DESCRIPTION = ("The historical OpenGL lighting equation: render a scene, check a render against the float64 "
               "oracle, render the lecture's gallery, diff two images, or copy the example scenes.")
# The memory budget of a command's images, refused from --size before anything is allocated. Peak
# bytes per pixel, measured on the default scene (llvmpipe), rounded up: render 48 (RGBA8, then
# float32 for --float), check 260 (the oracle's float64 images and maps); the gallery keeps 4 a
# panel and 4 a panel for its contact sheet, and computes one heatmap's ideal at a time (as check does).
MAX_IMAGE_BYTES = 4 * 2**30
RENDER_BYTES_PER_PIXEL = 64
CHECK_BYTES_PER_PIXEL = 320


class UsageError(PglError):
    """A bad command-line value."""


class _Parser(argparse.ArgumentParser):
    """Reports a bad command line in one line, as every other error, the usage at its end."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"pygl-lighting: error: {message} ({' '.join(self.format_usage().split())})\n")


def _check_memory(size: tuple[int, int], bytes_per_pixel: int) -> int:
    """The bytes a --size's images take; UsageError when more than MAX_IMAGE_BYTES."""
    needed = size[0] * size[1] * bytes_per_pixel
    if needed > MAX_IMAGE_BYTES:
        raise UsageError(f"--size {size[0]}x{size[1]}: the images take about {needed / 2**30:.1f} GiB "
                         f"({bytes_per_pixel} bytes a pixel), more than the {MAX_IMAGE_BYTES / 2**30:g} GiB allowed "
                         "(MAX_IMAGE_BYTES): try a smaller size")
    return needed


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="pygl-lighting", description=DESCRIPTION)
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("scene", nargs="?", help="scene file (JSON) or glTF 2.0 file (.gltf, .glb); default: the "
                                                "built-in scene")
        p.add_argument("--size", type=parse_size, default=DEFAULT_SIZE, metavar="WxH",
                       help="image size (default 960x540)")
        p.add_argument("--backend", choices=("auto", "egl", "osmesa"), default=None,
                       help="OpenGL backend (default: $PGL_BACKEND, else auto: EGL, then OSMesa)")
        p.add_argument("--light-epsilon", type=_epsilon, default=LIGHT_EPSILON, metavar="E",
                       help="skip, per object, lights whose largest contributions sum to at most E per channel "
                            f"(default {LIGHT_EPSILON:g}; 0 keeps every light)")
        p.add_argument("--budget", type=_budget, default=None, metavar="B",
                       help="render with the cheapest shading whose error against the ideal (float64, per fragment) "
                            "is within B at this size: 1lsb (the RGBA8 image), a number such as 1e-3 (the float32 "
                            "image) or exact (per fragment); default: the scene's \"budget\", else none")

    render = commands.add_parser("render", help="render a scene to an RGBA8 PNG (and float32 .npy)")
    common(render)
    render.add_argument("-o", "--output", required=True, type=Path, help="output PNG (RGBA8)")
    render.add_argument("--float", dest="float_outputs", type=Path, action="append", default=[], metavar="OUT",
                        help="also write the float32 RGBA image: OUT.npy (NumPy) or OUT.tif (a 32-bit float TIFF, "
                             "one page a channel, R G B A); give it twice for both")

    check = commands.add_parser("check", help="render, recompute every pixel with the oracle, report the error")
    common(check)
    check.add_argument("--json", action="store_true",
                       help="print the report as JSON (docs/cli.md lists its keys) instead of text")

    gallery = commands.add_parser("gallery", help="render the lecture's figures as a labelled contact sheet")
    gallery.add_argument("-o", "--output", required=True, type=Path, metavar="DIR", help="output folder")
    gallery.add_argument("--size", type=parse_size, default=None, metavar="WxH", help="panel size (default 200x150)")
    gallery.add_argument("--backend", choices=("auto", "egl", "osmesa"), default=None,
                         help="OpenGL backend (default: $PGL_BACKEND, else auto: EGL, then OSMesa)")

    diff = commands.add_parser(
        "diff", help="compare two images (PNG or .npy): exit 0 within tolerance, 1 over it",
        description="Compare image A (the actual image) with image B (the expected one). 8-bit PNGs count "
                    "as code/255. A pixel is bad when a channel differs by more than the threshold, or is "
                    "NaN/Inf. The heatmap shows A - B: red where A is greater, blue where it is smaller, "
                    "half bright at the threshold, full at twice it; green for NaN/Inf.")
    diff.add_argument("actual", type=Path, metavar="A", help="the image under test (PNG or .npy)")
    diff.add_argument("expected", type=Path, metavar="B", help="the reference image (PNG or .npy)")
    diff.add_argument("-o", "--output", type=Path, metavar="DIFF.png", help="write the signed diff heatmap (PNG)")
    diff.add_argument("--threshold", type=_threshold, default=None, metavar="T",
                      help="largest allowed difference per channel, in [0, 1] or as N/255 (default 1/255)")
    diff.add_argument("--allowed-bad-pixels", type=whole_number(0), default=None, metavar="N",
                      help="how many pixels may be over the threshold (default 0)")

    examples = commands.add_parser("examples", help="copy the example scenes (and the files they read) and the example "
                                                    "hosts to a folder",
                                   description="Copy the example scene files that come with pygl_lighting, the "
                                               "mesh and map they read, and the example host programs (hosts/) into "
                                               "DIR; render or check them from there. "
                                               "Existing files are never replaced without --force.")
    examples.add_argument("-o", "--output", required=True, type=Path, metavar="DIR", help="output folder")
    examples.add_argument("--force", action="store_true", help="replace files of the same name already in DIR")
    bench_command.add_parser(commands)
    lab_command.add_parser(commands)
    tradeoff_command.add_parser(commands)

    export = commands.add_parser("export", help="write a scene's shader pairs with their defines, interface.json "
                                                "and a README for another host program")
    export.add_argument("scene", nargs="?", help="scene file (JSON); default: the built-in scene")
    export.add_argument("--target", choices=("glsl330", "glsl300es"), default="glsl330",
                        help="desktop GLSL 3.30 core (default) or GLSL ES 3.00 (WebGL2)")
    export.add_argument("-o", "--output", required=True, type=Path, metavar="DIR", help="output folder")
    export.add_argument("--size", type=parse_size, default=DEFAULT_SIZE, metavar="WxH",
                        help="the view's size, for the projection's aspect (default 960x540)")
    export.add_argument("--form", choices=("tuned", "portable"), default="tuned",
                        help="tuned (default): the knobs `render` uses, with the values this export gives for "
                             "them; portable: the general contract of shaders/README.md (every light and term, "
                             "no products), for a host that fills the block itself")
    export.add_argument("--strip", action="store_true",
                        help="write each pair preprocessed for its variant alone: its #if branches resolved, "
                             "the functions, structs, uniforms and #defines it does not use removed")

    gltf = commands.add_parser("export-gltf", help="write a scene as a glTF 2.0 file (.gltf or .glb) with its lights",
                               description="Write SCENE as a glTF 2.0 file: .gltf (JSON, its buffer embedded) or "
                                           ".glb (binary), by OUT's suffix. Lights are KHR_lights_punctual, "
                                           "materials KHR_materials_common; what those cannot say is kept in "
                                           "extras.pygl_lighting, so reading OUT back gives the same scene. Says "
                                           "when it replaces an existing file.")
    gltf.add_argument("scene", nargs="?", help="scene file (JSON) or glTF file; default: the built-in scene")
    gltf.add_argument("-o", "--output", required=True, type=Path, metavar="OUT", help="output .gltf or .glb file")

    defines = commands.add_parser("defines", help="print the #defines each object's shader pair needs, and what "
                                                  "the host must fill for them")
    defines.add_argument("scene", nargs="?", help="scene file (JSON); default: the built-in scene")
    defines.add_argument("--form", choices=("portable", "tuned"), default="portable",
                         help="portable (default): the general contract of shaders/README.md (every light of the "
                              "scene and every term, each light's own values), safe to paste into a host that "
                              "fills the block as that README says; tuned: the knobs `render` uses on llvmpipe, "
                              "which change what the block holds")
    defines.add_argument("--size", type=parse_size, default=DEFAULT_SIZE, metavar="WxH",
                         help="the view's size: objects outside the view are not drawn (default 960x540)")

    commands.add_parser("shaders-dir", help="print the folder of the installed shader pack")

    serve = commands.add_parser("serve", help="serve the WebGL2 page on 127.0.0.1 and print its URL")
    serve.add_argument("scene", nargs="?", help="scene file (JSON) shown first; default: the built-in scene")
    serve.add_argument("--port", type=_port, default=8000, help="port (default 8000; 0 picks a free one)")
    return parser


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a port number, not {text!r}") from None
    if not (0 <= value <= 65535):
        raise argparse.ArgumentTypeError(f"must be in [0, 65535], not {text!r}")
    return value


def _threshold(text: str) -> float:
    try:
        numerator, _, denominator = text.partition("/")
        value = float(numerator) / float(denominator) if denominator else float(numerator)
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(f"expected a number such as 0.004 or 2/255, not {text!r}") from None
    if problem := threshold_problem(value):
        raise argparse.ArgumentTypeError(f"{problem}, not {text!r}")
    return value


def _epsilon(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number such as 1e-7, not {text!r}") from None
    if not (0.0 <= value <= 1.0):
        raise argparse.ArgumentTypeError(f"must be in [0, 1], not {text!r}")
    return value


def _budget(text: str) -> ErrorBudget:
    try:
        return ErrorBudget.parse(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _print_lines(lines: list[str]) -> None:
    print("\n".join(lines))


def _budgeted(renderer: Renderer, scene: Scene, size: tuple[int, int], budget: ErrorBudget | None,
              ideal: Ideal | None = None, say: Callable[[list[str]], None] = _print_lines) -> Scene:
    """``scene`` as ``budget`` (else the scene's own) renders it, having said (``say``) what it chose and why."""
    from .tradeoff.budget import budget_scene, choice_lines, choose_for

    budget = budget or scene.budget
    if budget is None:
        return scene
    choice, source = choose_for(renderer, scene, size, budget, ideal)
    say(choice_lines(choice, size, source))
    return budget_scene(scene, choice)


def _output(path: Path, suffix: str | tuple[str, ...], option: str) -> Path:
    suffixes = (suffix,) if isinstance(suffix, str) else suffix
    if path.suffix.lower() not in suffixes:
        raise UsageError(f"{option}: {path}: the file name must end in {' or '.join(suffixes)}")
    if path.is_dir():
        raise UsageError(f"{option}: {path}: is a directory")
    return path


def _write(files: list[tuple[Path, str, Save]]) -> None:
    """Create the folders and write ``files`` (path, the option that named it, save), all or none
    (``pygl_lighting.writing``); say which were written, and which replaced a file."""
    options = {path: option for path, option, _ in files}
    existed = {path for path in options if path.exists()}
    try:
        for path, option, _ in files:
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise UsageError(f"{option}: {path}: cannot create its folder ({exc.strerror or exc})") from None
        write_all_atomically([(path, save) for path, _, save in files])
    except WriteError as exc:
        raise UsageError(f"{options[exc.path]}: {exc.path}: cannot write ({exc.strerror}); "
                         "no file was replaced") from None
    for path in options:
        print(f"wrote {path}" + (" (replaced the existing file)" if path in existed else ""))


def _save_png(image: np.ndarray, path: Path) -> None:
    from PIL import Image

    Image.fromarray(image, "RGBA").save(path)


FLOAT_SUFFIXES = (".npy", ".tif", ".tiff")


def _save_float(image: np.ndarray, path: Path) -> None:
    """The float32 RGBA image as ``.npy`` or as a float TIFF: Pillow writes 32-bit float pixels one
    channel an image (mode F), so the TIFF holds four pages, R, G, B and A, each top row first."""
    if path.suffix.lower() == ".npy":
        np.save(path, image)
        return
    from PIL import Image

    red, *others = (Image.fromarray(np.ascontiguousarray(image[..., c], np.float32), "F") for c in range(4))
    red.save(path, format="TIFF", save_all=True, append_images=others)


def _load(path: str | None) -> Scene:
    """The scene at ``path`` (None: the built-in one), having printed on stderr what reading it
    approximated (a glTF file's metal-rough materials, say), one note a line."""
    from .scene_file import load_scene

    scene = load_scene(path)
    for note in scene.notes:
        print(f"pygl-lighting: note: {note}", file=sys.stderr)
    return scene


def _render(args: argparse.Namespace) -> int:
    from .gl import Renderer, create_context

    png = _output(args.output, ".png", "-o")
    floats = [_output(path, FLOAT_SUFFIXES, "--float") for path in args.float_outputs]
    _check_memory(args.size, RENDER_BYTES_PER_PIXEL)
    scene = _load(args.scene)
    if args.budget or scene.budget:  # measuring a budget computes the ideal, as check does
        _check_memory(args.size, CHECK_BYTES_PER_PIXEL)
    renderer = Renderer(create_context(args.backend), light_epsilon=args.light_epsilon)
    scene = _budgeted(renderer, scene, args.size, args.budget)
    color8 = renderer.render(scene, args.size, "f1").color
    files: list[tuple[Path, str, Save]] = [(png, "-o", partial(_save_png, color8))]
    if floats:
        color = renderer.render(scene, args.size, "f4").color
        files += [(path, "--float", partial(_save_float, color)) for path in floats]
    _write(files)
    return 0


CHECK_FORMAT = "pygl-lighting-check/1"  # check --json's "format": its keys are docs/cli.md's


def _check(args: argparse.Namespace) -> int:
    from .gl import Renderer, create_context
    from .stage_progress import StageProgress
    from .verify import CHECK_STAGES, check_scene

    memory = _check_memory(args.size, CHECK_BYTES_PER_PIXEL)
    scene = _load(args.scene)
    ctx = create_context(args.backend)
    width, height = args.size
    out = _CheckOutput(args.json, {"format": CHECK_FORMAT, "scene": scene.source,
                                   "renderer": ctx.info["GL_RENDERER"], "backend": ctx.extra["backend"],
                                   "size": [width, height], "memory_estimate_bytes": memory})
    memory_note = f"about {memory / 1e9:.2f} GB" if memory >= 1e8 else f"about {memory / 1e6:.0f} MB"
    out.line(f"scene      {scene.source}")
    out.line(f"renderer   {ctx.info['GL_RENDERER']} via {ctx.extra['backend']}, {width}x{height}")
    out.line(f"memory     {memory_note} for the images ({CHECK_BYTES_PER_PIXEL} bytes a pixel)")
    memory_note += " of memory"
    start = time.perf_counter()
    renderer = Renderer(ctx, light_epsilon=args.light_epsilon)
    budget = args.budget or scene.budget
    if budget is not None and budget.kind != "exact":
        return _check_budget(renderer, scene, args.size, budget, start, out, memory_note)
    scene = _budgeted(renderer, scene, args.size, budget, say=out.budget)
    with StageProgress(CHECK_STAGES, memory_note) as progress:
        result = check_scene(renderer, scene, args.size, progress=progress)
    return out.finish(renderer, "oracle", time.perf_counter() - start, "render, oracle, comparison",
                      result.report.format(), result.report.to_dict(), result.report.passed)


class _CheckOutput:
    """What ``check`` says: its lines as text, or (``as_json``) one JSON object of the same figures."""

    def __init__(self, as_json: bool, data: dict[str, object]) -> None:
        self.as_json = as_json
        self.data = {**data, "budget_choice": []}

    def line(self, text: str) -> None:
        if not self.as_json:
            print(text)

    def budget(self, lines: list[str]) -> None:
        """What a budget chose, and why."""
        self.data["budget_choice"] = lines
        self.line("\n".join(lines))

    def finish(self, renderer: Renderer, judge: str, seconds: float, stages: str, report: str,
               report_data: dict[str, object], passed: bool) -> int:
        """Print the rest (culling, time, the report against ``judge``, "oracle" or "ideal") and
        return the exit status."""
        plan = renderer.last_plan
        assert plan is not None  # the check rendered
        if self.as_json:
            from .verdict import json_safe

            culling = {"lit_pairs": plan.lit_pairs, "skipped_lights": plan.skipped_lights,
                       "skipped_objects": list(plan.skipped_objects)}
            self.data.update(compared_with=judge, culling=culling,
                             seconds=round(seconds, 3), report=report_data, passed=passed)
            print(json.dumps(json_safe(self.data), indent=2, allow_nan=False))
        else:
            print(f"culling    {plan.culling_summary()} "
                  f"(the {judge} keeps every light, past 8 all but those below 1e-7)")
            print(f"time       {seconds:.2f} s ({stages})")
            print(report)
        return 0 if passed else 1


def _check_budget(renderer: Renderer, scene: Scene, size: tuple[int, int], budget: ErrorBudget, start: float,
                  out: _CheckOutput, memory_note: str) -> int:
    """``check --budget`` for a budget other than exact: the chosen render against the ideal, within the budget."""
    from .stage_progress import StageProgress
    from .tradeoff.budget import check_budget
    from .tradeoff.sweep import render_ideal

    with StageProgress(("ideal", "choice", "comparison"), memory_note) as progress:
        progress("ideal")
        ideal = render_ideal(renderer, scene, size)
        progress("choice")
        chosen = _budgeted(renderer, scene, size, budget, ideal, say=out.budget)
        progress("comparison")
        result = check_budget(renderer, chosen, size, ideal, budget)
    return out.finish(renderer, "ideal", time.perf_counter() - start, "ideal, choice, render, comparison",
                      result.format(), result.to_dict(), result.passed)


def _diff(args: argparse.Namespace) -> int:
    from .testing import LSB8, Tolerance, compare_images, write_heatmap

    png = _output(args.output, ".png", "-o") if args.output else None
    given = []
    if args.threshold is not None:
        given.append(f"--threshold {args.threshold:.6g}")
    if args.allowed_bad_pixels is not None:
        given.append(f"--allowed-bad-pixels {args.allowed_bad_pixels}")
    tolerance = Tolerance(
        threshold=LSB8 if args.threshold is None else args.threshold,
        allowed_bad_pixels=args.allowed_bad_pixels or 0,
        reason=f"given on the command line: {', '.join(given)}" if given else "",
    )
    report = compare_images(args.actual, args.expected, tolerance)
    if png is not None:
        _write([(png, "-o", lambda path: write_heatmap(path, args.actual, args.expected, tolerance))])
    print(report.format())
    return 0 if report.passed else 1


def _gallery(args: argparse.Namespace) -> int:
    from .extras import require
    from .gallery import PANEL_SIZE, attenuation_plot, contact_sheet, frequency_panels, lecture_panels, rendered_panels
    from .gl import Renderer, create_context

    if args.output.exists() and not args.output.is_dir():
        raise UsageError(f"-o: {args.output}: is not a folder")
    require("matplotlib", "plots", "gallery's attenuation plot")
    size = args.size or PANEL_SIZE
    _check_memory(size, CHECK_BYTES_PER_PIXEL + 8 * (len(lecture_panels()) + len(frequency_panels())))
    renderer = Renderer(create_context(args.backend))
    panels = rendered_panels(lambda scene: renderer.render(scene, size, "f1", ids=True))
    files: list[tuple[Path, str, Save]] = []
    for i, (label, image) in enumerate(panels):
        name = f"{i:02d}_" + "".join(ch if ch.isalnum() else "_" for ch in label).strip("_") + ".png"
        files.append((args.output / "panels" / name, "-o", partial(_save_png, image)))
    files.append((args.output / "gallery.png", "-o", partial(_save_png, contact_sheet(panels))))
    files.append((args.output / "attenuation.png", "-o", attenuation_plot))
    _write(files)
    return 0


def _examples(args: argparse.Namespace) -> int:
    out: Path = args.output
    if out.exists() and not out.is_dir():
        raise UsageError(f"-o: {out}: is not a folder")
    shipped = shipped_dir("examples")
    names = sorted(path.relative_to(shipped) for path in shipped.rglob("*") if path.is_file())  # hosts/ too
    existing = [name.as_posix() for name in names if (out / name).exists()]
    if existing and not args.force:
        raise UsageError(f"-o: {out}: already holds {', '.join(existing)}; nothing was copied "
                         "(--force replaces them)")
    _write([(out / name, "-o", partial(shutil.copyfile, shipped / name)) for name in names])
    return 0


def _export(args: argparse.Namespace) -> int:
    from .export import export_scene

    for path in export_scene(_load(args.scene), args.target, args.output, args.size, args.form,
                             args.strip).files:
        print(f"wrote {path}")
    return 0


def _defines(args: argparse.Namespace) -> int:
    from .export import contract_lines, variants_by_object
    from .interface import defines

    print(f"// the {args.form} form: " + ("the general contract (shaders/README.md); safe to paste" if args.form ==
          "portable" else "tuned for llvmpipe; fill the block and uniforms as the lines under each object say"))
    for name, variant in variants_by_object(_load(args.scene), args.size, args.form):
        print(f"{name}:")
        for key, value in defines(variant).items():
            print(f"  #define {key} {value}")
        for line in contract_lines(variant):
            print(f"  {line}")
    return 0


def _export_gltf(args: argparse.Namespace) -> int:
    from .gltf_export import gltf_file

    out: Path = args.output
    if out.suffix.lower() not in (".gltf", ".glb"):
        raise UsageError(f"-o: {out}: the file name must end in .gltf or .glb")
    if out.is_dir():
        raise UsageError(f"-o: {out}: is a directory")
    written = gltf_file(_load(args.scene), out)
    _write([(out, "-o", lambda path: path.write_bytes(written.content))])
    for note in written.notes:
        print(f"pygl-lighting: note: {out}: {note}", file=sys.stderr)
    return 0


def _shaders_dir(args: argparse.Namespace) -> int:
    from .shaders import shader_dir

    print(shader_dir())
    return 0


def _serve(args: argparse.Namespace) -> int:
    from .web_server import serve

    scene = _load(args.scene)  # a bad scene fails here, before anything listens
    serve(scene.source, args.port)
    return 0


COMMANDS = {"render": _render, "check": _check, "gallery": _gallery, "diff": _diff, "examples": _examples,
            "bench": bench_command.run, "lab": lab_command.run, "tradeoff": tradeoff_command.run, "export": _export,
            "export-gltf": _export_gltf, "defines": _defines, "shaders-dir": _shaders_dir, "serve": _serve}


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    progress.start()
    try:
        return COMMANDS[args.command](args)
    except PglError as exc:
        print(f"pygl-lighting: error: {exc}", file=sys.stderr)
        return 2
    except MemoryError:  # within the budgets, which --size and each mesh are refused beyond
        where = f"{args.actual}, {args.expected}: out of memory comparing the images" if args.command == "diff" \
            else "out of memory: the images and the scene are within their budgets (MAX_IMAGE_BYTES, " \
                 "MAX_MESH_BYTES, scene_size's), all together not within this machine's memory"
        print(f"pygl-lighting: error: {where}", file=sys.stderr)
        return 2
    finally:
        progress.stop()


if __name__ == "__main__":
    sys.exit(main())
