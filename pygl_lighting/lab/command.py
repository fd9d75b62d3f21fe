"""The ``pygl-lighting lab`` subcommand: a scene in a glfw window, with a panel to tune it and its
error against the oracle.

    pygl-lighting lab [SCENE] [--size 960x540] [--save OUT.json] [--ui-scale S]

Drag to orbit (or drag a light's gizmo to move it), wheel or +/- to zoom, 1-4 toggle the emission,
ambient, diffuse and specular terms, [ ] shininess, P G A V T the light-model switches, C checks the
frame against the oracle, U applies the error budget, R reloads, Ctrl+S saves, S saves a screenshot,
H hides the panel, Esc quits; docs/lab.md has them all. With --frames N --screenshot OUT.png it
draws N frames, saves the window and exits. Needs the `window` extra (glfw, imgui-bundle, PyOpenGL) and a display.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..arguments import parse_size, whole_number
from ..errors import PglError
from ..scene_file import default_scene_path, load_scene

DESCRIPTION = ("Show a scene in a glfw window, drawn by the same renderer as render, with a panel to tune it, "
               "gizmos to drag its lights and its error against the oracle (docs/lab.md has the keys). Needs "
               "the window extra (glfw, imgui-bundle, PyOpenGL) and a display.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The lab's options, on ``parser``."""
    parser.add_argument("scene", nargs="?", type=Path, help="scene file (default: the built-in scene)")
    parser.add_argument("--size", type=parse_size, default=(960, 540), metavar="WxH",
                        help="the window's size at the start (default 960x540); it can be resized")
    parser.add_argument("--save", type=Path, metavar="OUT.json",
                        help="where Save writes (default: the scene file; scene.json for the built-in scene)")
    parser.add_argument("--frames", type=whole_number(1), metavar="N", help="draw N frames, then exit")
    parser.add_argument("--screenshot", type=Path, metavar="OUT.png", help="with --frames: save the window here")
    parser.add_argument("--no-panel", action="store_true", help="start with the panel hidden (H shows it)")
    parser.add_argument("--no-gizmos", action="store_true", help="start with the light gizmos hidden")
    parser.add_argument("--ui-scale", type=_ui_scale, metavar="S",
                        help="scale the panel's fonts and sizes by S (default: the monitor's content scale, its DPI)")
    parser.add_argument("--continuous", action="store_true",
                        help="draw every frame, not only on change (to compare idle costs)")


UI_SCALES = (0.5, 4.0)


def _ui_scale(text: str) -> float:
    """``--ui-scale``: a number in UI_SCALES."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, not {text!r}") from None
    if not UI_SCALES[0] <= value <= UI_SCALES[1]:
        raise argparse.ArgumentTypeError(f"must be in [{UI_SCALES[0]:g}, {UI_SCALES[1]:g}], not {text!r}")
    return value


def add_parser(commands: Any) -> None:
    """Add ``lab`` to the CLI's subcommands."""
    add_arguments(commands.add_parser("lab", help="show a scene in a window with a panel to tune it (the window "
                                                  "extra)", description=DESCRIPTION))


def run(args: argparse.Namespace) -> int:
    """Open the lab's window as ``args`` say and run it until it is closed (or its frames are drawn)."""
    if args.screenshot is not None and args.frames is None:
        raise PglError("--screenshot needs --frames")
    try:
        from .state import LabState
        from .window import Lab, glfw_window
    except ImportError as exc:
        raise PglError(f"the lab needs the window extra (pip install 'pygl_lighting[window]'): {exc}") from None
    scene_path = args.scene if args.scene is not None else default_scene_path()
    save = args.save if args.save is not None else args.scene if args.scene is not None else Path("scene.json")
    scene = load_scene(scene_path)
    with glfw_window(args.size, "pygl_lighting lab") as window:
        lab = Lab(window, LabState(scene), scene_path, save, Path.cwd(), args.continuous, args.ui_scale)
        lab.panel.visible, lab.panel.show_gizmos = not args.no_panel, not args.no_gizmos
        lab.run(args.frames, args.screenshot)
    return 0
