"""Run time against error: every speed lever measured against the ideal, and the error budget.

The **ideal** is the float64 oracle of the per-fragment equation on the scene as given, at the
render's size, on that scene's own coverage. Modules: ``error`` (a render's error against the
ideal), ``variants`` (the levers and the scenes they render), ``pareto`` (the front), ``sweep``
(render, measure and time every variant), ``report`` (table, JSON, plot, heatmaps), ``command``
(``pygl-lighting tradeoff``), ``budget`` (the cheapest shading within an error budget) and
``cache`` (its measurements, kept between runs). Only ``sweep``, ``budget`` and ``command`` use OpenGL.
"""
