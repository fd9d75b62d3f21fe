"""The float32 values the host sends and the oracle computes with: one rounding, one flush."""

from __future__ import annotations

import numpy as np

from pygl_lighting.float32 import FLOAT32_TINY, flush_subnormals, gpu_float, spot_cos_cutoff
from pygl_lighting.model import Material, MaterialSources
from pygl_lighting.surface import PointAttributes, surface_material


def test_a_uniform_is_rounded_to_float32_and_flushed_where_subnormal():
    assert gpu_float(0.1) == float(np.float32(0.1)) != 0.1
    assert gpu_float(FLOAT32_TINY) == FLOAT32_TINY
    assert gpu_float(1e-39) == gpu_float(-1e-39) == 0.0  # float32 subnormals
    assert type(gpu_float(3.0)) is float


def test_flush_keeps_normal_values_and_zeroes_subnormal_ones():
    values = np.array([0.0, 5e-39, -5e-39, FLOAT32_TINY, -2.0, 1e-30])
    assert flush_subnormals(values).tolist() == [0.0, 0.0, 0.0, FLOAT32_TINY, -2.0, 1e-30]


def test_the_cone_of_a_half_space_spotlight_is_exactly_90_degrees():
    assert spot_cos_cutoff(90.0) == 0.0 and np.cos(np.radians(90.0)) != 0.0
    assert spot_cos_cutoff(60.0) == float(np.float32(np.cos(np.radians(60.0))))


def test_a_shininess_times_gloss_below_float32s_range_is_flushed_as_the_gpu_does():
    """The shader's product constant * gloss is a float32 result: subnormal becomes 0, and x^0 = 1."""
    material = Material(shininess=1e-20)
    gloss = np.array([1e-20, 0.5, 0.0])
    surface = surface_material(material, MaterialSources(shininess="vertex"), PointAttributes(gloss=gloss))
    assert surface.shininess.tolist() == [0.0, gpu_float(1e-20) * 0.5, 0.0]
