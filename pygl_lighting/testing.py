"""What a test suite imports to compare images: ``from pygl_lighting.testing import Tolerance,
compare_images``.

One import for the names a test needs, defined where they belong: the image comparison, its
report, heatmap and triptych in :mod:`pygl_lighting.image_diff` (its docstring says how images are
read and when a comparison passes); the :class:`Tolerance` and the :class:`Report` base, shared with
the oracle check and the ``pgl_golden`` fixture, in :mod:`pygl_lighting.verdict`. The fixture
itself is the pytest plugin, :mod:`pygl_lighting.pytest_plugin`, installed with the package.
"""

from .errors import ImageError, ImageMismatchError
from .image_diff import DiffReport, compare_images, diff_heatmap, load_image, triptych, write_heatmap, write_triptych
from .verdict import LSB8, Report, Tolerance

__all__ = [
    "LSB8",
    "DiffReport",
    "ImageError",
    "ImageMismatchError",
    "Report",
    "Tolerance",
    "compare_images",
    "diff_heatmap",
    "load_image",
    "triptych",
    "write_heatmap",
    "write_triptych",
]
