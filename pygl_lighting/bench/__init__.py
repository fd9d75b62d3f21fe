"""``pygl-lighting bench``: frame times of our shader pack on a set of scenes, against real
fixed-function OpenGL and VTK rendering the same meshes with the same camera (``--peers``).

Modules: ``scenes`` (the benchmark set), ``cases`` (what is timed on each scene), ``engines`` and
``vtk_peer`` (the renderers), ``workers`` (one process per renderer), ``timing`` (the timing loop),
``images`` (peer against ours), ``run`` (the whole measurement), ``report`` (JSON, markdown, chart,
summary) and ``command`` (the CLI).
"""

from __future__ import annotations

from ..errors import PglError


class BenchError(PglError):
    """The bench cannot go on: a bad benchmark set, or a renderer process that failed."""
