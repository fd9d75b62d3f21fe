"""The OpenGL host: contexts, programs, meshes on the GPU, rendering and readback.

The only part of pygl_lighting that imports moderngl; it never computes lighting itself.
"""

from .context import create_context
from .renderer import Frame, Renderer

__all__ = ["Frame", "Renderer", "create_context"]
