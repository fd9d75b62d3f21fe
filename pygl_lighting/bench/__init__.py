"""``pygl-lighting bench``: frame times of our shader pack on a set of scenes, against real
fixed-function OpenGL and VTK rendering the same meshes with the same camera (``--peers``).

Modules: ``scenes`` (the benchmark set), ``family`` (the generated scenes of ``--family``),
``cases`` (what is timed on each scene), ``engines`` and ``vtk_peer`` (the renderers),
``workers`` (one process per renderer), ``timing`` (the timing loop), ``images`` (peer against
ours), ``run`` (the whole measurement), ``aggregate`` (each peer over the scenes: geometric mean,
p90, worst), ``report`` (JSON, markdown, chart, summary), ``command`` (the CLI) and ``scaling``
(cost against triangles, pixels and lights: ``benchmarks/scaling.py``).
"""

from __future__ import annotations

from ..errors import PglError


class BenchError(PglError):
    """The bench cannot go on: a bad benchmark set, or a renderer process that failed."""
