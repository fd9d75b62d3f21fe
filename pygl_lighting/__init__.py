"""pygl_lighting: the historical OpenGL lighting equation as a GLSL shader pack, with a ModernGL
host that renders it headless and a float64 NumPy oracle that recomputes every pixel.

    I = k_e + a_global k_a + sum_i f_att,i (I_a,i k_a + I_d,i k_d max(N.L, 0) + [N.L > 0] I_s,i k_s S)

The OpenGL parts live in ``pygl_lighting.gl``; everything else imports no OpenGL.
"""

from .errors import PglError, SceneError
from .image_diff import DiffReport, compare_images
from .model import Camera, Light, Material, Scene, SceneObject, Transform
from .oracle import reference_image
from .oracle_report import OracleReport, compare_to_oracle
from .scene_file import default_scene_path, load_scene, parse_scene
from .verdict import Report, Tolerance

__all__ = [
    "Camera", "DiffReport", "Light", "Material", "OracleReport", "PglError", "Report", "Scene", "SceneError",
    "SceneObject", "Tolerance", "Transform", "compare_images", "compare_to_oracle", "default_scene_path",
    "load_scene", "parse_scene", "reference_image",
]
__version__ = "0.1.0"
