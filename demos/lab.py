"""The lighting lab from a checkout: ``.venv/bin/python demos/lab.py [SCENE]`` is ``pygl-lighting lab [SCENE]``
(``pygl_lighting.lab``; docs/lab.md)."""

import sys

from pygl_lighting.cli import main

if __name__ == "__main__":
    sys.exit(main(["lab", *sys.argv[1:]]))
